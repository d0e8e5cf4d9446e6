"""Provenance stamped on every planned job and its rows: the checkout's commit, the run's date, and the machine a
job ran on (CPU model, torch version and torch's thread count).

Same machine and seed give identical rows; across CPUs floating-point differences (amplified by early stopping)
can move a cell, so every row says where it was computed.
"""

from __future__ import annotations

import datetime as dt
import platform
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


CPUINFO = Path("/proc/cpuinfo")


def machine_columns() -> dict[str, str | int]:
    """``cpu_model``, ``torch_version`` and ``torch_threads`` of this process (call it where the job runs)."""
    import torch

    return {
        "cpu_model": cpu_model(),
        "torch_version": torch.__version__,
        "torch_threads": torch.get_num_threads(),
    }


def cpu_model() -> str:
    """The first ``model name`` of ``/proc/cpuinfo`` (Linux), else ``platform.processor()``, else the machine type."""
    try:
        lines = CPUINFO.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:  # not Linux, or no procfs: the portable, vaguer answer
        lines = []
    for line in lines:
        name, _, value = line.partition(":")
        if name.strip() == "model name" and value.strip():
            return " ".join(value.split())
    return platform.processor() or platform.machine()
