"""Validate data files (catalog, tasks, suites, knowledge bases) and report every problem as a :class:`SpecError`.

Used by ``abil-bench validate``. Dispatch by file: ``tasks/_objects.yaml`` is the catalog, ``tasks/suites/*.yaml``
suites, ``knowledge/*.yaml`` knowledge bases, any other YAML a task file. A task file is handed to a
``task_check``: here it is only parsed; :mod:`minibehavior_abil.env.checks` passes one that also samples layouts
with the engine (the spec layer does not know the engine).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.catalog import Catalog, load_catalog, parse_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.fsm.machine import check_knowledge_file
from minibehavior_abil.spec.suite import parse_suite_file
from minibehavior_abil.spec.task import parse_task_file

#: Checks one task file against a catalog; returns its problems.
TaskCheck = Callable[[Path, Catalog], list[SpecError]]


def default_paths() -> list[Path]:
    """Every YAML file under ``tasks/`` (suites included) and ``knowledge/``."""
    return expand_paths([tasks_dir(), knowledge_dir()])


def expand_paths(paths: Iterable[str | Path]) -> list[Path]:
    """Files as given, directories replaced by the YAML files below them (sorted); missing paths kept."""
    out: list[Path] = []
    for path in map(Path, paths):
        if path.is_dir():
            out.extend(sorted(p for p in path.rglob("*.y*ml") if p.suffix in (".yaml", ".yml")))
        else:
            out.append(path)
    return out


def kind_of(path: Path) -> str:
    """``"catalog"``, ``"suite"``, ``"knowledge"`` or ``"task"``, from the file's name and folder."""
    if path.name == "_objects.yaml":
        return "catalog"
    if path.parent.name == "suites":
        return "suite"
    if path.parent.name == "knowledge":
        return "knowledge"
    return "task"


def _catalog_for(path: Path) -> Catalog:
    """The catalog next to a task file if there is one (a copied tasks folder), else the package's."""
    local = path.parent / "_objects.yaml"
    if local.is_file() and local.resolve() != (tasks_dir() / "_objects.yaml").resolve():
        return parse_catalog(local)
    return load_catalog()


def parse_task(path: Path, catalog: Catalog) -> list[SpecError]:
    """Parse a task file and every variant of it (raises :class:`SpecError` on the first problem)."""
    parse_task_file(path, catalog=catalog)
    return []


def check_file(path: str | Path, task_check: TaskCheck = parse_task) -> list[SpecError]:
    """Validate one file; problems are returned, never raised."""
    path = Path(path)
    if not path.is_file():
        return [SpecError(path, "no such file" if not path.exists() else "not a file")]
    parsers = {"catalog": parse_catalog, "suite": parse_suite_file, "knowledge": check_knowledge_file}
    try:
        kind = kind_of(path)
        if kind == "task":
            return task_check(path, _catalog_for(path))
        parsers[kind](path)
    except SpecError as exc:
        return [exc]
    except (OSError, UnicodeDecodeError) as exc:
        return [SpecError(path, f"cannot read file: {exc}")]
    except Exception as exc:  # a parser bug must not hide the other files' results
        return [SpecError(path, f"unexpected {type(exc).__name__} while validating: {exc}")]
    return []


def validate_paths(paths: Iterable[str | Path], task_check: TaskCheck = parse_task) -> list[SpecError]:
    """Validate files and folders (folders: every YAML below them); all problems, in file order.

    Args:
        paths: files or directories.
        task_check: what to do with a task file (default: parse it).
    """
    return [error for path in expand_paths(paths) for error in check_file(path, task_check)]
