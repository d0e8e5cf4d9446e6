"""Validate data files (catalog, tasks, suites, knowledge bases) and report every problem as a :class:`SpecError`.

Used by ``abil-bench validate``. Dispatch by file: ``tasks/_objects.yaml`` is the catalog, ``tasks/suites/*.yaml``
suites, ``knowledge/*.yaml`` knowledge bases, any other YAML a task file, which is also sampled (three seeds per
variant) so that impossible placements are caught before an environment is built. Parsers written by other
modules (suites, knowledge bases) are imported lazily and skipped with a note when they do not exist yet.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable
from pathlib import Path

from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.catalog import Catalog, load_catalog, parse_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import parse_task_file

SAMPLE_SEEDS = (0, 1, 2)
Note = Callable[[str], None]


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
    """``"catalog"``, ``"suite"``, ``"knowledge"``, ``"babyai_task"`` or ``"task"``, from the name and folder."""
    if path.name == "_objects.yaml":
        return "catalog"
    if path.parent.name == "suites":
        return "suite"
    if path.parent.name == "babyai" and path.parent.parent.name == "tasks":
        return "babyai_task"
    if path.parent.name == "knowledge":
        return "knowledge"
    return "task"


def _optional(module: str, function: str, path: Path, note: Note) -> Callable | None:
    try:
        return getattr(importlib.import_module(module), function)
    except ModuleNotFoundError as exc:
        if exc.name is None or not module.startswith(exc.name):
            raise
    note(f"{path}: skipped ({module} is not available yet)")
    return None


def _catalog_for(path: Path) -> Catalog:
    """The catalog next to a task file if there is one (a copied tasks folder), else the package's."""
    local = path.parent / "_objects.yaml"
    if local.is_file() and local.resolve() != (tasks_dir() / "_objects.yaml").resolve():
        return parse_catalog(local)
    return load_catalog()


def check_sampling(path: Path, catalog: Catalog) -> list[SpecError]:
    """Parse a task file, then sample a layout of every variant with seeds 0..2."""
    import numpy as np

    from minibehavior_abil.env.sampler import SamplingError, plan_init, sample_world

    errors = []
    for spec in parse_task_file(path, catalog=catalog):
        try:
            plan = plan_init(spec, catalog)
            for seed in SAMPLE_SEEDS:
                sample_world(spec, catalog, np.random.default_rng(seed), plan)
        except SamplingError as exc:
            reason = str(exc).removeprefix(f"{spec.path}: ")
            errors.append(
                SpecError(path, f"impossible placement in variant {spec.variant!r}: {reason}", key="init")
            )
        except Exception as exc:  # an engine failure on valid-looking data is still a problem of this file
            errors.append(SpecError(path, f"cannot build variant {spec.variant!r}: {type(exc).__name__}: {exc}",
                                    key="init"))  # fmt: skip
    return errors


def check_babyai_sampling(path: Path) -> list[SpecError]:
    """Parse a BabyAI task file, then lay out every variant with seeds 0..2 on minigrid's level."""
    from minibehavior_abil.env.babyai.env import BabyAIEnv
    from minibehavior_abil.spec.babyai import parse_task_file as parse_babyai_file

    errors = []
    for spec in parse_babyai_file(path):
        try:
            env = BabyAIEnv(spec)
            for seed in SAMPLE_SEEDS:
                env.reset(seed=seed)
        except Exception as exc:  # an engine failure on valid-looking data is still a problem of this file
            errors.append(
                SpecError(path, f"cannot build variant {spec.variant!r}: {type(exc).__name__}: {exc}")
            )
    return errors


def check_file(path: str | Path, note: Note | None = None) -> list[SpecError]:
    """Validate one file; problems are returned, never raised."""
    path = Path(path)
    note = note or (lambda message: None)
    if not path.is_file():
        return [SpecError(path, "no such file" if not path.exists() else "not a file")]
    kind = kind_of(path)
    try:
        if kind == "catalog":
            parse_catalog(path)
        elif kind == "task":
            return check_sampling(path, _catalog_for(path))
        elif kind == "babyai_task":
            return check_babyai_sampling(path)
        else:
            module = "minibehavior_abil.spec.suite" if kind == "suite" else "minibehavior_abil.spec.knowledge"
            function = "parse_suite_file" if kind == "suite" else "parse_knowledge_file"
            parser = _optional(module, function, path, note)
            if parser is not None:
                parser(path)
    except SpecError as exc:
        return [exc]
    except (OSError, UnicodeDecodeError) as exc:
        return [SpecError(path, f"cannot read file: {exc}")]
    except Exception as exc:  # a parser bug must not hide the other files' results
        return [SpecError(path, f"unexpected {type(exc).__name__} while validating: {exc}")]
    return []


def validate_paths(paths: Iterable[str | Path], note: Note | None = None) -> list[SpecError]:
    """Validate files and folders (folders: every YAML below them); all problems, in file order.

    Args:
        paths: files or directories.
        note: called with informational messages (e.g. a file skipped because its parser is not written yet).
    """
    return [error for path in expand_paths(paths) for error in check_file(path, note)]
