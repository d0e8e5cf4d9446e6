"""The ``kb_robustness`` section of the leaderboard: success against perturbation severity, per kind.

Rows of the split carry the perturbation kind (``none`` for the knowledge base as written), its severity and
seed, and for ABIL models the knowledge fit (``kb_fit_explained``: share of the training demonstrations the
KB explains at zero abduction cost on the true atoms). The summary compares, per method and kind, the success
at each severity with the unperturbed KB *on the same tasks and seeds* (a kind that has no valid draw on a task
is not run there; ``kb_perturbations.csv`` says why). The correlation says whether the fit predicts the loss.
"""

from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

from minibehavior_abil.reporting.cells import table

if TYPE_CHECKING:
    import pandas as pd

SPLIT = "kb_robustness"
"""The split this section reports."""
NONE = "none"
DASH = "—"
FIGURE = "kb_robustness.png"


def split_rows(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows of the ``kb_robustness`` split."""
    return frame.loc[frame["split"] == SPLIT]


def _num(value: float, digits: int = 3) -> str:
    return (
        DASH if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"
    )


def with_reference(rows: pd.DataFrame) -> pd.DataFrame:
    """Perturbed rows with ``reference``: the unperturbed success of the same task, method and seed."""
    base = rows.loc[rows["perturbation"] == NONE, ["task", "method", "seed", "success_rate"]]
    base = base.rename(columns={"success_rate": "reference"})
    perturbed = rows.loc[rows["perturbation"] != NONE]
    return perturbed.merge(base, on=["task", "method", "seed"], how="left")


def summary_rows(rows: pd.DataFrame, methods: list[str]) -> list[list[str]]:
    """Per method, kind and severity: tasks, runs, success with the perturbed and with the unperturbed KB, fit."""
    paired = with_reference(rows)
    out = []
    for method in methods:
        mine = paired.loc[paired["method"] == method]
        if mine.empty:  # a knowledge-free method (BC): its unperturbed success is the reference line
            own = rows.loc[(rows["method"] == method) & (rows["perturbation"] == NONE)]
            out.append(
                [
                    method,
                    "(reads no KB)",
                    "0",
                    str(own["task"].nunique()),
                    str(len(own)),
                    _num(own["success_rate"].mean()),
                    DASH,
                    DASH,
                    DASH,
                ]
            )
            continue
        for (kind, severity), group in mine.groupby(["perturbation", "severity"], sort=True):
            out.append(
                [
                    method,
                    kind,
                    str(severity),
                    str(group["task"].nunique()),
                    str(len(group)),
                    _num(group["reference"].mean()),
                    _num(group["success_rate"].mean()),
                    _num(group["success_rate"].mean() - group["reference"].mean()),
                    _num(group["kb_fit_explained"].mean()),
                ]
            )
    return out


def fit_correlation(rows: pd.DataFrame) -> list[list[str]]:
    """Per method with a fit: Pearson r between the fit and the loss (unperturbed minus perturbed success)."""
    paired = with_reference(rows).dropna(subset=["kb_fit_explained", "reference"])
    out = []
    for method, group in paired.groupby("method", sort=True):
        loss = group["reference"] - group["success_rate"]
        fit = group["kb_fit_explained"]
        enough = len(group) >= 3 and loss.std() > 0 and fit.std() > 0
        r = float(fit.corr(loss)) if enough else math.nan
        out.append([method, str(len(group)), _num(fit.mean()), _num(loss.mean()), _num(r)])
    return out


def impossible_perturbations(log_path: os.PathLike[str] | None) -> list[dict[str, str]]:
    """The records of ``kb_perturbations.csv`` whose status is ``impossible`` (none if there is no file)."""
    if log_path is None or not Path(log_path).is_file():
        return []
    with Path(log_path).open(newline="", encoding="utf-8") as handle:
        return [r for r in csv.DictReader(io.StringIO(handle.read())) if r.get("status") == "impossible"]


def section(
    frame: pd.DataFrame,
    methods: list[str],
    log_path: os.PathLike[str] | None = None,
    figure_name: str = FIGURE,
) -> list[str]:
    """The markdown parts of the section (empty when the leaderboard has no ``kb_robustness`` rows)."""
    rows = split_rows(frame)
    if rows.empty:
        return []
    shown = [m for m in methods if m in set(rows["method"])]
    parts = [
        "## Knowledge robustness (`kb_robustness`)",
        "The learners abduce and act with a perturbed knowledge base; the demonstrations come from the expert with"
        " the correct one (docs/knowledge_robustness.md). Success is the mean over runs (tasks x seeds) where the"
        " kind has a valid draw; *unperturbed* is the same tasks and seeds with the KB as written; *fit* is the"
        " share of training demonstrations the KB explains at zero abduction cost on the true atoms.",
        table(
            ["method", "kind", "severity", "tasks", "runs", "unperturbed", "perturbed", "Δ", "fit"],
            summary_rows(rows, shown),
        ),
        f"![Success against severity per perturbation kind]({figure_name})",
        "Does the fit predict the loss? Pearson r over perturbed runs between the fit and the loss (unperturbed"
        " minus perturbed success of the same task and seed); a negative r means a KB that explains fewer"
        " demonstrations loses more.",
        table(["method", "runs", "mean fit", "mean loss", "r(fit, loss)"], fit_correlation(rows)),
    ]
    impossible = impossible_perturbations(log_path)
    if impossible and log_path is not None:
        listed = [[r["task"], r["perturbation"], r["reason"][:160]] for r in impossible]
        parts += [
            f"Perturbations with no valid draw ({len(impossible)}, from `{Path(log_path).name}`):",
            table(["task", "perturbation", "reason"], listed),
        ]
    return parts


def figure(frame: pd.DataFrame, methods: list[str]) -> bytes | None:
    """Mean success against severity (0 = unperturbed, same tasks and seeds), one panel per kind; None if no rows."""
    from matplotlib.figure import Figure

    from minibehavior_abil.reporting.plots import _png

    rows = split_rows(frame)
    paired = with_reference(rows)
    if paired.empty:
        return None
    free = [m for m in methods if m in set(rows["method"]) and m not in set(paired["method"])]
    kinds = sorted(set(paired["perturbation"]))
    fig = Figure(figsize=(3.2 * len(kinds), 3.4), layout="constrained")
    axes = fig.subplots(1, len(kinds), sharey=True, squeeze=False)[0]
    for ax, kind in zip(axes, kinds, strict=True):
        for index, method in enumerate(m for m in methods if m in set(paired["method"])):
            group = paired.loc[(paired["perturbation"] == kind) & (paired["method"] == method)]
            if group.empty:
                continue
            by = group.groupby("severity")
            xs = [0, *by.groups]
            ys = [group["reference"].mean(), *(g["success_rate"].mean() for _, g in by)]
            ax.plot(xs, ys, marker="o", color=f"C{index}", label=method)
        for index, method in enumerate(free):  # knowledge-free references: their success on the split's tasks
            level = rows.loc[rows["method"] == method, "success_rate"].mean()
            ax.axhline(level, color="gray", linestyle=("--", ":", "-.")[index % 3], label=f"{method} (no KB)")
        ax.set_title(kind.replace("_", " "), fontsize="medium")
        ax.set_xlabel("severity (0 = unperturbed)")
        ax.set_xticks(sorted({0, *paired["severity"]}))
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("success rate")
    axes[-1].legend(fontsize="small")
    return _png(fig)
