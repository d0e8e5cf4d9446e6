"""The machine a job ran on, as row columns: CPU model, torch version and torch's thread count.

Same machine and seed give identical rows; across CPUs floating-point differences (amplified by early stopping)
can move a cell, so every row says where it was computed.
"""

from __future__ import annotations

import platform
from pathlib import Path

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
