"""Benchmark scripts: bad command lines get one line before anything is trained; measured_time's sums; the
FLOP-rate table of learner_speed.py --quick."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import pytest
from synthetic_rows import make_row

from minibehavior_abil.reporting.rows import format_csv

ABLATION = Path(__file__).resolve().parents[1] / "benchmarks" / "config_ablation.py"


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--suite", "nope"], "unknown suite 'nope'"),
        (["--tasks", "nope"], "unknown task 'nope'"),
        (["--methods", "bc", "nope"], "unknown method 'nope'"),
        (["--configs", "-", "layers"], "expected FIELD=VALUE"),
        (["--configs", "-", "lr=-1"], "--configs 'lr=-1' for bc: BCConfig.lr=-1"),
        (["--validation-seed", "1000"], "validation seeds 1000000000..1000000049 (validation seed 1000"),
        (["--validation-seed", "0"], "100 episodes) overlap the validation seeds 0..49 (validation seed 0"),
        (["--seed", "1000"], "demonstration seeds 1000000000..1000000099 (learner seed 1000, 100 episodes)"),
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


MEASURED = ABLATION.with_name("measured_time.py")


def run_measured(*arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(MEASURED), *arguments], capture_output=True, text=True, timeout=120, check=False
    )


def test_measured_time_counts_a_training_once_per_split_and_an_evaluation_once_per_variant(
    tmp_path: Path,
) -> None:
    rows = [
        # one bc training evaluated on base (two splits share it) and gen
        make_row(
            split="basic", eval_variant="base", train_seconds=30.0, seconds_per_episode=0.5, episodes=10
        ),
        make_row(split="compositional", eval_variant="base", train_seconds=30.0, seconds_per_episode=0.5),
        make_row(split="gen", eval_variant="gen", train_seconds=30.0, seconds_per_episode=0.25, episodes=10),
        make_row(seed=1, train_seconds=50.0, seconds_per_episode=0.0),  # a second bc training
        make_row(method="abil-bc", demos=50, train_seconds=20.0, seconds_per_episode=0.0),
    ]
    csv_path = tmp_path / "board.csv"
    csv_path.write_text(format_csv(rows), encoding="utf-8")
    done = run_measured(str(csv_path), "--workers", "2")
    assert done.returncode == 0, done.stderr
    assert "| bc | 100 | 2 | 80 | 30 | 50 | 40 | 8 |" in done.stdout  # 5 s on base + 2.5 s on gen, shown as 8
    assert "| abil-bc | 50 | 1 | 20 | 20 | 20 | 20 | 0 |" in done.stdout
    assert "about 1 minutes on 2 worker(s)" in done.stdout  # (80 + 20 + 7.5) s / 2 workers


def test_measured_time_gives_cpu_seconds_where_rows_record_them(tmp_path: Path) -> None:
    rows = [
        make_row(train_seconds=40.0, train_cpu_seconds=20.0, seconds_per_episode=1.0, episodes=10),
        make_row(seed=1, train_seconds=10.0, seconds_per_episode=0.0),  # written before CPU time was kept
    ]
    rows[0] = dataclasses.replace(rows[0], eval_cpu_seconds=5.0)
    csv_path = tmp_path / "board.csv"
    csv_path.write_text(format_csv(rows), encoding="utf-8")
    done = run_measured(str(csv_path))
    assert done.returncode == 0, done.stderr
    assert "recorded by 1 of 2 trainings and 1 of 2 evaluations: 25 s against 50 s" in done.stdout
    assert "(CPU / wall 0.50:" in done.stdout


def test_measured_time_names_a_file_that_is_not_a_leaderboard(tmp_path: Path) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("task,method\nx,bc\n", encoding="utf-8")
    done = run_measured(str(bad))
    assert done.returncode == 1
    assert f"{bad}: missing column(s)" in done.stderr and "train_seconds" in done.stderr
    assert "Traceback" not in done.stderr


LEARNER_SPEED = ABLATION.with_name("learner_speed.py")
NETWORKS = (
    "bc",
    "dt",
    "abil perception (abil-bc)",
    "abil perception (abil-dt)",
    "abil-bc head",
    "abil-dt head",
)


def test_learner_speed_quick_prints_each_networks_flop_rate_beside_the_matmul_ceiling() -> None:
    done = subprocess.run(
        [sys.executable, str(LEARNER_SPEED), "--quick"],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    ceilings = [line for line in lines if re.match(r"(fp32|bf16) matmul .*: +\d+\.\d GFLOP/s", line)]
    assert len(ceilings) == 2, done.stdout
    header = next(line for line in lines if line.startswith("network"))
    assert "GFLOP/s" in header and "/ fp32 matmul" in header
    for network in NETWORKS:
        row = next((line for line in lines if line.startswith(network + " ")), None)
        assert row is not None, f"no row for {network}:\n{done.stdout}"
        *_, gflops, ceiling, ratio = row.split()
        assert float(gflops) > 0 and float(ceiling) > 0 and float(ratio) > 0  # no network counts 0 FLOPs
