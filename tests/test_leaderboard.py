"""Leaderboard: row schema, atomic upserts, the paper loader, the golden markdown and the figures.

Regenerate the golden file (after checking the change by eye) with
``ABIL_UPDATE_GOLDEN=1 python -m pytest tests/test_leaderboard.py -k golden``.
"""

from __future__ import annotations

import dataclasses
import math
import os
import random
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from minibehavior_abil.reporting.leaderboard import render_markdown, write_leaderboard
from minibehavior_abil.reporting.paper import load_paper_results
from minibehavior_abil.reporting.rows import (
    COLUMNS,
    KEY_COLUMNS,
    VALUE_COLUMNS,
    LeaderboardError,
    ResultRow,
    read_rows,
    upsert_rows,
)

GOLDEN = Path(__file__).parent / "golden" / "leaderboard_small.md"
SUITE = "minibehavior"


def make_row(**overrides: object) -> ResultRow:
    """A valid row; keyword arguments replace fields."""
    values: dict[str, object] = {
        "suite": SUITE,
        "suite_version": 0,
        "preset": "default",
        "split": "basic",
        "task": "installing_a_printer",
        "task_version": 0,
        "train_variant": "base",
        "eval_variant": "base",
        "method": "bc",
        "learner_config_hash": "lc0",
        "seed": 0,
        "demos": 100,
        "episodes": 100,
        "success_rate": 0.9,
        "goal_fraction": 0.95,
        "mean_steps": 12.5,
        "seconds_per_episode": 0.02,
        "train_seconds": 30.0,
        "grounding_accuracy": math.nan,
        "config_hash": "cfg0",
        "code_hash": "code0",
        "package_version": "0.1.0",
        "git_commit": "abc1234",
        "date": "2026-01-01",
    }
    values.update(overrides)
    return ResultRow(**values)  # type: ignore[arg-type]


def golden_rows() -> list[ResultRow]:
    """Synthetic rows: two tasks x {basic, gen} x {bc, abil-bc, expert} x 2 seeds, compositional,
    data efficiency, one extra split, and a row of an older suite version (hidden)."""
    return [
        *_basic_and_gen_rows(),
        *_compositional_rows(),
        *_data_efficiency_rows(),
        make_row(split="distractor", eval_variant="gen", success_rate=0.5),
        make_row(suite_version=-1, success_rate=0.0),
        make_row(suite="other_suite", success_rate=0.0),
    ]


def _basic_and_gen_rows() -> list[ResultRow]:
    """Two tasks x {basic, gen} x {bc, abil-bc, expert} x 2 seeds; gen is harder, the expert always succeeds."""
    rows = []
    quality = {"bc": 0.6, "abil-bc": 0.7, "expert": 1.0}
    for task_index, task in enumerate(["installing_a_printer", "opening_packages"]):
        for split, variant, drop in [("basic", "base", 0.0), ("gen", "gen", 0.3)]:
            for method, base in quality.items():
                for seed in (0, 1):
                    success = 1.0 if method == "expert" else base + 0.1 * task_index - drop + 0.02 * seed
                    rows.append(_method_row(task, split, variant, method, seed, success))
    return rows


def _method_row(task: str, split: str, variant: str, method: str, seed: int, success: float) -> ResultRow:
    """One row of :func:`_basic_and_gen_rows`: timings, commit and date vary with the method and seed."""
    return make_row(
        split=split,
        task=task,
        eval_variant=variant,
        method=method,
        seed=seed,
        demos=0 if method == "expert" else 100,
        success_rate=round(success, 3),
        goal_fraction=round(min(1.0, success + 0.05), 3),
        seconds_per_episode=0.01 * (1 + seed) * (2 if method == "abil-bc" else 1),
        train_seconds=0.0 if method == "expert" else 60.0 + 10 * seed,
        grounding_accuracy=0.9 if method == "abil-bc" else math.nan,
        git_commit="abc1234" if seed == 0 else "def5678",
        date=f"2026-01-0{1 + seed}",
    )


def _compositional_rows() -> list[ResultRow]:
    """opening_packages trained on n1, evaluated on n1, base and n3; abil-bc 0.3 above bc."""
    rows = []
    for variant, success in [("n1", 0.95), ("base", 0.4), ("n3", 0.2)]:
        for method in ("bc", "abil-bc"):
            rows.append(
                make_row(
                    split="compositional",
                    task="opening_packages",
                    train_variant="n1",
                    eval_variant=variant,
                    method=method,
                    success_rate=success if method == "bc" else min(1.0, success + 0.3),
                )
            )
    return rows


def _data_efficiency_rows() -> list[ResultRow]:
    """Three demonstration counts x 2 seeds."""
    return [
        make_row(split="data_efficiency", demos=demos, seed=seed, success_rate=success - 0.05 * seed)
        for demos, success in [(10, 0.3), (50, 0.6), (100, 0.8)]
        for seed in (0, 1)
    ]


# --- schema -------------------------------------------------------------------------------------------------


def test_columns_are_keys_then_values() -> None:
    assert KEY_COLUMNS == (
        "suite",
        "suite_version",
        "preset",
        "split",
        "task",
        "task_version",
        "train_variant",
        "eval_variant",
        "method",
        "learner_config_hash",
        "seed",
        "demos",
        "perturbation",
        "severity",
        "perturbation_seed",
    )
    assert COLUMNS == KEY_COLUMNS + VALUE_COLUMNS
    assert "grounding_accuracy" in VALUE_COLUMNS and "date" in VALUE_COLUMNS


def test_row_coerces_numpy_and_validates() -> None:
    row = make_row(seed=np.int64(3), success_rate=np.float32(0.5))
    assert type(row.seed) is int and type(row.success_rate) is float
    with pytest.raises(ValueError, match="success_rate"):
        make_row(success_rate=1.5)
    with pytest.raises(ValueError, match="success_rate"):
        make_row(success_rate=math.nan)
    with pytest.raises(TypeError, match="seed"):
        make_row(seed="0")
    with pytest.raises(TypeError, match="seed"):
        make_row(seed=1.0)
    with pytest.raises(ValueError, match="task"):
        make_row(task="")
    with pytest.raises(dataclasses.FrozenInstanceError):
        row.seed = 4  # type: ignore[misc]


def test_record_round_trip_keeps_nan_and_exact_floats() -> None:
    row = make_row(success_rate=0.1 + 0.2, grounding_accuracy=math.nan, git_commit='a,"b"\r\nc')
    back = ResultRow.from_record(row.to_record())
    assert back.success_rate == row.success_rate and math.isnan(back.grounding_accuracy)
    assert back.git_commit == row.git_commit
    assert row.to_record()["grounding_accuracy"] == ""


# --- upsert -------------------------------------------------------------------------------------------------


def test_upsert_is_idempotent_and_order_free(tmp_path: Path) -> None:
    rows = golden_rows()
    path = tmp_path / "board.csv"
    upsert_rows(path, rows)
    first = path.read_bytes()
    upsert_rows(path, rows)
    assert path.read_bytes() == first
    shuffled = rows[:]
    random.Random(0).shuffle(shuffled)
    other = tmp_path / "other.csv"
    upsert_rows(other, shuffled[:10])
    upsert_rows(other, shuffled[10:])
    assert other.read_bytes() == first
    assert len(read_rows(path)) == len(rows)
    assert sorted(os.listdir(tmp_path)) == ["board.csv", "other.csv"]  # no temporary files left


def test_rerun_replaces_its_rows_and_keeps_the_others(tmp_path: Path) -> None:
    path = tmp_path / "board.csv"
    old = [make_row(seed=seed, method=method) for seed in (0, 1) for method in ("bc", "dt")]
    upsert_rows(path, old)
    rerun = [make_row(seed=0, method="bc", success_rate=0.25), make_row(seed=2, method="bc")]
    upsert_rows(path, rerun)
    rows = {row.key: row for row in read_rows(path)}
    assert len(rows) == 5
    assert rows[rerun[0].key].success_rate == 0.25
    for row in old[1:]:
        assert rows[row.key] == row
    assert rerun[1].key in rows


def test_upsert_rejects_repeated_keys_in_one_batch(tmp_path: Path) -> None:
    with pytest.raises(LeaderboardError, match="repeat"):
        upsert_rows(tmp_path / "board.csv", [make_row(), make_row(success_rate=0.1)])
    assert not (tmp_path / "board.csv").exists()


@pytest.mark.parametrize(
    ("content", "problem"),
    [
        (b"", "empty file"),
        (b"not,a,leaderboard\n1,2,3\n", "header"),
        (b"\xff\xfe\x00garbage", "UTF-8"),
        (None, "cells, expected"),
        (None, "not a valid int"),
        (None, "repeats the key of line 2"),
    ],
    ids=["empty", "header", "binary", "short-row", "bad-value", "duplicate"],
)
def test_malformed_csv_raises_leaderboard_error(tmp_path: Path, content: bytes | None, problem: str) -> None:
    path = tmp_path / "broken.csv"
    if content is None:
        good = make_row().to_record()
        lines = [",".join(COLUMNS), ",".join(good[c] for c in COLUMNS)]
        if problem.startswith("cells"):
            lines.append("minibehavior,0,basic")
        elif problem.startswith("not a valid"):
            lines.append(",".join("x" if c == "seed" else good[c] for c in COLUMNS))
        else:
            lines.append(lines[1])
        content = ("\n".join(lines) + "\n").encode()
    path.write_bytes(content)
    with pytest.raises(LeaderboardError, match=problem) as info:
        upsert_rows(path, [make_row(seed=9)])
    assert "broken.csv" in str(info.value)
    assert path.read_bytes() == content  # a failed upsert leaves the file alone


# --- paper --------------------------------------------------------------------------------------------------


def test_paper_loader_main_table_and_macro_averages() -> None:
    paper = load_paper_results()
    main = paper[paper["table"] == "main"]
    assert len(main) == 15 * 2 * 5
    assert set(main["method"]) == {"bc", "dt", "pdsketch", "abil-bc", "abil-dt"}
    assert main["task"].nunique() == 15
    assert set(
        zip(main["setting"], main["split"], main["train_variant"], main["eval_variant"], strict=True)
    ) == {
        ("basic", "basic", "base", "base"),
        ("gen", "gen", "base", "gen"),
    }
    macro = main.groupby(["split", "method"])["success_mean"].agg(["mean", "count"])
    expected = {
        ("basic", "bc"): 0.63,
        ("basic", "dt"): 0.63,
        ("basic", "abil-bc"): 0.68,
        ("basic", "abil-dt"): 0.65,
        ("gen", "bc"): 0.18,
        ("gen", "dt"): 0.33,
        ("gen", "abil-bc"): 0.52,
        ("gen", "abil-dt"): 0.53,
    }
    for key, value in expected.items():
        assert round(macro.loc[key, "mean"], 2) == value
    assert macro.loc[("gen", "bc"), "count"] == 13


def test_paper_loader_compositional_mapping() -> None:
    paper = load_paper_results()
    comp = paper[paper["table"] == "compositional"]
    mapping = {
        (row.task, row.setting): (row.split, row.train_variant, row.eval_variant, int(row.objects))
        for row in comp.itertuples()
    }
    assert mapping == {
        ("opening_packages", "n1_train"): ("compositional", "n1", "n1", 1),
        ("opening_packages", "n2_eval"): ("compositional", "n1", "base", 2),
        ("opening_packages", "n3_eval"): ("compositional", "n1", "n3", 3),
        ("throwing_away_leftovers", "n1_train"): ("compositional", "n1", "n1", 1),
        ("throwing_away_leftovers", "n2_eval"): ("compositional", "n1", "n2", 2),
        ("throwing_away_leftovers", "n3_eval"): ("compositional", "n1", "base", 3),
    }
    assert set(paper[paper["table"] == "timing"]["method"]) == {"bc", "dt", "pdsketch", "abil-bc", "abil-dt"}


def test_paper_loader_rejects_unknown_setting(tmp_path: Path) -> None:
    path = tmp_path / "paper.csv"
    path.write_text("table,task,setting,method,success_mean,success_std,note\nmain,x,weird,bc,0.5,0.1,\n")
    with pytest.raises(LeaderboardError, match=r"paper\.csv, line 2: unknown setting 'weird'"):
        load_paper_results(path)


# --- markdown and figures -----------------------------------------------------------------------------------


def test_markdown_matches_golden_file(tmp_path: Path) -> None:
    path = tmp_path / "minibehavior.csv"
    upsert_rows(path, golden_rows())
    text = render_markdown(path, SUITE)
    if os.environ.get("ABIL_UPDATE_GOLDEN"):
        GOLDEN.parent.mkdir(exist_ok=True)
        GOLDEN.write_text(text, encoding="utf-8")
    assert text == GOLDEN.read_text(encoding="utf-8")


def test_markdown_header_and_unknown_suite(tmp_path: Path) -> None:
    path = tmp_path / "minibehavior.csv"
    upsert_rows(path, golden_rows())
    assert render_markdown(path, SUITE).startswith(
        "<!-- generated by `abil-bench leaderboard --suite minibehavior`; do not edit -->\n"
    )
    with pytest.raises(LeaderboardError, match="no rows for suite 'nope'"):
        render_markdown(path, "nope")


def _assert_png(path: Path) -> None:
    from PIL import Image

    assert path.stat().st_size > 10_000
    with Image.open(path) as image:
        image.verify()
    with Image.open(path) as image:
        assert image.format == "PNG" and image.size[0] > 300 and image.size[1] > 300


def test_write_leaderboard_writes_markdown_and_figures(tmp_path: Path) -> None:
    csv_path = tmp_path / "minibehavior.csv"
    upsert_rows(csv_path, golden_rows())
    out = tmp_path / "out"
    written = write_leaderboard(csv_path, out, SUITE)
    figures = ["minibehavior-success_by_task.png", "minibehavior-data_efficiency.png"]
    assert [p.name for p in written] == [*figures, "minibehavior.md"]
    assert (out / "minibehavior.md").read_text(encoding="utf-8") == render_markdown(csv_path, SUITE)
    for name in figures:
        _assert_png(out / name)
    assert sorted(os.listdir(out)) == sorted(p.name for p in written)


def test_no_data_efficiency_rows_skips_that_figure(tmp_path: Path) -> None:
    csv_path = tmp_path / "minibehavior.csv"
    upsert_rows(csv_path, [row for row in golden_rows() if row.split != "data_efficiency"])
    written = write_leaderboard(csv_path, tmp_path, SUITE)
    assert not (tmp_path / "minibehavior-data_efficiency.png").exists()
    assert [p.name for p in written] == ["minibehavior-success_by_task.png", "minibehavior.md"]
    assert (
        "figure `minibehavior-data_efficiency.png` is not drawn" in (tmp_path / "minibehavior.md").read_text()
    )
    _assert_png(tmp_path / "minibehavior-success_by_task.png")


def test_rows_of_different_configs_are_never_averaged(tmp_path: Path) -> None:
    path = tmp_path / "minibehavior-default.csv"
    rows = [make_row(seed=s, success_rate=0.9) for s in (0, 1)]
    rows += [make_row(seed=s, learner_config_hash="lc_other", success_rate=0.1) for s in (0, 1)]
    upsert_rows(path, rows)
    text = render_markdown(path, SUITE)
    assert "bc [default lc0]" in text and "bc [default lc_oth]" in text
    assert "0.900" in text and "0.100" in text and "0.500" not in text  # never the mean of both configs
    assert "never averaged together" in text


def test_a_second_preset_in_one_file_is_shown_apart(tmp_path: Path) -> None:
    path = tmp_path / "minibehavior.csv"
    upsert_rows(path, [make_row(success_rate=0.9), make_row(preset="smoke", success_rate=0.1)])
    assert len(read_rows(path)) == 2  # the preset is part of the key: the smoke row replaced nothing
    text = render_markdown(path, SUITE)
    assert "presets `default`, `smoke`" in text and "bc [smoke lc0]" in text


def test_import_is_cheap() -> None:
    code = (
        "import sys, minibehavior_abil.reporting.leaderboard; "
        "print(sorted(m for m in ('pandas', 'matplotlib', 'tabulate') if m in sys.modules))"
    )
    root = Path(__file__).resolve().parents[1]
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=root
    )
    assert result.stdout.strip() == "[]"
