"""Bad input to ``abil-bench run`` and ``abil-bench leaderboard``: exit code 2, one ``error: ...`` line naming
the valid choices, no traceback, and nothing already written in ``--out`` lost. Nothing here trains anything.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_invoke import assert_one_line_error, invoke, snapshot
from synthetic_rows import make_row

from minibehavior_abil.reporting.rows import ResultRow, read_rows, upsert_rows

SMOKE = ("--preset", "smoke", "--methods", "bc,abil-bc")


SMOKE_ROW = {
    "preset": "smoke",
    "demos": 4,
    "episodes": 3,
    "success_rate": 2 / 3,
    "goal_fraction": 0.75,
    "mean_steps": 21.0,
    "seconds_per_episode": 0.01,
    "train_seconds": 1.5,
    "config_hash": "0123456789abcdef",
    "code_hash": "fedcba9876543210",
    "git_commit": "abc",
}
"""Where a smoke run's row differs from :func:`synthetic_rows.make_row`'s."""


def row(**overrides) -> ResultRow:
    """A smoke-preset row; keyword arguments replace fields."""
    return make_row(**{**SMOKE_ROW, **overrides})


@pytest.fixture
def out(tmp_path) -> Path:
    """A leaderboard directory that already holds a CSV (and a note) from an earlier run."""
    directory = tmp_path / "lb"
    upsert_rows(directory / "minibehavior-smoke.csv", [row(), row(method="abil-bc", grounding_accuracy=0.9)])
    (directory / "notes.txt").write_text("keep me")
    return directory


BAD_RUNS = {
    "unknown suite": (
        ["--suite", "nosuch"],
        ["unknown suite 'nosuch'", "valid choices: babyai, minibehavior"],
    ),
    "unknown task": (
        [*SMOKE, "--tasks", "installing_a_printer,nosuch"],
        ["unknown task 'nosuch'", "valid choices:", "opening_packages", "sorting_books"],
    ),
    "unknown method": (
        ["--preset", "smoke", "--methods", "bc,nosuch"],
        ["unknown method 'nosuch'", "abil-bc", "abil-dt", "dt", "package.module:factory"],
    ),
    "unimportable method": (
        ["--preset", "smoke", "--methods", "no_such_module:Factory"],
        ["--methods", "cannot load method 'no_such_module:Factory'", "valid choices:", "abil-bc"],
    ),
    "unknown preset": (
        ["--preset", "nosuch"],
        ["unknown preset 'nosuch'", "default, ledger, paper, robustness, robustness_check, smoke"],
    ),
    "unknown split": (
        [*SMOKE, "--splits", "nosuch"],
        ["unknown split 'nosuch'", "basic, compositional, data_efficiency, gen, kb_robustness"],
    ),
    "bad seeds": ([*SMOKE, "--seeds", "0,x"], ["--seeds", "int"]),
    "no seeds": ([*SMOKE, "--seeds", ","], ["--seeds", "without empty entries"]),
    "repeated seed": ([*SMOKE, "--seeds", "0,0"], ["--seeds: 0 given more than once"]),
    "negative seed": ([*SMOKE, "--seeds", "-1"], ["--seeds", "greater than or equal to 0"]),
    "empty tasks": ([*SMOKE, "--tasks", ""], ["--tasks", "without empty entries"]),
    "empty entry in tasks": (
        [*SMOKE, "--tasks", "installing_a_printer,"],
        ["--tasks", "without empty entries"],
    ),
    "repeated task": (
        [*SMOKE, "--tasks", "sorting_books,sorting_books"],
        ["--tasks: sorting_books given more than once"],
    ),
    "repeated method": (["--preset", "smoke", "--methods", "bc,bc"], ["--methods: bc given more than once"]),
    "repeated split": ([*SMOKE, "--splits", "gen,gen"], ["--splits: gen given more than once"]),
    "--set without =": (
        [*SMOKE, "--set", "bc.max_epochs"],
        ["--set: expected METHOD.FIELD=VALUE, got 'bc.max_epochs'"],
    ),
    "--set without METHOD.": (
        [*SMOKE, "--set", "max_epochs=5"],
        ["--set: expected METHOD.FIELD=VALUE, got 'max_epochs=5'"],
    ),
    "--set unknown field": (
        [*SMOKE, "--set", "bc.nosuch=5"],
        ["--set", "bc", "nosuch", "valid: action_set, batch_size", "max_epochs"],
    ),
    "--set wrong type": (
        [*SMOKE, "--set", "bc.max_epochs=abc"],
        ["--set", "BCConfig.max_epochs='abc'", "valid integer"],
    ),
    "--set max_epochs 0": (
        [*SMOKE, "--set", "bc.max_epochs=0"],
        ["--set", "BCConfig.max_epochs=0", "greater than or equal to 1"],
    ),
    "--set float max_epochs": (
        [*SMOKE, "--set", "bc.max_epochs=1.5"],
        ["BCConfig.max_epochs=1.5", "valid integer"],
    ),
    "--set batch size 0": (
        [*SMOKE, "--set", "abil-bc.batch_size=0"],
        ["AbilBCConfig.batch_size=0", "greater than or equal to 1"],
    ),
    "--set lr 0": ([*SMOKE, "--set", "bc.lr=0"], ["BCConfig.lr=0", "greater than 0"]),
    "--set negative lr": ([*SMOKE, "--set", "bc.lr=-0.1"], ["BCConfig.lr=-0.1", "greater than 0"]),
    "--set perception max_epochs 0": (
        [*SMOKE, "--set", "abil-bc.perception_max_epochs=0"],
        ["AbilBCConfig.perception_max_epochs=0", "greater than or equal to 1"],
    ),
    "--set unknown device": (
        [*SMOKE, "--set", "bc.device=gpu"],
        ["BCConfig.device='gpu'", "auto, cpu or cuda"],
    ),
    "--set a method not run": (
        [*SMOKE, "--set", "dt.max_epochs=5"],
        ["--set", "'dt' is not a method of this run", "valid choices: abil-bc, bc"],
    ),
    "unknown executor": ([*SMOKE, "--executor", "slurm"], ["unknown executor 'slurm'", "local, ray"]),
    "demos only on ray": (
        [*SMOKE, "--demos-only", "--executor", "ray"],
        ["--demos-only", "local executor (--executor local)"],
    ),
}


@pytest.mark.parametrize("args, fragments", list(BAD_RUNS.values()), ids=list(BAD_RUNS))
def test_bad_run_input_is_one_line_exit_2_and_keeps_out(out, tmp_path, args, fragments):
    before = snapshot(out)
    result = invoke("run", *args, "--out", out, "--cache", tmp_path / "cache")
    assert_one_line_error(result, *fragments)
    assert snapshot(out) == before
    assert not (tmp_path / "cache").exists() or not any((tmp_path / "cache").iterdir())


@pytest.mark.parametrize("option", ["--out", "--cache"])
def test_unwritable_directory_is_one_line_exit_2(out, tmp_path, option):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    paths = {"--out": out, "--cache": tmp_path / "cache", option: blocker / "sub"}
    before = snapshot(out)
    result = invoke("run", *SMOKE, "--out", paths["--out"], "--cache", paths["--cache"])
    assert_one_line_error(result, f"{option}: cannot write to {blocker / 'sub'}")
    assert blocker.read_text() == "not a directory" and snapshot(out) == before


def test_damaged_leaderboard_csv_is_refused_before_any_work(tmp_path):
    out = tmp_path / "lb"
    out.mkdir()
    (out / "minibehavior-smoke.csv").write_text("suite,task\nminibehavior,x\n")
    before = snapshot(out)
    result = invoke("run", *SMOKE, "--out", out, "--cache", tmp_path / "cache")
    assert_one_line_error(result, "--out", "minibehavior-smoke.csv", "header")
    assert snapshot(out) == before and not (tmp_path / "cache" / "checkpoints").exists()


def test_leaderboard_regenerates_markdown_and_figure_from_the_csv(out):
    (out / "minibehavior-smoke.md").write_text("stale")
    result = invoke("leaderboard", "--out", out)
    assert result.exit_code == 0, result.output
    text = (out / "minibehavior-smoke.md").read_text(encoding="utf-8")
    assert text.startswith("<!-- generated by `abil-bench leaderboard")
    assert "installing_a_printer" in text and "0.667 *(paper 0.903)*" in text and "abil-bc" in text
    assert (out / "minibehavior-smoke-success_by_task.png").read_bytes().startswith(b"\x89PNG")
    assert (
        len(read_rows(out / "minibehavior-smoke.csv")) == 2 and (out / "notes.txt").read_text() == "keep me"
    )


def test_leaderboard_skips_the_records_written_beside_a_leaderboard(out):
    """A run writes its failures and its knowledge perturbations beside the CSV; neither is a leaderboard."""
    from minibehavior_abil.reporting.leaderboard import perturbation_log_path
    from minibehavior_abil.runner.failures import failures_path

    csv_path = out / "minibehavior-smoke.csv"
    for record in (perturbation_log_path(csv_path), failures_path(csv_path)):
        record.write_text("task,perturbation,status\ninstalling_a_printer,drop_edge:1:0,applied\n")
    result = invoke("leaderboard", "--out", out)
    assert result.exit_code == 0, result.output
    assert result.output.strip() == f"wrote {out / 'minibehavior-smoke.md'}"


def test_leaderboard_without_csv_is_one_line_exit_2(tmp_path):
    result = invoke("leaderboard", "--out", tmp_path / "empty")
    assert_one_line_error(
        result, "no leaderboard CSV of suite 'minibehavior'", "abil-bench run --suite minibehavior"
    )
    result = invoke("leaderboard", "--suite", "other", "--out", tmp_path)
    assert_one_line_error(result, "suite 'other'")


def test_leaderboard_with_damaged_csv_is_one_line_exit_2(out):
    path = out / "minibehavior-smoke.csv"
    path.write_text(path.read_text() + "minibehavior,0,basic\n")
    before = snapshot(out)
    result = invoke("leaderboard", "--out", out)
    assert_one_line_error(result, "minibehavior-smoke.csv", "line 4")
    assert snapshot(out) == before


def test_cuda_on_a_machine_without_it_is_refused_before_any_work(out, tmp_path):
    import torch

    if torch.cuda.is_available():
        pytest.skip("this machine has CUDA")
    before = snapshot(out)
    result = invoke("run", *SMOKE, "--set", "bc.device=cuda", "--out", out, "--cache", tmp_path / "cache")
    assert_one_line_error(result, "BCConfig.device='cuda'", "CUDA is not available")
    assert snapshot(out) == before
