"""The one place that knows where ``tasks/``, ``knowledge/`` and the committed ``leaderboard/`` live."""

from __future__ import annotations

import os
from pathlib import Path

ENV_VAR = "ABIL_BENCH_ROOT"


def data_root() -> Path:
    """The folder holding ``tasks/`` and ``knowledge/``.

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


def tasks_dir() -> Path:
    """``<root>/tasks``."""
    return data_root() / "tasks"


def knowledge_dir() -> Path:
    """``<root>/knowledge``."""
    return data_root() / "knowledge"


def knowledge_file(key: str) -> Path:
    """The knowledge base of task ``key``: ``knowledge/<key>.yaml``, else the one ``knowledge/<suite>/<key>.yaml``.

    Each suite whose tasks are not Mini-BEHAVIOR's keeps its knowledge in its own folder (``knowledge/babyai/``)
    with its own ``_domain.yaml``. Without any match (or with several) the top-level path is returned, so a
    caller's "no knowledge base" message names where to write it.
    """
    top = knowledge_dir() / f"{key}.yaml"
    if top.is_file():
        return top
    found = sorted(knowledge_dir().glob(f"*/{key}.yaml"))
    return found[0] if len(found) == 1 else top


def committed_leaderboard() -> Path | None:
    """The checkout's ``leaderboard/`` (the committed leaderboards), or ``None`` outside a checkout.

    ``abil-bench run`` never writes there; ``abil-bench publish`` is the one way in.
    """
    checkout = Path(__file__).resolve().parent.parent
    folder = checkout / "leaderboard"
    return folder if (checkout / "pyproject.toml").is_file() and folder.is_dir() else None
