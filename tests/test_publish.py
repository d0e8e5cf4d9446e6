"""Committed leaderboards change only on purpose (issue 27.2): a run writes to the user's ``results/``, never into
``leaderboard/``; ``abil-bench publish`` is the one way in, and it refuses to mix code versions in one file
unless told to, and never publishes smoke rows."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from cli_invoke import assert_one_line_error, invoke, snapshot
from synthetic_rows import make_row

import minibehavior_abil
from minibehavior_abil.reporting.rows import read_rows, upsert_rows

REPO = Path(minibehavior_abil.__file__).resolve().parents[1]


def test_a_run_without_out_writes_results_and_leaves_leaderboard_untouched(tmp_path, monkeypatch):
    """The README's first command, in a checkout-like folder: no file of ``leaderboard/`` changes or appears."""
    shutil.copytree(REPO / "leaderboard", tmp_path / "leaderboard")
    before = snapshot(tmp_path / "leaderboard")
    monkeypatch.chdir(tmp_path)  # results/ and .abil-cache/ are relative to the working directory
    result = invoke(
        "run",
        *("--preset", "smoke", "--methods", "bc", "--set", "bc.max_epochs=1"),
        *("--tasks", "installing_a_printer", "--splits", "basic", "--jobs", "1"),
    )
    assert result.exit_code == 0, result.output
    assert snapshot(tmp_path / "leaderboard") == before
    (row,) = read_rows(tmp_path / "results" / "minibehavior-smoke.csv")
    assert (row.preset, row.method, row.task) == ("smoke", "bc", "installing_a_printer")
    assert (tmp_path / "results" / "minibehavior-smoke.md").is_file()


def test_the_results_folder_is_git_ignored():
    assert "results/" in (REPO / ".gitignore").read_text(encoding="utf-8").splitlines()


def test_a_run_into_the_committed_leaderboard_is_refused_before_any_work(tmp_path):
    before = snapshot(REPO / "leaderboard")
    result = invoke("run", "--preset", "smoke", "--out", REPO / "leaderboard", "--cache", tmp_path / "cache")
    assert_one_line_error(result, "--out", "committed leaderboard", "abil-bench publish")
    assert snapshot(REPO / "leaderboard") == before and not (tmp_path / "cache").exists()


def _results(folder: Path, **overrides: object) -> Path:
    """A results CSV of the default preset holding one bc row per seed 0, 1 (fields as given)."""
    path = folder / "minibehavior-default.csv"
    upsert_rows(path, [make_row(seed=seed, **overrides) for seed in (0, 1)])
    return path


def test_publish_copies_rows_into_the_presets_file_and_regenerates_its_page(tmp_path):
    source = _results(tmp_path / "results")
    board = tmp_path / "leaderboard"
    result = invoke("publish", source, "--out", board)
    assert result.exit_code == 0, result.output
    assert "2 rows (2 new, 0 replaced)" in result.output
    assert read_rows(board / "minibehavior-default.csv") == read_rows(source)
    assert (board / "minibehavior-default.md").read_text(encoding="utf-8").startswith("<!-- generated")
    assert (board / "minibehavior-default-success_by_task.png").is_file()


def test_publish_refuses_to_mix_code_versions_and_names_the_commits(tmp_path):
    board = tmp_path / "leaderboard"
    upsert_rows(
        board / "minibehavior-default.csv",
        [
            make_row(task=task, git_commit="2f89efe0db30", code_hash="c0de0old")
            for task in ("a_task", "b_task")
        ],
    )
    before = snapshot(board)
    source = _results(tmp_path / "results", git_commit="c064c03-dirty", code_hash="c0de0new")
    result = invoke("publish", source, "--out", board)
    line = assert_one_line_error(result, "would mix 2 code versions", "--allow-mixed")
    assert "2 rows of commit c064c03-dirty (code c0de0new)" in line
    assert "2 rows of commit 2f89efe0db30 (code c0de0old)" in line
    assert snapshot(board) == before

    mixed = invoke("publish", source, "--out", board, "--allow-mixed")
    assert mixed.exit_code == 0, mixed.output
    published = read_rows(board / "minibehavior-default.csv")
    assert sorted((row.task, row.code_hash) for row in published) == [
        ("a_task", "c0de0old"),
        ("b_task", "c0de0old"),
        ("installing_a_printer", "c0de0new"),
        ("installing_a_printer", "c0de0new"),
    ]


def test_publish_may_replace_every_row_of_an_older_version(tmp_path):
    """Mixing is about the file after publishing: rows that replace all the old ones leave one version."""
    board = tmp_path / "leaderboard"
    _results(board, code_hash="c0de0old")
    source = _results(tmp_path / "results", code_hash="c0de0new")
    result = invoke("publish", source, "--out", board)
    assert result.exit_code == 0, result.output
    assert "(0 new, 2 replaced)" in result.output
    assert {row.code_hash for row in read_rows(board / "minibehavior-default.csv")} == {"c0de0new"}


def test_rows_of_two_commits_with_one_code_hash_are_one_code_version(tmp_path):
    board = tmp_path / "leaderboard"
    upsert_rows(board / "minibehavior-default.csv", [make_row(task="a_task", git_commit="aaaa")])
    source = _results(tmp_path / "results", git_commit="bbbb")
    assert invoke("publish", source, "--out", board).exit_code == 0


@pytest.mark.parametrize(
    "rows, fragments",
    [
        ([make_row(preset="smoke")], ["smoke preset are never published"]),
        ([make_row(), make_row(preset="paper")], ["2 suite/preset pairs", "1 of minibehavior/default"]),
    ],
    ids=["smoke", "two presets"],
)
def test_publish_refuses_smoke_rows_and_mixed_presets(tmp_path, rows, fragments):
    source = tmp_path / "results" / "mixed.csv"
    upsert_rows(source, rows)
    board = tmp_path / "leaderboard"
    assert_one_line_error(invoke("publish", source, "--out", board), *fragments)
    assert not board.exists()


def test_publish_of_a_missing_or_damaged_file_is_one_line(tmp_path):
    assert_one_line_error(invoke("publish", tmp_path / "nope.csv"), "nope.csv", "no such leaderboard file")
    damaged = tmp_path / "damaged.csv"
    damaged.write_text("suite,task\nminibehavior,x\n")
    assert_one_line_error(invoke("publish", damaged, "--out", tmp_path / "lb"), "damaged.csv", "header")
