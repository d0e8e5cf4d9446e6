"""Failures a method author can fix (issue 27.4): a failing job's traceback is kept beside the failures CSV and
named (or, with ``--verbose``, printed) at the end of the run; the runner makes a checkpoint's folder before
``save``, so a learner written from docs/custom_method.md alone works on a fresh cache.

Commands run in subprocesses (``python -m minibehavior_abil``) with ``tests/methods`` on ``PYTHONPATH`` and one
job each (its learner trains instantly).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import minibehavior_abil
from minibehavior_abil.reporting.rows import read_rows

REPO = Path(minibehavior_abil.__file__).resolve().parents[1]
FAILING = "failing_method:FailingLearner"
PLAIN_SAVE = "plain_save_method:PlainSaveLearner"
ONE_JOB = ("run", "--preset", "smoke", "--splits", "basic", "--jobs", "1")


def abil_bench(*args: str | Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(REPO / "tests" / "methods")])}
    command = [sys.executable, "-m", "minibehavior_abil", *map(str, args)]
    return subprocess.run(command, cwd=REPO, env=env, capture_output=True, text=True, timeout=600)


def test_a_failing_jobs_traceback_is_kept_named_and_printed_with_verbose(tmp_path):
    out, cache = tmp_path / "lb", tmp_path / "cache"
    args = (*ONE_JOB, "--methods", FAILING, "--tasks", "opening_packages", "--out", out, "--cache", cache)
    result = abil_bench(*args)
    assert result.returncode == 1, result.stderr[-3000:]
    assert "Traceback" not in result.stderr  # the summary stays short without --verbose
    (kept,) = (out / "minibehavior-smoke-failures").iterdir()
    assert kept.name == "failing_method_FailingLearner-opening_packages-base-4demos-s0.txt"
    text = kept.read_text(encoding="utf-8")
    assert text.startswith(f"{FAILING} opening_packages/base seed 0\nSpecError: ")
    assert "Traceback (most recent call last)" in text
    assert 'failing_method.py", line' in text and "in fit" in text  # the frame the author has to fix
    assert f"traceback: {kept}" in result.stderr

    verbose = abil_bench(*args, "--verbose")
    assert verbose.returncode == 1, verbose.stderr[-3000:]
    assert (
        "Traceback (most recent call last)" in verbose.stderr and 'failing_method.py", line' in verbose.stderr
    )

    fixed = abil_bench(*args, "--set", f"{FAILING}.fail_on=none")
    assert fixed.returncode == 0, fixed.stderr[-3000:]
    assert not (out / "minibehavior-smoke-failures").exists()
    assert not (out / "minibehavior-smoke-failures.csv").exists()


def test_a_learner_that_saves_with_plain_open_works_on_a_fresh_cache(tmp_path):
    out, cache = tmp_path / "lb", tmp_path / "fresh-cache"
    args = (
        *ONE_JOB,
        "--methods",
        PLAIN_SAVE,
        "--tasks",
        "installing_a_printer",
        "--out",
        out,
        "--cache",
        cache,
    )
    result = abil_bench(*args)
    assert result.returncode == 0, result.stderr[-3000:]
    (row,) = read_rows(out / "minibehavior-smoke.csv")
    assert row.method == PLAIN_SAVE
    (checkpoint,) = (cache / "checkpoints").glob("*.pt")
    assert b'"job"' in checkpoint.read_bytes()  # the meta the runner hands to save
    assert "found in the cache" in abil_bench(*args).stderr  # sealed and loaded back on a rerun
