"""The leaderboard report: ``<suite>.md`` and its figures, generated from the CSV beside the paper's numbers.

Rows (schema, reading, upserts) are :mod:`rows`; the paper's numbers :mod:`paper`; the tables :mod:`markdown`
and the figures :mod:`plots`. This module only puts them together. pandas and matplotlib are imported inside
those modules' functions, so importing this one stays cheap.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from minibehavior_abil.reporting import plots, robustness
from minibehavior_abil.reporting.markdown import render
from minibehavior_abil.reporting.paper import PAPER_METHODS, load_paper_results
from minibehavior_abil.reporting.rows import atomic_write
from minibehavior_abil.reporting.suite_rows import data_efficiency_tasks, load_suite_rows, ordered_methods
from minibehavior_abil.spec.perturb.kinds import PERTURBATION_LOG

if TYPE_CHECKING:
    import pandas as pd


def _paper_frame(paper: pd.DataFrame | str | os.PathLike[str] | None, suite: str) -> pd.DataFrame:
    if paper is None or isinstance(paper, (str, os.PathLike)):
        return load_paper_results(paper, suite)
    return paper


def perturbation_log_path(csv_path: str | os.PathLike[str]) -> Path:
    """``<stem>-kb_perturbations.csv`` beside the leaderboard CSV ``<stem>.csv`` (written by ``abil-bench run``)."""
    path = Path(csv_path)
    return path.with_name(f"{path.stem}-{PERTURBATION_LOG}")


def render_markdown(
    csv_path: str | os.PathLike[str], suite: str, paper: pd.DataFrame | str | os.PathLike[str] | None = None
) -> str:
    """The leaderboard markdown for ``suite``, generated from ``csv_path``; deterministic for a given CSV.

    Args:
        csv_path: the leaderboard CSV.
        suite: the suite whose rows are shown (latest suite version; latest version of each task).
        paper: the paper's numbers as returned by :func:`load_paper_results`, or a path to such a CSV;
            by default the shipped copy.

    Raises:
        LeaderboardError: the CSV is malformed or has no rows for ``suite``.
    """
    frame, notes = load_suite_rows(csv_path, suite)
    figure = f"{Path(csv_path).stem}-success_by_task.png"
    return render(
        frame,
        _paper_frame(paper, suite),
        suite=suite,
        source=Path(csv_path).name,
        notes=notes,
        figure=figure,
        perturbation_log=perturbation_log_path(csv_path),
    )


def write_leaderboard(
    csv_path: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    suite: str,
    paper: pd.DataFrame | str | os.PathLike[str] | None = None,
) -> list[Path]:
    """Write ``<stem>.md``, ``<stem>-success_by_task.png`` (and ``<stem>-data_efficiency.png`` /
    ``<stem>-kb_robustness.png`` when there are data-efficiency / kb_robustness rows) for the CSV ``<stem>.csv``:
    one report per leaderboard file, so presets never mix.

    Every file is written atomically; the markdown last, so that the figures it links exist.

    Returns:
        The paths written, figures first.
    """
    frame, notes = load_suite_rows(csv_path, suite)
    reference = _paper_frame(paper, suite)
    methods = ordered_methods([*PAPER_METHODS, *frame["method"]])
    out, stem = Path(out_dir), Path(csv_path).stem
    figures = {f"{stem}-success_by_task.png": plots.success_by_task(frame, reference, methods)}
    efficiency_tasks = data_efficiency_tasks(frame)
    if efficiency_tasks:
        figures[f"{stem}-data_efficiency.png"] = plots.data_efficiency(frame, efficiency_tasks, methods)
    kb_figure = robustness.figure(frame, methods)
    if kb_figure is not None:
        figures[f"{stem}-{robustness.FIGURE}"] = kb_figure
    for name, png in figures.items():
        atomic_write(out / name, png)
    figure = f"{stem}-success_by_task.png"
    text = render(
        frame,
        reference,
        suite=suite,
        source=Path(csv_path).name,
        notes=notes,
        figure=figure,
        perturbation_log=perturbation_log_path(csv_path),
    )
    atomic_write(out / f"{stem}.md", text.encode("utf-8"))
    return [*(out / name for name in figures), out / f"{stem}.md"]
