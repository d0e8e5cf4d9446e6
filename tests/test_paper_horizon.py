"""Success at the paper's horizon (issue 31.3): from each episode's step to success, in the rows, on the page."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest
from synthetic_rows import SUITE, golden_rows, make_row

from minibehavior_abil.evaluation import evaluate, success_rate_within
from minibehavior_abil.paper import horizons
from minibehavior_abil.paper.horizons import paper_horizon
from minibehavior_abil.reporting.leaderboard import render_markdown
from minibehavior_abil.reporting.rows import ResultRow, read_rows, upsert_rows
from minibehavior_abil.runner.cache import read_record
from minibehavior_abil.runner.jobs import result_path
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs
from minibehavior_abil.runner.stages import SUCCESS_STEPS, run_job

SPEC = SimpleNamespace(key="countdown", variant="base")
MAX_STEPS = 12


class CountdownEnv:
    """A stub env whose goal holds after ``seed`` steps (never when ``seed`` is above ``MAX_STEPS``)."""

    task = SPEC

    def __init__(self, spec: Any = None) -> None:
        self.goal_step, self.step_count = 0, 0

    def reset(self, seed: int) -> tuple[dict, dict]:
        self.goal_step, self.step_count = seed, 0
        return {}, {"success": False, "goal_fraction": 0.0}

    def step(self, action: int) -> tuple[dict, float, bool, bool, dict]:
        self.step_count += 1
        success = self.step_count >= self.goal_step
        info = {"success": success, "goal_fraction": float(success)}
        return {}, float(success), success, not success and self.step_count >= MAX_STEPS, info

    def close(self) -> None:
        pass


class OneByOne:
    """A policy run one episode at a time."""

    def reset(self, task: Any) -> None:
        pass

    def act(self, obs: dict, info: dict) -> int:
        return 0


class Lockstep(OneByOne):
    """A policy run in lockstep (``reset_many`` / ``act_many``)."""

    def reset_many(self, task: Any, count: int) -> None:
        pass

    def act_many(self, slots: list[int], observations: list[dict], infos: list[dict]) -> list[int]:
        return [0] * len(slots)


@pytest.mark.parametrize("policy", [OneByOne(), Lockstep()], ids=["one-by-one", "lockstep"])
def test_an_episode_that_succeeds_at_step_k_counts_from_horizon_k(policy: OneByOne) -> None:
    summary = evaluate(policy, SPEC, "base", [5, 9, 20], make_env=CountdownEnv)
    assert summary.success_steps == (5, 9, None)  # seed 20's goal lies beyond MAX_STEPS
    assert [summary.success_rate_at(h) for h in (4, 5, 8, 9, MAX_STEPS)] == [0.0, 1 / 3, 1 / 3, 2 / 3, 2 / 3]
    assert summary.success_rate_at(MAX_STEPS) == summary.success_rate


def test_success_within_needs_episodes() -> None:
    with pytest.raises(ValueError, match="no evaluation episodes"):
        success_rate_within([], 10)


def test_paper_horizons_are_the_papers_max_steps() -> None:
    assert paper_horizon("sorting_books", "base", "bc") == 80
    assert paper_horizon("opening_packages", "n3", "abil-dt") == 80
    assert paper_horizon("throwing_away_leftovers", "n1", "dt") == 30
    assert paper_horizon("boxing_books_up_for_storage", "gen", "dt") == 100
    assert paper_horizon("boxing_books_up_for_storage", "gen", "abil-dt") == 110  # the ABIL scripts' cap
    assert paper_horizon("unlock", "gen", "bc") == 30  # BabyAI: the paper's 30-step cap
    assert paper_horizon("storing_food", "base", "bc") is None  # not one of the paper's fifteen


@pytest.fixture(scope="module")
def expert_job(tmp_path_factory) -> tuple[Any, Path]:
    """One smoke job of the expert (no training) on installing_a_printer, run once into a cache."""
    cache = tmp_path_factory.mktemp("cache")
    (job,) = plan_jobs(
        RunOptions(suite="minibehavior", preset="smoke", tasks=("installing_a_printer",), methods=("expert",))
    )
    run_job(job, cache)
    return job, cache


def test_the_row_column_is_the_share_of_the_same_episodes(expert_job, monkeypatch) -> None:
    job, cache = expert_job
    for target in job.targets:
        steps = read_record(result_path(job, target, cache))[SUCCESS_STEPS]
        assert len(steps) == job.eval_episodes and all(s is not None for s in steps)  # the expert succeeds
    cut = min(min(read_record(result_path(job, t, cache))[SUCCESS_STEPS]) for t in job.targets)
    monkeypatch.setattr(horizons, "paper_horizon", lambda task, variant, method: cut)
    rows = run_job(job, cache)  # the cached evaluation records, a row per target at the patched horizon
    for target, row in zip(job.targets, rows, strict=True):
        steps = read_record(result_path(job, target, cache))[SUCCESS_STEPS]
        assert row["paper_horizon_success"] == sum(s <= cut for s in steps) / len(steps)
        assert SUCCESS_STEPS not in row  # the steps stay in the evaluation record
        ResultRow(**row)  # a valid row
    values = [row["paper_horizon_success"] for row in rows]
    assert max(values) > 0 and min(values) < 1  # the cut falls inside the episodes, so the test can fail


@pytest.mark.parametrize("horizon", [None, 31], ids=["no paper horizon", "longer than ours"])
def test_the_row_column_is_nan_without_a_comparable_horizon(expert_job, monkeypatch, horizon) -> None:
    job, cache = (
        expert_job  # installing_a_printer runs 30 steps: at 31 an episode cut off might have succeeded
    )
    monkeypatch.setattr(horizons, "paper_horizon", lambda task, variant, method: horizon)
    assert all(math.isnan(row["paper_horizon_success"]) for row in run_job(job, cache))


def test_rows_written_before_the_column_read_as_nan(tmp_path: Path) -> None:
    path = tmp_path / "old.csv"
    upsert_rows(path, [make_row()])
    header, line = path.read_text(encoding="utf-8").splitlines()
    names = header.split(",")
    index = names.index("paper_horizon_success")
    cells = line.split(",")
    path.write_text(
        ",".join(names[:index] + names[index + 1 :])
        + "\n"
        + ",".join(cells[:index] + cells[index + 1 :])
        + "\n",
        encoding="utf-8",
    )
    assert math.isnan(read_rows(path)[0].paper_horizon_success)


def test_the_page_shows_the_column_only_when_rows_carry_it(tmp_path: Path) -> None:
    path = tmp_path / "minibehavior.csv"
    upsert_rows(path, golden_rows())
    without = render_markdown(path, SUITE)
    assert "paper horizon" not in without
    rows = [
        (
            r
            if r.split not in ("basic", "gen")
            else _with_paper_horizon(r, max(0.0, round(r.success_rate - 0.25, 3)))
        )
        for r in golden_rows()
    ]
    upsert_rows(path, rows)
    text = render_markdown(path, SUITE)
    section = text[text.index("## At the paper's horizon") : text.index("## Per-task 95% intervals")]
    printer = next(line for line in section.splitlines() if line.startswith("| installing_a_printer"))
    cells = [c.strip() for c in printer.strip("|").split("|")]
    assert cells[1] == "30"  # the paper's horizon
    assert cells[2] == "0.360 ± 0.014 *(paper 0.903)*"  # bc Basic: seeds 0.60 and 0.62, each 0.25 lower
    summary = text[text.index("## Summary") : text.index("## Main table")]
    assert "ours @ paper horizon" in summary and "Δ @ paper horizon" in summary
    bc_basic = next(line for line in summary.splitlines() if line.startswith("| bc ") and "Basic" in line)
    assert "0.410 ± 0.014" in bc_basic  # macro over both tasks of the per-task means (0.36 and 0.46)


def _with_paper_horizon(row: ResultRow, value: float) -> ResultRow:
    return dataclasses.replace(row, paper_horizon_success=value)
