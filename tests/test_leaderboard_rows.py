"""Leaderboard rows: the schema (columns, coercion, exact round trips) and atomic, idempotent upserts into the CSV."""

from __future__ import annotations

import dataclasses
import math
import os
import random
from pathlib import Path

import numpy as np
import pytest
from synthetic_rows import golden_rows, make_row

from minibehavior_abil.reporting.rows import (
    COLUMNS,
    KEY_COLUMNS,
    VALUE_COLUMNS,
    LeaderboardError,
    ResultRow,
    _csv_line,
    format_csv,
    read_rows,
    upsert_rows,
)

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


# --- the committed leaderboards -----------------------------------------------------------------------------


COMMITTED = sorted(
    path
    for path in (Path(__file__).resolve().parents[1] / "leaderboard").glob("*.csv")
    if not path.stem.endswith(("-kb_perturbations", "-failures"))
)


@pytest.mark.parametrize("path", COMMITTED, ids=[path.name for path in COMMITTED])
def test_a_committed_leaderboard_reads_back_to_its_own_bytes(path: Path, tmp_path: Path) -> None:
    """Reading a committed CSV and writing its rows gives the file's bytes in the columns the file has (files
    written before a column existed lack it), and an upsert of the same rows changes nothing further."""
    rows = read_rows(path)
    header = path.read_text(encoding="utf-8").splitlines()[0].split(",")
    assert set(header) <= set(COLUMNS)
    records = [row.to_record() for row in sorted(rows, key=lambda r: r.key)]
    projected = [",".join(header)] + [_csv_line([record[name] for name in header]) for record in records]
    assert "\n".join(projected) + "\n" == path.read_text(encoding="utf-8")
    copy = tmp_path / path.name
    upsert_rows(copy, rows)
    first = copy.read_bytes()
    upsert_rows(copy, read_rows(copy))
    assert copy.read_bytes() == first == format_csv(rows).encode()
