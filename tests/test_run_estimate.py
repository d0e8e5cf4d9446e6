"""The time ``abil-bench run`` announces: from the rows its CSV already has, else from the preset's minutes."""

from __future__ import annotations

import math

import pytest
from synthetic_rows import make_row

from minibehavior_abil.reporting.rows import upsert_rows
from minibehavior_abil.reporting.timing import job_seconds
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs
from minibehavior_abil.runner.suite import announce, estimated_seconds, leaderboard_csv


def test_a_training_counts_once_and_each_of_its_evaluations_once() -> None:
    rows = [
        make_row(
            split="basic", eval_variant="base", train_seconds=100.0, seconds_per_episode=0.5, episodes=10
        ),
        make_row(split="gen", eval_variant="gen", train_seconds=100.0, seconds_per_episode=1.0, episodes=10),
        make_row(
            split="other", eval_variant="gen", train_seconds=100.0, seconds_per_episode=1.0, episodes=10
        ),
        make_row(seed=1, train_seconds=300.0, seconds_per_episode=0.0),
        make_row(seed=2, train_seconds=math.nan),  # not measured: left out
        make_row(method="dt", demos=1000, train_seconds=50.0, seconds_per_episode=0.0),
    ]
    assert job_seconds(rows) == {("bc", 100): (100 + 5 + 10 + 300) / 2, ("dt", 1000): 50.0}


def test_a_row_with_cpu_seconds_is_priced_by_them_not_by_its_wall_time() -> None:
    """Wall seconds on a loaded machine overstate a job; its worker's CPU seconds are what it costs alone."""
    rows = [
        make_row(
            train_seconds=300.0,
            train_cpu_seconds=120.0,
            seconds_per_episode=1.0,
            episodes=10,
            eval_cpu_seconds=4.0,
        ),
        make_row(seed=1, train_seconds=80.0, seconds_per_episode=0.5, episodes=10),  # older row: wall time
    ]
    assert job_seconds(rows) == {("bc", 100): (120 + 4 + 80 + 5) / 2}


def options(tmp_path) -> RunOptions:
    return RunOptions(preset="smoke", methods=("bc",), jobs=2, out=tmp_path / "lb", cache=tmp_path / "cache")


def test_the_estimate_uses_the_measured_jobs_of_the_csv(tmp_path, capsys) -> None:
    run = options(tmp_path)
    planned = plan_jobs(run)
    measured = make_row(preset="smoke", demos=4, train_seconds=600.0, seconds_per_episode=0.0, episodes=3)
    upsert_rows(leaderboard_csv(run), [measured])
    announce(run, planned)
    minutes = len(planned) * 600 / 2 / 60
    assert (
        f"roughly {minutes:.0f} min on 2 worker(s) (from the finished jobs' measured CPU times, for a quiet machine)"
        in capsys.readouterr().err
    )


def test_without_rows_the_estimate_is_the_presets_share(tmp_path, capsys) -> None:
    run = options(tmp_path)
    planned = plan_jobs(run)
    announce(run, planned)
    err = capsys.readouterr().err
    assert f"{len(planned)} jobs (minibehavior, preset smoke)" in err
    assert "measured times" not in err and ("roughly" in err or "under a minute" in err)


SMOKE_SECONDS = 14.5
"""The whole smoke preset (its 12 jobs, ``--jobs 2``) as measured in issue 27 on a quiet 2-core machine."""
SMOKE_JOBS = 12


@pytest.mark.parametrize(("methods", "jobs"), [((), 2), (("bc",), 1), (("abil-bc", "dt"), 2)])
def test_a_smoke_plans_estimate_is_within_3x_of_its_measured_time(tmp_path, methods, jobs) -> None:
    """Without rows to go by, the estimate is close (a factor of 3) to the measured time of the same jobs: the
    preset's measured seconds per job, times the plan's jobs, over its workers. It once said 3 min for 14.5 s."""
    chosen = {"methods": methods} if methods else {}  # none: the preset's methods
    run = RunOptions(preset="smoke", jobs=jobs, out=tmp_path / "lb", cache=tmp_path / "cache", **chosen)
    planned = plan_jobs(run)
    assert len(plan_jobs(RunOptions(preset="smoke"))) == SMOKE_JOBS  # the plan the measurement was made on
    seconds, from_rows = estimated_seconds(run, planned)
    expected = SMOKE_SECONDS * 2 / SMOKE_JOBS * len(planned) / min(jobs, len(planned))
    assert from_rows == 0 and seconds is not None
    assert expected / 3 <= seconds <= expected * 3, (seconds, expected)
