"""What a run prints when its output is not a terminal, and what a fully cached re-run does not do.

Redirected to a file, a run prints plain progress lines (rich's live bars would write only their last frame);
a repeated run whose results are all cached reads them in the parent: it starts no worker process and loads no
checkpoint. The run is one smoke job (installing_a_printer, bc, the basic split), a few seconds of work.
"""

from __future__ import annotations

import io
import re

import pytest
from cli_invoke import invoke
from rich.console import Console

from minibehavior_abil.learners.bc import BCLearner
from minibehavior_abil.runner import executors
from minibehavior_abil.runner.progress import RunProgress

LINE = re.compile(r"\[(\d+)/(\d+) jobs\] (\d+)% elapsed \S+ eta \S+")


def run_args(tmp_path) -> list[str]:
    return [
        "run",
        *("--preset", "smoke", "--tasks", "installing_a_printer", "--methods", "bc", "--splits", "basic"),
        *("--jobs", "1", "--out", str(tmp_path / "out"), "--cache", str(tmp_path / "cache")),
    ]


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    """The job run once, its output captured (typer's runner: not a terminal): (tmp dir, output)."""
    root = tmp_path_factory.mktemp("progress")
    result = invoke(*run_args(root))
    assert result.exit_code == 0, result.output
    return root, result.output


def test_a_run_whose_output_is_not_a_terminal_prints_plain_progress_lines(first_run) -> None:
    _, output = first_run
    lines = [match.groups() for match in LINE.finditer(output)]
    assert lines and lines[-1] == ("1", "1", "100"), output
    assert "━" not in output  # no frame of rich's bars


def test_a_fully_cached_rerun_starts_no_worker_and_loads_no_checkpoint(first_run, monkeypatch) -> None:
    root, _ = first_run
    before = (root / "out" / "minibehavior-smoke.csv").read_bytes()

    def refuse(*args, **kwargs):
        raise AssertionError("a fully cached run started a worker or loaded a checkpoint")

    monkeypatch.setattr(executors, "ProcessPoolExecutor", refuse)
    monkeypatch.setattr(BCLearner, "load", refuse)
    result = invoke(*run_args(root))
    assert result.exit_code == 0, result.output
    assert "nothing to run" in result.output and "[1/1 jobs] 100%" in result.output
    assert (root / "out" / "minibehavior-smoke.csv").read_bytes() == before


class Clock:
    """A clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def test_plain_lines_at_each_finished_job_and_every_period_in_between() -> None:
    out, clock = io.StringIO(), Clock()
    console = Console(file=out, width=200)
    with RunProgress(console, "suite (preset)", 4, period=30, clock=clock) as progress:
        assert progress.plain  # a StringIO is not a terminal
        clock.now += 10
        progress.tick()
        assert out.getvalue() == ""  # less than a period since the start: nothing yet
        progress.stage("job a", "training", 0.5)  # stages do not print
        progress.advance()
        clock.now += 29
        progress.tick()
        clock.now += 1
        progress.tick()
    assert out.getvalue().splitlines() == [
        "suite (preset): [1/4 jobs] 25% elapsed 10s eta 30s",
        "suite (preset): [1/4 jobs] 25% elapsed 40s eta 2m00s",
    ]


def test_a_terminal_gets_rich_bars_and_no_plain_lines() -> None:
    out = io.StringIO()
    console = Console(file=out, width=120, force_terminal=True)
    with RunProgress(console, "suite (preset)", 2) as progress:
        assert not progress.plain
        progress.advance()
        progress.tick()
    assert "jobs]" not in out.getvalue() and "1/2" in out.getvalue()
