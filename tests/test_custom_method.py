"""docs/custom_method.md works: its command scores examples/frequency_baseline.py, and so does the entry point.

The command is read from the document itself (only ``--out``, ``--cache`` and ``--jobs`` are added, to keep the
results out of the committed leaderboard), so the documentation cannot drift from what is tested.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

from minibehavior_abil.reporting.rows import read_rows

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "custom_method.md"
METHOD = "frequency_baseline:FrequencyLearner"


def documented_command() -> tuple[dict[str, str], list[str]]:
    """(environment assignments, ``abil-bench`` arguments) of the document's run command."""
    lines = [line for line in DOC.read_text(encoding="utf-8").splitlines() if "abil-bench run" in line]
    command = next(line for line in lines if re.match(r"^PYTHONPATH=\S+ abil-bench run ", line))
    words = shlex.split(command)
    env = dict(word.split("=", 1) for word in words[: words.index("abil-bench")])
    return env, words[words.index("abil-bench") + 1 :]


def abil_bench(args: list[str], tmp_path: Path, pythonpath: list[str]) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([*pythonpath, os.environ.get("PYTHONPATH", "")])}
    where = ["--out", str(tmp_path / "lb"), "--cache", str(tmp_path / "cache"), "--jobs", "2"]
    result = subprocess.run(
        [sys.executable, "-m", "minibehavior_abil", *args, *where],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Traceback" not in result.stderr, result.stderr[-3000:]
    return result


def test_the_documented_command_scores_the_example(tmp_path):
    env, args = documented_command()
    assert env == {"PYTHONPATH": "examples"} and args == ["run", "--preset", "smoke", "--methods", METHOD]
    abil_bench(args, tmp_path, [str(REPO / env["PYTHONPATH"])])
    rows = read_rows(tmp_path / "lb" / "minibehavior-smoke.csv")
    assert {row.method for row in rows} == {METHOD}
    assert {(row.split, row.task, row.eval_variant) for row in rows} == {
        ("basic", "installing_a_printer", "base"),
        ("gen", "installing_a_printer", "gen"),
        ("basic", "opening_packages", "base"),
        ("gen", "opening_packages", "gen"),
        ("compositional", "opening_packages", "base"),
        ("compositional", "opening_packages", "n3"),
    }
    assert all(row.episodes == 3 and row.demos == 4 and 0 <= row.success_rate <= 1 for row in rows)
    text = (tmp_path / "lb" / "minibehavior-smoke.md").read_text(encoding="utf-8")
    assert re.search(rf"^\| {re.escape(METHOD)} +\| Basic +\| 0\.\d{{3}} ", text, re.M)  # summary row
    assert f"| {METHOD} Basic" in text  # a column of the main table
    assert text.count(METHOD) >= 5  # summary, main table, compositional table, timing, coverage


def test_an_entry_point_registers_a_short_name(tmp_path):
    """What ``pip install`` of a package declaring the documented entry point leaves on the path."""
    dist = tmp_path / "site" / "frequency_plugin-0.1.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: frequency-plugin\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(f"[minibehavior_abil.learners]\nfrequency = {METHOD}\n")
    assert '[project.entry-points."minibehavior_abil.learners"]' in DOC.read_text(encoding="utf-8")
    args = [
        "run",
        "--preset",
        "smoke",
        "--methods",
        "frequency",
        "--tasks",
        "installing_a_printer",
        "--splits",
        "basic",
        "--set",
        "frequency.smoothing=1",
    ]
    abil_bench(args, tmp_path, [str(REPO / "examples"), str(tmp_path / "site")])
    (row,) = read_rows(tmp_path / "lb" / "minibehavior-smoke.csv")
    assert (row.method, row.task, row.split) == ("frequency", "installing_a_printer", "basic")
