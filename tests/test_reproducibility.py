"""Reproducibility stated and tested (issue 27.6): the same job run twice on one machine from two empty caches
gives the same rows, and every row says where it was computed (CPU model, torch version, torch threads)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import torch
from cli_invoke import invoke
from synthetic_rows import make_row

from minibehavior_abil.reporting.cells import SPREAD_MARK, SPREAD_STD
from minibehavior_abil.reporting.rows import COLUMNS, ResultRow, format_csv, read_rows, upsert_rows
from minibehavior_abil.runner import provenance

TIMING_COLUMNS = frozenset(
    {"seconds_per_episode", "train_seconds", "train_cpu_seconds", "eval_cpu_seconds", "date"}
)
"""The columns that measure the run, not its result: they may differ between two runs of one job."""
JOB = (
    *("run", "--preset", "smoke", "--methods", "bc", "--set", "bc.max_epochs=3"),
    *("--tasks", "installing_a_printer", "--splits", "basic,gen", "--seeds", "0", "--jobs", "1"),
)
"""bc on a few demonstrations for three epochs: seconds, and still a trained network that early stopping reads."""


def _run(folder: Path) -> list[ResultRow]:
    result = invoke(*JOB, "--out", folder / "results", "--cache", folder / "cache")
    assert result.exit_code == 0, result.output
    return read_rows(folder / "results" / "minibehavior-smoke.csv")


def _result_columns(row: ResultRow) -> dict[str, object]:
    return {name: getattr(row, name) for name in COLUMNS if name not in TIMING_COLUMNS}


def test_the_same_job_on_two_fresh_caches_gives_identical_rows(tmp_path):
    first, second = _run(tmp_path / "one"), _run(tmp_path / "two")
    assert len(first) == 2  # basic and gen
    assert [_result_columns(row) for row in first] == [_result_columns(row) for row in second]
    for row in first:  # where it was computed: a benchmark worker runs one torch thread
        assert row.cpu_model == provenance.cpu_model() != ""
        assert (row.torch_version, row.torch_threads) == (torch.__version__, 1)
        assert 0 < row.train_cpu_seconds < 10 * row.train_seconds and row.eval_cpu_seconds > 0  # process time


def test_the_cpu_model_is_the_first_model_name_of_cpuinfo(tmp_path, monkeypatch):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text(
        "processor\t: 0\nvendor_id\t: GenuineIntel\nmodel name\t: Intel(R) Xeon(R)  CPU @ 2.20GHz\n\n"
        "processor\t: 1\nmodel name\t: Other\n"
    )
    monkeypatch.setattr(provenance, "CPUINFO", cpuinfo)
    assert provenance.cpu_model() == "Intel(R) Xeon(R) CPU @ 2.20GHz"
    monkeypatch.setattr(provenance, "CPUINFO", tmp_path / "missing")
    monkeypatch.setattr(provenance.platform, "processor", lambda: "arm")
    assert provenance.cpu_model() == "arm"


def test_rows_without_the_machine_columns_still_read(tmp_path):
    """A CSV written before the columns (header without them), and one with them empty, read as unknown."""
    row = make_row(cpu_model="AMD EPYC 7B13", torch_version="2.13.0", torch_threads=1)
    text = format_csv([row])
    header, cells = (line.split(",") for line in text.splitlines())
    old = [i for i, name in enumerate(header) if name not in {"cpu_model", "torch_version", "torch_threads"}]
    (tmp_path / "old.csv").write_text(
        "\n".join(",".join(line[i] for i in old) for line in (header, cells)) + "\n"
    )
    machine_columns = {"cpu_model", "torch_version", "torch_threads"}
    blank = ["" if name in machine_columns else cell for name, cell in zip(header, cells, strict=True)]
    (tmp_path / "blank.csv").write_text(",".join(header) + "\n" + ",".join(blank) + "\n")
    unknown = dataclasses.replace(row, cpu_model="", torch_version="", torch_threads=0)
    assert read_rows(tmp_path / "old.csv") == read_rows(tmp_path / "blank.csv") == [unknown]
    assert machine_columns <= set(header)


def _main_table_cell(tmp_path: Path, rates: list[float]) -> str:
    """The bc Basic cell of installing_a_printer in the main table when its seeds scored ``rates``."""
    from minibehavior_abil.reporting.leaderboard import render_markdown

    path = tmp_path / "minibehavior-default.csv"
    path.unlink(missing_ok=True)
    upsert_rows(path, [make_row(seed=seed, success_rate=rate) for seed, rate in enumerate(rates)])
    text = render_markdown(path, "minibehavior")
    assert f"{SPREAD_MARK} marks a cell whose std over seeds is at least {SPREAD_STD}" in text  # the legend
    start = text.index("## Main table")
    main = text[start : text.index("\n## ", start + 1)]  # up to the next section
    (line,) = [line for line in main.splitlines() if line.startswith("| installing_a_printer")]
    return line.split("|")[2].strip()


def test_the_leaderboard_marks_cells_whose_spread_over_seeds_is_large(tmp_path):
    assert _main_table_cell(tmp_path, [0.2, 0.8]) == "0.500 ± 0.424† *(paper 0.903)*"
    assert _main_table_cell(tmp_path, [0.5, 0.7, 0.8]) == "0.667 ± 0.153† *(paper 0.903)*"
    assert _main_table_cell(tmp_path, [0.5, 0.7]) == "0.600 ± 0.141 *(paper 0.903)*"
    assert _main_table_cell(tmp_path, [0.9]) == "0.900 *(paper 0.903)*"  # one seed: no spread to judge
