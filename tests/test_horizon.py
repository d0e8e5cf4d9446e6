"""``abil-bench horizon``: the expert's lengths on one task and the horizon the project's rule gives."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from cli_invoke import invoke

import minibehavior_abil
from minibehavior_abil.experts.report import measure, rule_horizon
from minibehavior_abil.spec.task import all_specs, load_task

CHEAP = "installing_a_printer"
PACKAGE_PARENT = Path(minibehavior_abil.__file__).resolve().parents[1]


@pytest.mark.parametrize(
    ("worst", "horizon"), [(1, 10), (9, 10), (10, 20), (100, 110), (114, 130), (262, 290)]
)
def test_the_rule_is_the_next_multiple_of_ten_at_or_above_1_1_times_the_worst_case(worst, horizon):
    assert rule_horizon(worst) == horizon
    assert horizon >= 1.1 * worst - 1e-9 and horizon - 10 < 1.1 * worst - 1e-9


def test_every_shipped_horizon_is_a_multiple_of_ten():
    """The rule is what every shipped horizon was set by: each is a multiple of ten."""
    assert all(spec.max_steps % 10 == 0 for spec in all_specs())


def test_measure_runs_past_max_steps_and_flags_a_short_horizon():
    spec = load_task(CHEAP)
    row = measure(replace(spec, max_steps=8), range(4))
    assert len(row.solved) == 4 and max(row.solved) > 8  # not cut off at the too-short horizon
    seed, worst = row.worst
    assert worst == max(row.solved) and dict(row.lengths)[seed] == worst
    assert row.horizon == rule_horizon(worst) and not row.meets_rule


def test_horizon_command_reports_lengths_and_the_rule():
    result = invoke("horizon", CHEAP, "--seeds", "3")
    assert result.exit_code == 0, result.output
    lines = {line.split("|")[1].strip(): line for line in result.output.splitlines() if line.startswith("| ")}
    assert set(lines) >= {"base", "gen"}
    base = [cell.strip() for cell in lines["base"].split("|")[1:-1]]
    row = measure(load_task(CHEAP), range(3))
    assert base == [
        "base", "3/3", str(min(row.solved)), f"{sum(row.solved) / 3:.1f}", str(row.worst[1]),
        str(row.worst[0]), str(row.horizon), "30", "yes",
    ]  # fmt: skip


def test_horizon_command_on_one_variant_and_bad_input():
    result = invoke("horizon", CHEAP, "--variant", "gen", "--seeds", "2", "--start", "5")
    assert result.exit_code == 0 and "seeds 5..6" in result.output and "| base |" not in result.output
    bad = invoke("horizon", CHEAP, "--variant", "n9")
    assert bad.exit_code == 2 and "unknown variant 'n9'" in bad.output and "base, gen" in bad.output
    assert invoke("horizon", CHEAP, "--seeds", "0").exit_code == 2


def test_a_task_file_below_the_rule_exits_1_saying_so(data_copy):
    path = data_copy / "tasks" / f"{CHEAP}.yaml"
    path.write_text(path.read_text().replace("max_steps: 30", "max_steps: 10"))
    env = {**os.environ, "ABIL_BENCH_ROOT": str(data_copy), "PYTHONPATH": str(PACKAGE_PARENT)}
    command = [
        sys.executable,
        "-m",
        "minibehavior_abil",
        "horizon",
        CHEAP,
        "--seeds",
        "3",
        "--variant",
        "base",
    ]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "too short: base: max_steps 10 <" in result.stdout and "| no |" in result.stdout
