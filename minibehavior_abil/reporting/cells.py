"""Formatting the cells of the leaderboard tables: numbers, mean ± std over runs, ours beside the paper's."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

Cell = tuple[float, float, int]
"""Ours for one table cell: mean and sample std of success over runs, and the number of runs."""
DASH = "—"
SPREAD_STD = 0.15
"""A cell whose sample std over seeds is at least this is marked :data:`SPREAD_MARK`: one seed more or less, or
another CPU (floating point amplified by early stopping), can move its mean by about as much."""
SPREAD_MARK = "†"


def table(headers: list[str], rows: list[list[str]]) -> str:
    """A pipe table; tabulate's number parsing off so every cell prints as formatted."""
    from tabulate import tabulate

    return tabulate(rows, headers=headers, tablefmt="pipe", disable_numparse=True)


def num(value: Any, digits: int = 3) -> str:
    """A number with ``digits`` decimals, or a dash for NaN."""
    return DASH if isnan(value) else f"{float(value):.{digits}f}"


def isnan(value: Any) -> bool:
    """Whether ``value`` is missing (NaN, None or pandas' NA)."""
    import pandas as pd

    return bool(pd.isna(value))


def signed(value: float) -> str:
    """A signed difference with three decimals (``-0.000`` shown as ``+0.000``), or a dash."""
    return DASH if isnan(value) else f"{round(value, 3) + 0.0:+.3f}"


def mean_std(mean: float, std: float, runs: int) -> str:
    """``mean ± std`` over ``runs`` (the mean alone for one run)."""
    return num(mean) if runs < 2 or isnan(std) else f"{mean:.3f} ± {std:.3f}"


def bounds(low: float, high: float, digits: int = 3) -> str:
    """An interval as ``[low, high]`` with ``digits`` decimals."""
    return f"[{low:.{digits}f}, {high:.{digits}f}]"


def cells(frame: pd.DataFrame, by: list[str], column: str = "success_rate") -> dict[tuple[Any, ...], Cell]:
    """Ours per ``(*by, method)``: mean, sample std and count of ``column`` (rows where it is NaN left out)."""
    frame = frame.loc[frame[column].notna()]
    if frame.empty:
        return {}
    stats = frame.groupby([*by, "method"], sort=True)[column].agg(["mean", "std", "count"])
    return {key: (row["mean"], row["std"], int(row["count"])) for key, row in stats.iterrows()}


def paper_cells(paper: pd.DataFrame, table: str, by: list[str]) -> dict[tuple[Any, ...], float]:
    """The paper's success mean per ``(*by, method)`` in one of its tables."""
    rows = paper.loc[paper["table"] == table]
    return {(*(r[c] for c in by), r["method"]): r["success_mean"] for _, r in rows.iterrows()}


def cell(ours: Cell | None, paper: float | None) -> str:
    """One table cell: ours (marked when its spread over seeds is large), with the paper's number beside it when
    there is one."""
    text = mean_std(*ours) if ours else DASH
    if ours and ours[2] > 1 and not isnan(ours[1]) and round(ours[1], 3) >= SPREAD_STD:  # as shown
        text += SPREAD_MARK
    if paper is None:
        return text
    return f"{text} *(paper {'n/a' if isnan(paper) else num(paper)})*"
