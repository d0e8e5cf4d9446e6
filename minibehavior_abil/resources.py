"""The one place that knows where ``tasks/``, ``knowledge/`` and the committed ``leaderboard/`` live.

Lookup order, first match wins:

1. ``ABIL_BENCH_ROOT`` (:data:`ENV_VAR`): a folder holding ``tasks/`` and ``knowledge/`` that *replaces* the
   shipped data (a whole edited copy; the tests use it);
2. else the repository checkout this package sits in (an editable install: ``<checkout>/tasks``), else the copy
   packaged inside the wheel (``minibehavior_abil/_data``).

``ABIL_BENCH_EXTRA`` (:data:`EXTRA_VAR`) *adds* folders (separated by ``os.pathsep``, ``:`` on Linux), each
with a ``tasks/`` and/or ``knowledge/`` of its own, after that root: their task files register beside the
shipped ones and their knowledge bases are found by key. The catalog (``tasks/_objects.yaml``), the domain
(``knowledge/_domain.yaml``), the perturbation kinds and the suites are always the root's. A task key (or a
knowledge base) that two folders define is an error naming both files (``abil-bench validate``, ``list``);
the root's file is the one loaded, so an extra folder never silently changes a shipped task.
"""

from __future__ import annotations

import os
from pathlib import Path

ENV_VAR = "ABIL_BENCH_ROOT"
EXTRA_VAR = "ABIL_BENCH_EXTRA"


def data_root() -> Path:
    """The folder holding the shipped (or replacing) ``tasks/`` and ``knowledge/``.

    Order: the ``ABIL_BENCH_ROOT`` environment variable, the repository checkout this package sits in
    (an editable install), then the copy packaged inside the wheel (``minibehavior_abil/_data``).
    """
    override = os.environ.get(ENV_VAR)
    if override:
        return Path(override)
    package = Path(__file__).resolve().parent
    checkout = package.parent
    if (checkout / "tasks").is_dir() and (checkout / "pyproject.toml").is_file():
        return checkout
    return package / "_data"


def extra_roots() -> list[Path]:
    """The folders ``ABIL_BENCH_EXTRA`` adds, in the order given (empty entries ignored)."""
    text = os.environ.get(EXTRA_VAR, "")
    return [Path(part) for part in text.split(os.pathsep) if part.strip()]


def data_roots() -> list[Path]:
    """:func:`data_root`, then :func:`extra_roots`: the search order of task files and knowledge bases."""
    return [data_root(), *extra_roots()]


def tasks_dir() -> Path:
    """``<root>/tasks``: the catalog, the suites and the shipped task files."""
    return data_root() / "tasks"


def knowledge_dir() -> Path:
    """``<root>/knowledge``: the domain, the perturbation kinds and the shipped knowledge bases."""
    return data_root() / "knowledge"


def task_dirs() -> list[Path]:
    """``<root>/tasks`` of every data root, in search order."""
    return [root / "tasks" for root in data_roots()]


def knowledge_dirs() -> list[Path]:
    """``<root>/knowledge`` of every data root, in search order."""
    return [root / "knowledge" for root in data_roots()]


def task_file(key: str) -> Path:
    """The task file of ``key``: the first ``<root>/tasks/<key>.yaml`` that exists (else the root's path, so
    a caller's "unknown task" message names where to write it)."""
    for folder in task_dirs():
        path = folder / f"{key}.yaml"
        if path.is_file():
            return path
    return tasks_dir() / f"{key}.yaml"


def knowledge_file(key: str) -> Path:
    """The knowledge base of task ``key``: the first ``knowledge/<key>.yaml`` of the data roots, else the one
    ``knowledge/<suite>/<key>.yaml``.

    Each suite whose tasks are not Mini-BEHAVIOR's keeps its knowledge in its own folder (``knowledge/babyai/``)
    with its own ``_domain.yaml``. Without any match (or with several) the root's top-level path is returned, so
    a caller's "no knowledge base" message names where to write it.
    """
    for folder in knowledge_dirs():
        path = folder / f"{key}.yaml"
        if path.is_file():
            return path
    found = sorted(p for folder in knowledge_dirs() for p in folder.glob(f"*/{key}.yaml"))
    return found[0] if len(found) == 1 else knowledge_dir() / f"{key}.yaml"


def committed_leaderboard() -> Path | None:
    """The checkout's ``leaderboard/`` (the committed leaderboards), or ``None`` outside a checkout.

    ``abil-bench run`` never writes there; ``abil-bench publish`` is the one way in.
    """
    checkout = Path(__file__).resolve().parent.parent
    folder = checkout / "leaderboard"
    return folder if (checkout / "pyproject.toml").is_file() and folder.is_dir() else None
