"""The task registry as found on disk: the tasks that load, and the files that do not (never raises).

Importing the package registers every task with gymnasium (design D2), so a broken task or catalog file must
not take the package down (D2'): :func:`scan_tasks` loads every task file and keeps each failure as a
:class:`BrokenTask` beside the healthy specs. ``list`` shows both, ``validate`` explains each problem, and the
gym ids of a broken file are still registered so that ``gymnasium.make`` of one raises its :class:`SpecError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import (
    BASE,
    TaskSpec,
    gym_id,
    load_task,
    shadowed_task_files,
    task_files,
    variant_names,
)


@dataclass(frozen=True)
class BrokenTask:
    """A task file that does not load: its key, the first problem and the gym ids it would declare."""

    key: str
    path: Path
    error: SpecError
    gym_ids: tuple[tuple[str, str], ...]
    """``(gym id, variant)`` pairs read leniently from the file (at least the base id)."""


@dataclass(frozen=True)
class TaskScan:
    """Every task file of the data roots, split into the resolved specs and the broken files (a key that two
    roots define is broken under the second file's name)."""

    specs: tuple[TaskSpec, ...]
    broken: tuple[BrokenTask, ...]

    def task_keys(self) -> list[str]:
        """Keys of the healthy tasks, sorted."""
        return list(dict.fromkeys(spec.key for spec in self.specs))

    def broken_task(self, key: str) -> BrokenTask | None:
        """The broken file of task ``key``, or ``None`` when it loads (or does not exist)."""
        return next((broken for broken in self.broken if broken.key == key), None)


def declared_ids(path: Path) -> tuple[tuple[str, str], ...]:
    """The ``(gym id, variant)`` pairs a task file declares, read without validating it.

    Used for broken files only: whatever parses of ``version``, ``name`` and ``variants`` is taken, anything
    else falls back to the defaults, so at least the base id derived from the file name is always returned.
    """
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        data = None
    data = data if isinstance(data, dict) else {}
    version = data.get("version") if isinstance(data.get("version"), int) else 0
    name = data.get("name") if isinstance(data.get("name"), str) else None
    variants = data.get("variants") if isinstance(data.get("variants"), dict) else {}
    names = [BASE, *(str(v) for v in variants if str(v) != BASE)]
    return tuple((gym_id(path.stem, variant, version, name), variant) for variant in names)


def scan_tasks() -> TaskScan:
    """Load every task file; a file that fails becomes a :class:`BrokenTask` instead of an exception."""
    specs: list[TaskSpec] = []
    broken: list[BrokenTask] = []
    try:
        load_catalog()
    except SpecError as error:  # every task reads the catalog: one parse, the same error for each
        return TaskScan((), tuple(BrokenTask(p.stem, p, error, declared_ids(p)) for p in task_files()))
    for loaded, shadowed in shadowed_task_files():  # the loaded one stays; the key is refused by name
        message = (
            f"task key {shadowed.stem!r} is defined twice: {loaded} and {shadowed}; task keys are unique across "
            "the data folders (ABIL_BENCH_ROOT or the shipped data, then ABIL_BENCH_EXTRA): rename one"
        )
        broken.append(BrokenTask(shadowed.stem, shadowed, SpecError(shadowed, message, key="key"), ()))
    for path in task_files():
        try:
            specs.extend(load_task(path.stem, variant) for variant in variant_names(path.stem))
        except SpecError as error:
            broken.append(BrokenTask(path.stem, path, error, declared_ids(path)))
        except Exception as exc:  # a loader bug on odd data must not take the package down either
            error = SpecError(path, f"unexpected {type(exc).__name__} while loading: {exc}")
            broken.append(BrokenTask(path.stem, path, error, declared_ids(path)))
    return TaskScan(tuple(specs), tuple(broken))
