"""The task registry as found on disk: the tasks that load, and the files that do not (never raises).

A broken task or catalog file must not take the commands down (D2'): :func:`scan_tasks` loads every task file
and keeps each failure as a :class:`BrokenTask` beside the healthy specs. ``list`` shows both and ``validate``
explains each problem. (Package import registers the ids the files declare without loading them, see
:mod:`minibehavior_abil.spec.gym_ids`, so ``gymnasium.make`` of a broken file's id raises its :class:`SpecError`.)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.gym_ids import declared_ids, shadowed_task_files, task_files
from minibehavior_abil.spec.task import TaskSpec, load_task, variant_names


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
            unexpected = SpecError(path, f"unexpected {type(exc).__name__} while loading: {exc}")
            broken.append(BrokenTask(path.stem, path, unexpected, declared_ids(path)))
    return TaskScan(tuple(specs), tuple(broken))
