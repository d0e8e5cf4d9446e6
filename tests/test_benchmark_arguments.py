"""Benchmark scripts reject bad command lines with one line before they train anything."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ABLATION = Path(__file__).resolve().parents[1] / "benchmarks" / "config_ablation.py"


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--suite", "nope"], "unknown suite 'nope'"),
        (["--tasks", "nope"], "unknown task 'nope'"),
        (["--methods", "bc", "nope"], "unknown method 'nope'"),
        (["--configs", "-", "layers"], "expected FIELD=VALUE"),
        (["--configs", "-", "lr=-1"], "--configs 'lr=-1' for bc: BCConfig.lr=-1"),
    ],
)
def test_config_ablation_rejects_bad_arguments(arguments: list[str], message: str) -> None:
    done = subprocess.run(
        [sys.executable, str(ABLATION), "--methods", "bc", *arguments],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 1
    assert done.stdout == ""  # nothing trained: not even the table's header
    assert message in done.stderr
    assert "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
