"""The task files and the gymnasium ids they declare, read without validating them.

Importing the package registers these ids (design D2), so this module parses no spec, reads no catalog and
imports no pydantic: an id needs only a file's name and its ``version``, ``name`` and ``variants`` keys. The
full validation runs when an environment is made; a broken file is therefore still registered under the ids
it declares, and ``gymnasium.make`` of one of them raises that file's :class:`SpecError` (D2').

Mini-BEHAVIOR's id format is defined here once (:class:`~minibehavior_abil.spec.task.TaskSpec` builds its
``gym_id`` with it); another domain defines its own beside its code (BabyAI's: :mod:`minibehavior_abil.babyai.ids`)
with :func:`task_files_in` and :func:`declared_fields`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from minibehavior_abil.resources import task_dirs
from minibehavior_abil.spec.yamlio import FAST_LOADER

BASE = "base"
"""The implied variant of every task: the file's top level without overrides."""

DeclaredIds = tuple[tuple[str, str], ...]
"""``(gym id, variant)`` pairs, base first, then the variants in file order."""


MINIBEHAVIOR_NAMESPACE = "MiniBehavior"
"""The gymnasium namespace of every Mini-BEHAVIOR id."""


def camel_name(key: str) -> str:
    """``installing_a_printer`` -> ``InstallingAPrinter``."""
    return "".join(part[:1].upper() + part[1:] for part in key.split("_"))


def gym_id(key: str, variant: str = BASE, version: int = 0, name: str | None = None) -> str:
    """A Mini-BEHAVIOR id: ``MiniBehavior/<Name>[-<Variant>]-v<version>``.

    >>> gym_id("opening_packages", "n3", 1)
    'MiniBehavior/OpeningPackages-N3-v1'
    """
    suffix = "" if variant == BASE else "-" + camel_name(variant)
    return f"{MINIBEHAVIOR_NAMESPACE}/{name or camel_name(key)}{suffix}-v{version}"


def task_files_in(folder: Path) -> list[Path]:
    """The YAML files of ``folder``, sorted; names starting with ``_`` are shared vocabulary, not tasks."""
    return sorted(p for p in folder.glob("*.yaml") if not p.name.startswith("_"))


def _every_task_file() -> list[Path]:
    """Every Mini-BEHAVIOR task file of every data root (``resources.data_roots``), in search order."""
    return [path for folder in task_dirs() for path in task_files_in(folder)]


def task_files() -> list[Path]:
    """One Mini-BEHAVIOR task file (``tasks/*.yaml``) per key, sorted by key: the first data root's when two
    define it."""
    chosen: dict[str, Path] = {}
    for path in _every_task_file():
        chosen.setdefault(path.stem, path)
    return [chosen[key] for key in sorted(chosen)]


def shadowed_task_files() -> list[tuple[Path, Path]]:
    """``(loaded, shadowed)`` for every task file whose key an earlier data root already defines."""
    chosen: dict[str, Path] = {}
    out = []
    for path in _every_task_file():
        if path.stem in chosen:
            out.append((chosen[path.stem], path))
        chosen.setdefault(path.stem, path)
    return out


def _lax_int(value: Any) -> int | None:
    """``value`` as the task models' ``int`` fields accept it (pydantic's lax mode), else ``None``.

    So that a file writing ``version: "1"``, which validates as version 1, is registered as ``-v1`` too.
    """
    if isinstance(value, bool | int):
        return int(value)
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, str):
        try:
            number = float(value.strip())
        except ValueError:
            return None
        return int(number) if number.is_integer() else None
    return None


def _top_level(path: Path) -> dict[str, Any]:
    """The file's top-level mapping, or ``{}`` when it does not read or parse as one (never raises)."""
    try:
        data = yaml.load(path.read_text(encoding="utf-8"), Loader=FAST_LOADER)
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return {}
    return data if isinstance(data, dict) else {}


def _variants(data: dict[str, Any]) -> list[str]:
    """``base`` and the declared variants, in file order (a ``base`` entry is implied, not repeated)."""
    raw = data.get("variants")
    variants: dict[Any, Any] = raw if isinstance(raw, dict) else {}
    return [BASE, *(str(v) for v in variants if str(v) != BASE)]


def declared_fields(path: Path) -> tuple[str | None, int, list[str]]:
    """What of a task file's ``name``, ``version`` and ``variants`` parses (never raises): the name (``None``
    when absent or not a string), the version (0 when it does not parse) and the variants, ``base`` first."""
    data = _top_level(path)
    name = data.get("name") if isinstance(data.get("name"), str) else None
    return name, _lax_int(data.get("version")) or 0, _variants(data)


def declared_ids(path: Path) -> DeclaredIds:
    """The ids a Mini-BEHAVIOR task file declares.

    Whatever parses of ``version``, ``name`` and ``variants`` is taken, anything else falls back to the
    defaults, so at least the base id derived from the file name is always returned.
    """
    name, version, variants = declared_fields(path)
    return tuple((gym_id(path.stem, v, version, name), v) for v in variants)
