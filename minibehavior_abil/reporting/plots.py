"""Leaderboard figures as PNG bytes: per-task success (Basic and Gen) and success against demonstrations.

Drawn on a bare ``matplotlib.figure.Figure`` with the Agg canvas (no pyplot, so no global figure state), and
saved without the software-version metadata, so the same rows give the same bytes.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING, Any

from minibehavior_abil.reporting.rows import DATA_EFFICIENCY_SPLIT, MAIN_SPLITS

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

LINESTYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "D", "^", "v", "P")


def _png(figure: Figure) -> bytes:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100, metadata={"Software": None})
    return buffer.getvalue()


def success_by_task(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> bytes:
    """Horizontal bars of our mean success (± std over seeds) per task and method, one panel per main split.

    The paper's values are drawn as diamonds on the bars of the same method.
    """
    import numpy as np
    from matplotlib.artist import Artist
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    main = paper.loc[paper["table"] == "main"]
    splits = [split for split, _ in MAIN_SPLITS]
    tasks = sorted(set(frame.loc[frame["split"].isin(splits), "task"]) | set(main["task"]))
    figure = Figure(figsize=(13, 1.5 + 0.55 * len(tasks)), layout="constrained")
    axes = figure.subplots(1, len(MAIN_SPLITS), sharey=True, squeeze=False)[0]
    for ax, (split, label) in zip(axes, MAIN_SPLITS, strict=True):
        _split_panel(ax, frame.loc[frame["split"] == split], main.loc[main["split"] == split], tasks, methods)
        ax.set_title(label)
    axes[0].set_yticks(np.arange(len(tasks)), [task.replace("_", " ") for task in tasks])
    axes[0].invert_yaxis()
    # Handles are built by hand: a method without bars would otherwise get a default colour in the legend.
    handles: list[Artist] = [Patch(color=f"C{index}", label=method) for index, method in enumerate(methods)]
    handles.append(
        Line2D([], [], marker="D", linestyle="none", color="white", markeredgecolor="black", label="paper")
    )
    # Below the panels, not inside one: with ten or more methods and seeds the bars reach every corner.
    figure.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize="small")
    return _png(figure)


def _split_panel(
    ax: Any, ours: pd.DataFrame, paper: pd.DataFrame, tasks: list[str], methods: list[str]
) -> None:
    """One split's panel: a bar per (task, method) of our rows, a diamond per paper value."""
    import numpy as np

    height = 0.8 / len(methods)
    for index, method in enumerate(methods):
        y = np.arange(len(tasks)) + (index - (len(methods) - 1) / 2) * height
        mine = ours.loc[ours["method"] == method]
        stats = mine.groupby("task")["success_rate"].agg(["mean", "std"]).reindex(tasks)
        shown = stats["mean"].notna().to_numpy()
        ax.barh(
            y[shown],
            stats["mean"][shown],
            height,
            xerr=stats["std"][shown].fillna(0.0),
            color=f"C{index}",
            error_kw={"elinewidth": 0.8, "capsize": 1.5},
        )
        ref = paper.loc[paper["method"] == method].set_index("task")["success_mean"].reindex(tasks)
        known = ref.notna().to_numpy()
        ax.plot(ref[known], y[known], "D", color=f"C{index}", markeredgecolor="black", markersize=4)
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("success rate")
    ax.grid(axis="x", alpha=0.3)


def data_efficiency(frame: pd.DataFrame, tasks: list[str], methods: list[str]) -> bytes:
    """Mean success (± std over seeds) against demonstrations, one panel per task, one line per method."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(4.2 * len(tasks), 4.2), layout="constrained")
    axes = figure.subplots(1, len(tasks), squeeze=False, sharey=True)[0]
    for ax, task in zip(axes, tasks, strict=True):
        rows = frame.loc[(frame["split"] == DATA_EFFICIENCY_SPLIT) & (frame["task"] == task)]
        _efficiency_panel(ax, rows, methods)
        ax.set_title(task.replace("_", " "))
    axes[0].set_ylabel("success rate")
    axes[-1].legend(fontsize="small")
    return _png(figure)


def _efficiency_panel(ax, rows: pd.DataFrame, methods: list[str]) -> None:
    """One task's success against demonstrations (log x axis when the budgets span 10x or more)."""
    variants = sorted(set(rows["eval_variant"]))
    for index, method in enumerate(methods):
        for style, variant in zip(LINESTYLES * len(variants), variants, strict=False):
            ours = rows.loc[(rows["method"] == method) & (rows["eval_variant"] == variant)]
            if ours.empty:
                continue
            stats = ours.groupby("demos")["success_rate"].agg(["mean", "std"]).sort_index()
            label = method if len(variants) == 1 else f"{method} ({variant})"
            ax.errorbar(
                stats.index,
                stats["mean"],
                yerr=stats["std"].fillna(0.0),
                color=f"C{index}",
                linestyle=style,
                # A marker shape per method, hollow, so a method whose numbers equal an earlier one's
                # (abil-oracle and ABIL-BC, say) does not hide it.
                marker=MARKERS[index % len(MARKERS)],
                markerfacecolor="none",
                markersize=7,
                capsize=3,
                label=label,
            )
    budgets = sorted(set(rows["demos"]))
    if budgets and budgets[0] > 0 and budgets[-1] >= 10 * budgets[0]:
        ax.set_xscale("log")
        ax.minorticks_off()
    ax.set_xticks(budgets, [str(budget) for budget in budgets])
    ax.set_ylim(0.0, 1.05)
    ax.set_xlabel("demonstrations per task")
    ax.grid(alpha=0.3)
