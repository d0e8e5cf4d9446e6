"""Two leaderboard files compared cell by cell: each side's mean over seeds with its interval, and the difference.

A cell is what the leaderboard tables show in one place: one method on one (split, task, train variant, eval
variant, demonstrations, knowledge perturbation), averaged over seeds. Rows are read the way the leaderboard
markdown reads them (:func:`~minibehavior_abil.reporting.suite_rows.load_suite_rows`: latest suite and task
versions, one label per learner config) and grouped by :func:`~minibehavior_abil.reporting.cells.cells`.

Each side's interval is the 95% Student t interval of the mean over seeds, ``mean ± t(0.975, n − 1) · std / √n``
(``std`` the sample std over seeds); one seed gives no interval. A difference counts as larger than the seeds'
spread when the two intervals do not overlap. The figure draws ``Δ = B − A`` per common cell with the Welch 95%
interval of the difference.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from minibehavior_abil.reporting.cells import cells, num, signed, table
from minibehavior_abil.reporting.rows import LeaderboardError, read_rows
from minibehavior_abil.reporting.suite_rows import load_suite_rows, ordered_methods, presets_title

CELL_COLUMNS: tuple[str, ...] = (
    "split",
    "task",
    "train_variant",
    "eval_variant",
    "demos",
    "perturbation",
    "severity",
)
"""What a cell is besides its method: every row key but the suite and task versions, the preset, the learner
config hash and the seeds (those are averaged over, or told apart by the method label)."""
T_975: tuple[float, ...] = (
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
)  # fmt: skip
"""The 0.975 quantile of Student's t with 1..30 degrees of freedom (standard tables; no scipy dependency)."""
Z_975 = 1.959964
CellKey = tuple[Any, ...]
"""``(*columns, method)``: the values of the compared cell columns, then the method."""
HEADERS = {
    "split": "split",
    "task": "task",
    "train_variant": "train",
    "eval_variant": "eval",
    "demos": "demos",
    "perturbation": "knowledge",
    "severity": "severity",
}
"""The table header of each cell column."""


def t_quantile(df: float) -> float:
    """The 0.975 quantile of Student's t with ``df`` degrees of freedom (``df`` >= 1; fractional: rounded down).

    >>> t_quantile(2), round(t_quantile(2.7), 3), round(t_quantile(120), 3)
    (4.303, 4.303, 1.98)
    """
    if df < len(T_975):
        return T_975[max(int(df), 1) - 1]
    z = Z_975  # Cornish-Fisher expansion: within 1e-3 of the exact quantile from 30 degrees of freedom on
    return z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)


@dataclass(frozen=True)
class Estimate:
    """One side of a cell: mean, sample std and number of seeds of the success rate."""

    mean: float
    std: float
    n: int

    @property
    def half_width(self) -> float:
        """Half the 95% t interval of the mean (NaN for one seed)."""
        if self.n < 2:
            return math.nan
        return t_quantile(self.n - 1) * self.std / math.sqrt(self.n)

    def text(self) -> str:
        """``mean [low, high]`` (clipped to [0, 1]), or the mean and ``(1 seed)``."""
        if self.n < 2:
            return f"{num(self.mean)} (1 seed)"
        low, high = max(self.mean - self.half_width, 0.0), min(self.mean + self.half_width, 1.0)
        return f"{num(self.mean)} [{num(low)}, {num(high)}]"  # shown clipped to the rates' range


@dataclass(frozen=True)
class CellDiff:
    """A cell both files have: the two estimates and ``delta = b − a``."""

    key: CellKey
    a: Estimate
    b: Estimate

    @property
    def delta(self) -> float:
        """B's mean minus A's."""
        return self.b.mean - self.a.mean

    @property
    def beyond_spread(self) -> bool | None:
        """Whether the two 95% intervals do not overlap (``None``: a side has one seed, so no interval)."""
        if self.a.n < 2 or self.b.n < 2:
            return None
        return bool(abs(self.delta) > self.a.half_width + self.b.half_width + 1e-12)

    @property
    def delta_half_width(self) -> float:
        """Half the Welch 95% interval of the difference (0 when neither side varies; NaN for one seed)."""
        if self.a.n < 2 or self.b.n < 2:
            return math.nan
        va, vb = self.a.std**2 / self.a.n, self.b.std**2 / self.b.n
        if va + vb == 0:
            return 0.0
        df = (va + vb) ** 2 / (va**2 / (self.a.n - 1) + vb**2 / (self.b.n - 1))
        return t_quantile(df) * math.sqrt(va + vb)


@dataclass(frozen=True)
class Comparison:
    """Two leaderboard files of one suite, cell by cell."""

    a: str
    b: str
    suite: str
    notes: tuple[str, str]
    presets: tuple[str, str]
    """``", preset `paper`"`` per file (:func:`~minibehavior_abil.reporting.suite_rows.presets_title`)."""
    columns: tuple[str, ...]
    """The cell columns compared (:data:`CELL_COLUMNS` minus the ignored ones); keys end with the method."""
    common: tuple[CellDiff, ...]
    only_a: tuple[CellKey, ...]
    only_b: tuple[CellKey, ...]


def _suite(a: Path, b: Path, suite: str | None) -> str:
    """The suite to compare: the one given, else the only suite both files have rows of."""
    if suite is not None:
        return suite
    suites_a, suites_b = ({row.suite for row in read_rows(p)} for p in (a, b))
    shared = sorted(suites_a & suites_b)
    if len(shared) != 1:
        found = f"{a}: {', '.join(sorted(suites_a)) or 'none'}; {b}: {', '.join(sorted(suites_b)) or 'none'}"
        what = "no suite in common" if not shared else f"several suites in common ({', '.join(shared)})"
        raise LeaderboardError(f"{what}; name one with --suite (suites present: {found})")
    return shared[0]


def compare(
    a: str | os.PathLike[str],
    b: str | os.PathLike[str],
    suite: str | None = None,
    ignore: Sequence[str] = (),
) -> Comparison:
    """Compare the leaderboard CSVs ``a`` and ``b`` cell by cell (see the module docstring).

    ``ignore``: cell columns to average over instead of telling apart, e.g. ``("demos",)`` to compare two
    presets that train with different numbers of demonstrations.

    Raises:
        LeaderboardError: a file is missing or not a leaderboard CSV, the suite is ambiguous or absent, or the
            files have no cell in common.
    """
    unknown = [column for column in ignore if column not in CELL_COLUMNS[1:]]
    if unknown:
        raise LeaderboardError(
            f"--ignore: unknown cell column {unknown[0]!r} (valid choices: {', '.join(CELL_COLUMNS[1:])})"
        )
    columns = tuple(column for column in CELL_COLUMNS if column not in ignore)
    path_a, path_b = Path(a), Path(b)
    name = _suite(path_a, path_b, suite)
    (frame_a, notes_a), (frame_b, notes_b) = (load_suite_rows(p, name) for p in (path_a, path_b))
    cells_a, cells_b = (cells(frame, list(columns)) for frame in (frame_a, frame_b))
    shared = sorted(set(cells_a) & set(cells_b), key=_order)
    if not shared:
        raise LeaderboardError(
            f"{path_a} and {path_b} have no cell in common in suite {name!r} "
            f"({len(cells_a)} and {len(cells_b)} cells; a cell is {', '.join(columns)} and method; "
            "--ignore demos compares presets of different budgets)"
        )
    common = tuple(CellDiff(key, _estimate(cells_a[key]), _estimate(cells_b[key])) for key in shared)
    return Comparison(
        a=str(path_a),
        b=str(path_b),
        suite=name,
        notes=(" ".join(notes_a), " ".join(notes_b)),
        presets=(presets_title(frame_a), presets_title(frame_b)),
        columns=columns,
        common=common,
        only_a=tuple(sorted(set(cells_a) - set(cells_b), key=_order)),
        only_b=tuple(sorted(set(cells_b) - set(cells_a), key=_order)),
    )


def _estimate(cell: tuple[float, float, int]) -> Estimate:
    """An :class:`Estimate` of plain Python numbers from a ``cells`` entry (pandas gives numpy scalars)."""
    mean, std, n = cell
    return Estimate(float(mean), float(std), int(n))


def _order(key: CellKey) -> tuple[Any, ...]:
    """Cells in the leaderboard's order: by cell columns, methods in the tables' order."""
    methods = ordered_methods([key[-1]])
    return (*key[:-1], methods.index(key[-1]), key[-1])


def _cell_columns(key: CellKey) -> list[str]:
    """A cell's values as table cells (the method last)."""
    return [str(value) for value in key]


def _headers(comparison: Comparison) -> list[str]:
    return [*(HEADERS[column] for column in comparison.columns), "method"]


def _mark(diff: CellDiff) -> str:
    beyond = diff.beyond_spread
    if beyond is None:
        return "n/a (1 seed)"
    return ("**higher**" if diff.delta > 0 else "**lower**") if beyond else ""


def _macro(common: Sequence[CellDiff]) -> list[list[str]]:
    """Per (split, method): the mean over its common cells of each side's mean, Δ, and the marked cells."""
    groups: dict[tuple[str, str], list[CellDiff]] = {}
    for diff in common:  # the split is the first cell column (it cannot be ignored: rows of a split differ)
        groups.setdefault((diff.key[0], diff.key[-1]), []).append(diff)
    rows = []
    for (split, method), diffs in groups.items():
        mean_a = sum(d.a.mean for d in diffs) / len(diffs)
        mean_b = sum(d.b.mean for d in diffs) / len(diffs)
        higher = sum(1 for d in diffs if d.beyond_spread and d.delta > 0)
        lower = sum(1 for d in diffs if d.beyond_spread and d.delta < 0)
        rows.append(
            [
                split,
                method,
                num(mean_a),
                num(mean_b),
                signed(mean_b - mean_a),
                str(len(diffs)),
                f"{higher} / {lower}",
            ]
        )
    return rows


def _shown(comparison: Comparison) -> tuple[list[int], str]:
    """The positions of the cell columns whose value differs between cells, and a line naming the others."""
    keys = [d.key for d in comparison.common] + list(comparison.only_a) + list(comparison.only_b)
    shown, same = [], []
    for position, column in enumerate(comparison.columns):
        values = {key[position] for key in keys}
        if len(values) > 1 or column in ("split", "task"):
            shown.append(position)
        else:
            same.append(f"{HEADERS[column]} {values.pop()}")
    shown.append(len(comparison.columns))  # the method
    return shown, (f"Every cell has {', '.join(same)}." if same else "")


def markdown(comparison: Comparison) -> str:
    """The comparison as a markdown document: how to read it, macro rows, every common cell, one-sided cells."""
    marked = [d for d in comparison.common if d.beyond_spread]
    shown, same = _shown(comparison)
    headers = [_headers(comparison)[i] for i in shown]

    def columns(key: CellKey) -> list[str]:
        return [_cell_columns(key)[i] for i in shown]

    parts = [
        f"# Leaderboard comparison: A = `{comparison.a}`, B = `{comparison.b}`",
        f"Suite `{comparison.suite}`. A{comparison.presets[0]}: {comparison.notes[0]} "
        f"B{comparison.presets[1]}: {comparison.notes[1]}",
        "Each side: success rate, mean over seeds with its 95% Student t interval "
        "[mean − t·std/√n, mean + t·std/√n] (t the 0.975 quantile with n − 1 degrees of freedom, std the sample "
        "std over the n seeds; shown clipped to [0, 1]; one seed: no interval). Δ = B − A. A cell is marked **higher** or **lower** when "
        "the two intervals do not overlap: the difference is larger than the seeds' spread.",
        f"{len(comparison.common)} cells in both files, {len(marked)} marked; "
        f"{len(comparison.only_a)} only in A, {len(comparison.only_b)} only in B. {same}".rstrip(),
        "## Macro (mean over the cells both files have, per split and method)",
        table(
            ["split", "method", "A", "B", "Δ", "cells", "marked higher / lower"], _macro(comparison.common)
        ),
        "## Cells in both files",
        table(
            [*headers, "A", "B", "Δ", "beyond the seeds' spread"],
            [[*columns(d.key), d.a.text(), d.b.text(), signed(d.delta), _mark(d)] for d in comparison.common],
        ),
    ]
    for label, keys in (("A", comparison.only_a), ("B", comparison.only_b)):
        parts.append(f"## Cells only in {label}")
        parts.append(table(headers, [columns(k) for k in keys]) if keys else "None.")
    return "\n\n".join(parts) + "\n"


def figure(comparison: Comparison) -> bytes:
    """PNG: Δ = B − A per common cell with the Welch 95% interval of the difference; marked cells in red."""
    from matplotlib.figure import Figure

    from minibehavior_abil.reporting.plots import _png

    diffs = comparison.common
    shown, _ = _shown(comparison)
    fig = Figure(figsize=(9, 1.6 + 0.17 * len(diffs)), layout="constrained")
    ax = fig.subplots()
    for marked, colour in ((False, "C0"), (True, "C3")):  # one call per colour: one per cell is slow
        chosen = [(y, d) for y, d in enumerate(diffs) if bool(d.beyond_spread) == marked]
        if not chosen:
            continue
        halves = [0.0 if math.isnan(d.delta_half_width) else d.delta_half_width for _, d in chosen]
        ys, deltas = [y for y, _ in chosen], [d.delta for _, d in chosen]
        ax.errorbar(deltas, ys, xerr=halves, fmt="o", color=colour, markersize=3, capsize=2, linestyle="none")
    labels = [" / ".join(_cell_columns(d.key)[i] for i in shown) for d in diffs]
    ax.set_yticks(range(len(diffs)), labels, fontsize=6)
    ax.set_ylim(len(diffs) - 0.5, -0.5)
    ax.axvline(0.0, color="black", linewidth=0.8)
    ax.set_xlabel(
        "Δ success rate (B − A), Welch 95% interval (none for one seed); red: the side intervals do not overlap"
    )
    ax.set_title(f"{Path(comparison.b).name} − {Path(comparison.a).name} ({comparison.suite})", fontsize=9)
    ax.grid(axis="x", alpha=0.3)
    return _png(fig)
