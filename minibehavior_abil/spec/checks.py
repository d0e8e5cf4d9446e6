"""Validate data files (catalog, tasks, suites, knowledge bases) and report every problem as a :class:`SpecError`.

Used by ``abil-bench validate``. Dispatch by file: ``tasks/_objects.yaml`` is the catalog, ``tasks/suites/*.yaml``
suites, ``tasks/<domain>/*.yaml`` another domain's task files (BabyAI's ``tasks/babyai/``),
``knowledge/_perturbations.yaml`` the perturbation kinds, ``knowledge/*.yaml`` knowledge bases, any other YAML a
Mini-BEHAVIOR task file. A task file is handed to a ``task_check``: here it is only parsed;
:mod:`minibehavior_abil.env.checks` passes one that also samples layouts with the engine (the spec layer does
not know the engine). Another domain's task file is handed to that domain's check, which the caller passes
(``domain_checks``, from :mod:`minibehavior_abil.domains`: the spec layer knows no other domain).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

from minibehavior_abil.resources import (
    knowledge_dir,
    knowledge_dirs,
    knowledge_file,
    task_dirs,
    task_file,
    tasks_dir,
)
from minibehavior_abil.spec.catalog import Catalog, load_catalog, parse_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.fsm.machine import check_knowledge_file
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN
from minibehavior_abil.spec.perturb.kinds import KINDS_FILE, parse_kinds_file
from minibehavior_abil.spec.suite import parse_suite_file
from minibehavior_abil.spec.suite_model import Suite
from minibehavior_abil.spec.task import parse_task_file
from minibehavior_abil.spec.yamlio import load_yaml

#: Checks one task file against a catalog; returns its problems.
TaskCheck = Callable[[Path, Catalog], list[SpecError]]
#: Receives informational lines (e.g. which files a broken dependency held back).
Note = Callable[[str], None]
#: Checks one task file of another domain (``tasks/<domain>/``); returns its problems.
DomainTaskCheck = Callable[[Path], list[SpecError]]


def default_paths() -> list[Path]:
    """Every YAML file under ``tasks/`` (suites included) and ``knowledge/`` of every data root
    (``ABIL_BENCH_EXTRA``'s folders after the shipped ones)."""
    folders = [tasks_dir(), knowledge_dir()]
    folders += [folder for folder in (*task_dirs()[1:], *knowledge_dirs()[1:]) if folder.is_dir()]
    return expand_paths(folders)


def defined_twice(path: Path) -> SpecError | None:
    """The error of a task file or knowledge base whose key an earlier data root already defines, or ``None``.

    Only a file inside one of the data roots' ``tasks/`` or ``knowledge/`` can be shadowed; one validated from
    elsewhere (a draft in a temporary folder) is not compared with the registry.
    """
    kind = kind_of(path)
    if kind not in ("task", "knowledge") or path.name.startswith("_"):
        return None
    folders = task_dirs() if kind == "task" else knowledge_dirs()
    if _identity_path(path.parent) not in {_identity_path(folder) for folder in folders}:
        return None
    loaded = task_file(path.stem) if kind == "task" else knowledge_file(path.stem)
    if _identity_path(loaded) == _identity_path(path):
        return None
    what = "task key" if kind == "task" else "knowledge base of task"
    message = (
        f"{what} {path.stem!r} is defined twice: {loaded} and {path}; keys are unique across the data folders "
        "(ABIL_BENCH_ROOT or the shipped data, then ABIL_BENCH_EXTRA): rename one"
    )
    return SpecError(path, message, key="key" if kind == "task" else None)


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
    """The file's kind from its name and folder.

    One of ``"catalog"``, ``"perturbations"``, ``"suite"``, ``"domain_task"`` (a file of ``tasks/<domain>/``),
    ``"knowledge"`` or ``"task"``.
    """
    if path.name == "_objects.yaml":
        return "catalog"
    if path.name == KINDS_FILE:
        return "perturbations"
    if path.parent.name == "suites":
        return "suite"
    if path.parent.parent.name == "tasks":
        return "domain_task"
    if "knowledge" in (path.parent.name, path.parent.parent.name):  # knowledge/ or knowledge/<suite>/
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


def check_file(
    path: str | Path,
    task_check: TaskCheck = parse_task,
    domain_checks: Mapping[str, DomainTaskCheck] | None = None,
) -> list[SpecError]:
    """Validate one file; problems are returned, never raised. ``domain_checks``: domain key (the folder of
    ``tasks/<domain>/``) -> the check of that domain's task files."""
    path = Path(path)
    if not path.is_file():
        return [SpecError(path, "no such file" if not path.exists() else "not a file")]
    parsers: dict[str, Callable[[Path], object]] = {
        "catalog": parse_catalog,
        "knowledge": check_knowledge_file,
        "perturbations": parse_kinds_file,
    }
    try:
        kind = kind_of(path)
        if kind == "task":
            return task_check(path, _catalog_for(path))
        if kind == "domain_task":
            checks = domain_checks or {}
            if path.parent.name not in checks:
                message = f"a task file of unknown domain {path.parent.name!r} (its folder)"
                return [SpecError(path, message, choices=sorted(checks))]
            return checks[path.parent.name](path)
        if kind == "suite":
            return check_suite(path)
        parsers[kind](path)
    except SpecError as exc:
        return [exc]
    except (OSError, UnicodeDecodeError) as exc:
        return [SpecError(path, f"cannot read file: {exc}")]
    except Exception as exc:  # a parser bug must not hide the other files' results
        return [SpecError(path, f"unexpected {type(exc).__name__} while validating: {exc}")]
    return []


def needs_knowledge(suite: Suite) -> bool:
    """Whether every task the suite lists needs a knowledge base.

    A Mini-BEHAVIOR suite's demonstrations come from the knowledge-driven expert, which follows the task's
    knowledge base, so a task without one cannot be run at all; another suite's tasks (BabyAI's, made by
    minigrid's bot) are checked by its domain's own task-file check.
    """
    return suite.domain == DEFAULT_DOMAIN


def _no_knowledge(path: Path, suite: Suite, index: int, kb_path: Path) -> SpecError:
    """The error of the ``index``-th task of a suite (file ``path``) that has no knowledge base."""
    _, lines = load_yaml(path)
    task = suite.tasks[index]
    message = (
        f"task {task!r} has no knowledge base and suite {suite.name!r} needs one: write {kb_path} "
        "(format: docs/knowledge.md) or remove the task from the suite"
    )
    return SpecError(path, message, key=f"tasks[{index}]", line=lines.line(("tasks", index)))


def check_suite(path: Path) -> list[SpecError]:
    """Parse a suite, then check that every task it names has a knowledge base that fits it.

    A suite task without ``knowledge/<task>.yaml``, or whose knowledge base does not load and ground on every
    variant of the task, would only fail once a run reaches it; here it is one error per task.
    """
    suite = parse_suite_file(path)
    if not needs_knowledge(suite):
        return []  # another domain's tasks (BabyAI): its own check validates them; none needs a knowledge base
    _, lines = load_yaml(path)
    errors = []
    for index, task in enumerate(suite.tasks):
        kb_path = knowledge_file(task)
        if not kb_path.is_file():
            errors.append(_no_knowledge(path, suite, index, kb_path))
            continue
        try:
            check_knowledge_file(kb_path)
        except SpecError as exc:
            message = f"task {task!r}: its knowledge base does not fit it: {exc}"
            errors.append(SpecError(path, message, key=f"tasks[{index}]", line=lines.line(("tasks", index))))
    return errors


def knowledge_problems(path: Path) -> tuple[list[SpecError], list[str]]:
    """``(errors, warnings)`` about the knowledge base of the task file ``path``.

    A task without a knowledge base is an error for every suite that lists it and needs one (the same error
    as the suite's own check, so it is reported once), else one warning: it registers and renders, but no
    expert can make its demonstrations until ``knowledge/<key>.yaml`` exists.
    """
    key = path.stem
    kb_path = knowledge_file(key)
    beside = path.parent.parent / "knowledge" / f"{key}.yaml"  # a copied tasks/ + knowledge/ tree
    if kb_path.is_file() or beside.is_file():
        return [], []
    errors = []
    for suite_path in _suite_files(path):
        try:
            suite = parse_suite_file(suite_path)
        except SpecError:
            continue  # a broken suite reports its own error
        if needs_knowledge(suite) and key in suite.tasks:
            errors.append(_no_knowledge(suite_path, suite, suite.tasks.index(key), kb_path))
    warning = (
        f"{path}: task {key!r} has no knowledge base ({kb_path}); no suite that lists it needs one, "
        "but the expert cannot make its demonstrations without it (format: docs/knowledge.md)"
    )
    return errors, [] if errors else [warning]


def _suite_files(path: Path) -> list[Path]:
    """The suite files that may list the task file ``path``: the package's and those beside the file."""
    folders = dict.fromkeys(_identity_path(d) for d in (tasks_dir() / "suites", path.parent / "suites"))
    return [p for folder in folders if folder.is_dir() for p in sorted(folder.glob("*.yaml"))]


def _identity_path(path: Path) -> Path:
    """``path`` made absolute, so ``tasks/x.yaml`` and ``/root/tasks/x.yaml`` are one file."""
    return Path(os.path.abspath(path))


def _identity(error: SpecError) -> tuple:
    """What makes two errors the same problem: the same file (however it was named), line, key and message.

    A task file's error reached through the path the user typed (relative) and again through a suite or a
    knowledge base that loads the task by its absolute path is one problem, printed and counted once.
    """
    return (
        _identity_path(Path(error.file)),
        error.line,
        error.key,
        error.message,
        tuple(error.choices or ()),
    )


def validate_paths(
    paths: Iterable[str | Path],
    task_check: TaskCheck = parse_task,
    note: Note | None = None,
    domain_checks: Mapping[str, DomainTaskCheck] | None = None,
    warn: Note | None = None,
) -> list[SpecError]:
    """Validate files and folders (folders: every YAML below them); all problems, in file order.

    Each problem is reported once: a file that fails only because a file it depends on is broken (every
    knowledge base reads ``knowledge/_domain.yaml``, every task ``tasks/_objects.yaml``, a knowledge base its
    task) adds no second copy of that error; one note names the files it held back.

    Args:
        paths: files or directories.
        task_check: what to do with a task file (default: parse it).
        domain_checks: domain key -> what to do with a task file of ``tasks/<domain>/`` (a file of a
            domain not given is an error naming the given ones).
        note: receives one line per broken file that held others back.
        warn: receives one line per problem that is not an error (a task no suite needs a knowledge base of,
            without one).
    """
    errors: list[SpecError] = []
    seen: dict[tuple, SpecError] = {}
    held_back: dict[str, list[str]] = {}
    files: dict[Path, Path] = {}
    for path in expand_paths(paths):  # a file named twice (relative and absolute) is checked once
        files.setdefault(_identity_path(path), path)
    for path in files.values():
        twice = defined_twice(path)
        problems = [twice] if twice is not None else check_file(path, task_check, domain_checks)
        if not problems and kind_of(path) == "task":
            problems, warnings = knowledge_problems(path)
            if warn is not None:
                for line in warnings:
                    warn(line)
        for error in problems:
            known = seen.get(_identity(error))
            if known is not None:
                held_back.setdefault(known.file, []).append(path.name)
                continue
            seen[_identity(error)] = error
            errors.append(error)
    for file, dependents in held_back.items():
        if note is not None:
            note(
                f"{len(dependents)} file(s) not checked further because {file} has errors: {', '.join(dependents)}"
            )
    return errors
