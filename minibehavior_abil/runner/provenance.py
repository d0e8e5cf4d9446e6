"""Provenance stamped on every planned job and its rows: the checkout's commit and the run's date."""

from __future__ import annotations

import datetime as dt
import subprocess
from pathlib import Path


def git_commit() -> str:
    """The checkout's commit (with ``-dirty`` when it has uncommitted changes), or ``unknown``."""
    try:
        commit = _git("rev-parse", "--short=12", "HEAD")
        dirty = _git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("-dirty" if dirty else "")


def _git(*args: str) -> str:
    """The stripped output of ``git ARGS`` run in this package's folder (raises when git fails)."""
    here = Path(__file__).resolve().parent
    result = subprocess.run(["git", *args], cwd=here, capture_output=True, text=True, timeout=5, check=True)
    return result.stdout.strip()


def run_date() -> str:
    """Now, in UTC, to the second (ISO 8601): the ``date`` of a run's new rows."""
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
