"""``abil-bench compare A.csv B.csv``: two leaderboard files cell by cell, with intervals and marks."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from cli_invoke import invoke
from synthetic_rows import make_row

from minibehavior_abil.reporting.compare import Estimate, compare, figure, markdown, t_quantile
from minibehavior_abil.reporting.rows import format_csv

BOARD = Path(__file__).resolve().parents[1] / "leaderboard"


def _write(path: Path, cells: dict[tuple[str, str], list[float]]) -> Path:
    """A leaderboard CSV with one row per seed of each ``(task, method)``: its success rates by seed."""
    rows = [
        make_row(task=task, method=method, seed=seed, success_rate=rate, goal_fraction=rate)
        for (task, method), rates in cells.items()
        for seed, rate in enumerate(rates)
    ]
    path.write_text(format_csv(rows))
    return path


@pytest.fixture
def pair(tmp_path: Path) -> tuple[Path, Path]:
    a = _write(
        tmp_path / "a.csv",
        {
            ("installing_a_printer", "bc"): [0.5, 0.52, 0.48],
            ("installing_a_printer", "abil-bc"): [0.7, 0.6, 0.8],
            ("making_tea", "bc"): [0.3, 0.3, 0.3],
        },
    )
    b = _write(
        tmp_path / "b.csv",
        {
            ("installing_a_printer", "bc"): [0.9, 0.91, 0.89],
            ("installing_a_printer", "abil-bc"): [0.72, 0.62, 0.82],
            ("installing_a_printer", "dt"): [0.4],
        },
    )
    return a, b


def test_the_interval_is_the_student_t_interval_of_the_mean_over_seeds():
    estimate = Estimate(mean=0.5, std=0.02, n=3)
    assert estimate.half_width == pytest.approx(4.303 * 0.02 / math.sqrt(3))
    assert estimate.text() == "0.500 [0.450, 0.550]"
    assert (
        math.isnan(Estimate(0.4, math.nan, 1).half_width)
        and Estimate(0.4, math.nan, 1).text() == "0.400 (1 seed)"
    )
    assert (
        t_quantile(1) == 12.706 and abs(t_quantile(40) - 2.021) < 2e-3 and abs(t_quantile(1e6) - 1.96) < 1e-3
    )


def test_differences_beyond_the_seeds_spread_are_marked_and_one_sided_cells_listed(pair):
    comparison = compare(*pair)
    by_method = {diff.key[-1]: diff for diff in comparison.common}
    assert set(by_method) == {"bc", "abil-bc"}
    assert by_method["bc"].delta == pytest.approx(0.4) and by_method["bc"].beyond_spread is True
    assert by_method["abil-bc"].delta == pytest.approx(0.02) and by_method["abil-bc"].beyond_spread is False
    assert [key[1::6] for key in comparison.only_a] == [("making_tea", "bc")]
    assert [key[1::6] for key in comparison.only_b] == [("installing_a_printer", "dt")]
    text = markdown(comparison)
    assert (
        "95% Student t interval" in text
        and "2 cells in both files, 1 marked; 1 only in A, 1 only in B" in text
    )
    cell = next(line for line in text.splitlines() if "| bc " in line and "0.900 [" in line)
    assert "0.500 [0.450, 0.550]" in cell and "+0.400" in cell and "**higher**" in cell
    macro = next(line for line in text.splitlines() if line.startswith("| basic ") and "| bc " in line)
    assert [c.strip() for c in macro.split("|")[1:-1]] == [
        "basic",
        "bc",
        "0.500",
        "0.900",
        "+0.400",
        "1",
        "1 / 0",
    ]
    assert "## Cells only in A" in text and "making_tea" in text.split("## Cells only in A")[1]
    assert figure(comparison).startswith(b"\x89PNG")


def test_a_committed_leaderboard_against_itself_differs_nowhere():
    csv = BOARD / "minibehavior.csv"
    if not csv.is_file():
        pytest.skip("leaderboard/ is not part of this checkout")
    comparison = compare(csv, csv)
    assert comparison.common and not comparison.only_a and not comparison.only_b
    assert all(diff.delta == 0 and not diff.beyond_spread for diff in comparison.common)
    text = markdown(comparison)
    assert f"{len(comparison.common)} cells in both files, 0 marked" in text
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    assert rows and not any("**higher**" in row or "**lower**" in row for row in rows)
    assert all("+0.000" in row for row in rows if "[" in row or "seed)" in row)


def test_the_command_writes_markdown_and_figure(pair, tmp_path):
    out, png = tmp_path / "diff.md", tmp_path / "diff.png"
    result = invoke("compare", *pair, "--out", out, "--figure", png)
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith("# Leaderboard comparison") and png.read_bytes().startswith(b"\x89PNG")
    printed = invoke("compare", *pair)
    assert printed.exit_code == 0 and printed.output == out.read_text()


def test_ignoring_demos_compares_presets_of_different_budgets(tmp_path):
    a = tmp_path / "a.csv"
    a.write_text(format_csv([make_row(seed=s, demos=100) for s in range(2)]))
    b = tmp_path / "b.csv"
    b.write_text(format_csv([make_row(seed=s, demos=1000, preset="paper") for s in range(2)]))
    assert invoke("compare", a, b).exit_code == 2
    result = invoke("compare", a, b, "--ignore", "demos")
    assert result.exit_code == 0 and "1 cells in both files" in result.output


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda d, a: (d / "missing.csv", a), "missing.csv: no such leaderboard file"),
        (
            lambda d, a: (_text(d / "notes.csv", "hello,world\n1,2\n"), a),
            "header does not match the leaderboard schema",
        ),
        (lambda d, a: (a, _write(d / "other.csv", {("making_tea", "dt"): [0.1]})), "no cell in common"),
        (
            lambda d, a: (a, _text(d / "other.csv", format_csv([make_row(suite="elsewhere")]))),
            "no suite in common",
        ),
    ],
    ids=["missing file", "not a leaderboard", "no common cells", "no common suite"],
)
def test_bad_input_is_one_line(pair, tmp_path, make, needle):
    first, second = make(tmp_path, pair[0])
    result = invoke("compare", first, second)
    assert result.exit_code == 2, result.output
    assert result.output.count("\n") == 1 and result.output.startswith("error: ") and needle in result.output


def test_an_unknown_ignored_column_names_the_valid_ones(pair):
    result = invoke("compare", *pair, "--ignore", "seed")
    assert (
        result.exit_code == 2 and "unknown cell column 'seed'" in result.output and "demos" in result.output
    )


def _text(path: Path, text: str) -> Path:
    path.write_text(text)
    return path
