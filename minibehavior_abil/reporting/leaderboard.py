"""The leaderboard report: ``<suite>.md`` and its figures, generated from the CSV beside the paper's numbers.

The markdown is rendered here from a suite's result rows (:func:`render_markdown`, on the rows
:func:`minibehavior_abil.reporting.suite_rows.load_suite_rows` reads), with the paper's numbers
(:mod:`~minibehavior_abil.reporting.paper`) beside ours; the figures are :mod:`~minibehavior_abil.reporting.plots`.
Output is deterministic: rows and columns are sorted, floats have a fixed format
(:mod:`~minibehavior_abil.reporting.cells`), tabulate's parsing is off. pandas and matplotlib are imported
inside functions, so importing this module stays cheap.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

from minibehavior_abil.paper.horizons import paper_horizon
from minibehavior_abil.reporting import intervals, plots, robustness
from minibehavior_abil.reporting.cells import (
    DASH,
    SPREAD_MARK,
    SPREAD_STD,
    bounds,
    cell,
    cells,
    mean_std,
    num,
    paper_cells,
    signed,
    table,
)
from minibehavior_abil.reporting.paper import PAPER_METHODS, compositional_variants, load_paper_results
from minibehavior_abil.reporting.rows import DATA_EFFICIENCY_SPLIT, MAIN_SPLITS, atomic_write
from minibehavior_abil.reporting.suite_rows import (
    data_efficiency_tasks,
    load_suite_rows,
    ordered_methods,
    presets_title,
)
from minibehavior_abil.spec.perturb.kinds import PERTURBATION_LOG

if TYPE_CHECKING:
    import pandas as pd


SUMMARY_CAPTION = (
    "Macro average over tasks of the per-task mean. The std is over seeds of the per-seed macro average, using"
    " the seeds that cover every task; the 95% interval is a bootstrap over those seeds (seeds drawn with"
    " replacement, per task the drawn seeds' mean, then the macro average; — with one seed). Δ is ours minus"
    " the paper's, both averaged over the tasks both have."
)
PAPER_HORIZON = "paper_horizon_success"
"""The row column with success within the paper's horizon (NaN where there is none, or in older rows)."""
INTERVALS_CAPTION = (
    f"Per cell, the mean over seeds with its {intervals.LEVEL:.0%} interval: a two-level percentile bootstrap"
    f" ({intervals.DRAWS} draws, generator seed {intervals.SEED}): the seeds drawn with replacement, then each"
    " drawn seed's episodes as Binomial(episodes, its success rate) / episodes. With one seed it covers the"
    " episodes only; with three it is coarse."
)
PAPER_HORIZON_CAPTION = (
    "Success within the paper's evaluation horizon (its `MAX_STEPS`, BC/DT scripts; ABIL's where they differ),"
    " from the same episodes as the main table (each episode records the step at which its goal first held):"
    " mean ± std over seeds, the paper's number beside it. — where the paper has no horizon for the task or no"
    " row records the column yet."
)


def _split_order(split: str) -> tuple[int, str]:
    known = [*(s for s, _ in MAIN_SPLITS), "compositional", DATA_EFFICIENCY_SPLIT]
    return (known.index(split) if split in known else len(known), split)


def render(
    frame: pd.DataFrame,
    paper: pd.DataFrame,
    *,
    suite: str,
    source: str,
    notes: list[str],
    figure: str = "success_by_task.png",
    perturbation_log: os.PathLike[str] | None = None,
) -> str:
    """The whole markdown document for one suite, from its rows (:func:`.suite_rows.load_suite_rows`).

    ``figure`` names the per-task figure (the others are named after it); ``perturbation_log``: the runner's
    record of knowledge perturbations, listed in the knowledge-robustness section.
    """
    methods = ordered_methods([*PAPER_METHODS, *frame["method"]])
    parts = [
        *_header(frame, suite, source, notes),
        "## Summary",
        SUMMARY_CAPTION,
        _summary(frame, paper, methods),
        "## Main table (Basic and Gen)",
        *_main(frame, paper, methods),
        f"![Per-task success rate, Basic and Gen; diamonds are the paper's values]({figure})",
        *_paper_horizon(frame, paper, methods),
        "## Per-task 95% intervals (Basic and Gen)",
        INTERVALS_CAPTION,
        _intervals(frame, methods),
        "## Compositional generalisation",
        _compositional(frame, paper, methods),
        "## Data efficiency",
        *_data_efficiency(frame, methods, figure.replace("success_by_task", "data_efficiency")),
        *robustness.section(
            frame, methods, perturbation_log, figure.replace("success_by_task", "kb_robustness")
        ),
        *_other_splits(frame),
        "## Timing",
        _timing(frame, paper, methods),
        "## Coverage (seeds × episodes per seed, demonstrations per task)",
        _coverage(frame),
        "## Provenance",
        _provenance(frame),
    ]
    return "\n\n".join(parts) + "\n"


def _header(frame: pd.DataFrame, suite: str, source: str, notes: list[str]) -> list[str]:
    """The generated-file marker, the title, the source with its notes, and how to read the numbers."""
    return [
        f"<!-- generated by `abil-bench leaderboard --suite {suite}`; do not edit -->",
        f"# Leaderboard: `{suite}`" + presets_title(frame),
        f"Generated from `{source}`. " + " ".join(notes),
        "Success rate over evaluated episodes: mean ± sample std (n − 1) over seeds; one seed shows the mean alone;"
        f" {DASH} means no run; {SPREAD_MARK} marks a cell whose std over seeds is at least {SPREAD_STD}: one"
        " seed more or less, or another CPU, can move its mean by as much (docs/results.md, Reproducibility); the"
        " intervals are 95% bootstrap intervals (per cell over seeds and episodes, per macro average over"
        " seeds; sections Summary and Per-task 95% intervals say how they are drawn)."
        " *(paper x)* is the ABIL paper's number (KDD 2025), *n/a* where its slides are"
        " unreadable. The paper's PDSketch baseline is not re-run here. The tables report the success rate only;"
        " the CSV's `goal_fraction` is the share of the grounded goal's top-level conjuncts that hold at the end of"
        " an episode, not the paper's per-task partial score (which differs in six tasks).",
    ]


def _has_paper_horizon(frame: pd.DataFrame) -> bool:
    """Whether any Basic or Gen row records success at the paper's horizon (older CSVs have none)."""
    main = frame.loc[frame["split"].isin([s for s, _ in MAIN_SPLITS])]
    return PAPER_HORIZON in main and bool(main[PAPER_HORIZON].notna().any())


def _macro(ours: pd.DataFrame, column: str) -> tuple[pd.Series, pd.DataFrame]:
    """Per task the mean of ``column`` over seeds, and the seeds x tasks table of the seeds that cover every
    task (rows where ``column`` is NaN left out)."""
    ours = ours.loc[ours[column].notna()]
    means = ours.groupby("task")[column].mean()
    per_seed = ours.pivot_table(index="seed", columns="task", values=column).dropna()
    return means, per_seed


def _summary(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> str:
    main = paper.loc[paper["table"] == "main"]
    at_paper_horizon = _has_paper_horizon(frame)
    rows = []
    for method in methods:
        for split, label in MAIN_SPLITS:
            ours = frame.loc[(frame["split"] == split) & (frame["method"] == method)]
            means, per_seed = _macro(ours, "success_rate")
            ref = main.loc[(main["split"] == split) & (main["method"] == method)].set_index("task")
            ref = ref["success_mean"].dropna()
            both = means.index.intersection(ref.index)
            seeds = ours["seed"].nunique()
            interval = intervals.macro_interval(per_seed.to_numpy()) if len(per_seed.columns) else None
            row = [
                method,
                label,
                mean_std(means.mean(), per_seed.mean(axis=1).std(), len(per_seed)) if len(means) else DASH,
                bounds(*interval) if interval else DASH,
                num(ref.mean()) if len(ref) else DASH,
                signed((means[both] - ref[both]).mean()) if len(both) else DASH,
            ]
            if at_paper_horizon:
                row += _summary_at_paper_horizon(ours, ref)
            row += [
                f"{len(means)} / {len(ref)} / {len(both)}",
                f"{seeds}" + (f" ({len(per_seed)} cover all)" if len(per_seed) < seeds else ""),
            ]
            rows.append(row)
    headers = ["method", "setting", "ours", "95% interval", "paper", "Δ on shared tasks"]
    if at_paper_horizon:
        headers += ["ours @ paper horizon", "Δ @ paper horizon"]
    headers += ["tasks: ours / paper / both", "seeds"]
    return table(headers, rows)


def _summary_at_paper_horizon(ours: pd.DataFrame, ref: pd.Series) -> list[str]:
    """The summary's two paper-horizon cells: our macro average at the paper's horizon (over the tasks that
    have it) and its difference to the paper's on the tasks both have."""
    means, per_seed = _macro(ours, PAPER_HORIZON)
    if not len(means):
        return [DASH, DASH]
    both = means.index.intersection(ref.index)
    shown = mean_std(means.mean(), per_seed.mean(axis=1).std(), len(per_seed))
    if len(means) < ours["task"].nunique():
        shown += f" ({len(means)} tasks)"
    return [shown, signed((means[both] - ref[both]).mean()) if len(both) else DASH]


def _main(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> list[str]:
    ours = cells(frame.loc[frame["split"].isin([s for s, _ in MAIN_SPLITS])], ["split", "task"])
    ref = paper_cells(paper, "main", ["split", "task"])
    tasks = sorted({key[1] for key in ours} | {key[1] for key in ref})
    headers = ["task", *(f"{m} {label}" for m in methods for _, label in MAIN_SPLITS)]
    rows = [
        [
            task,
            *(cell(ours.get((s, task, m)), ref.get((s, task, m))) for m in methods for s, _ in MAIN_SPLITS),
        ]
        for task in tasks
    ]
    main = paper.loc[(paper["table"] == "main") & paper["method"].isin(methods) & (paper["note"] != "")]
    notes = [f"- `{r['task']}`, {r['setting']}, {r['method']}: {r['note']}." for _, r in main.iterrows()]
    return [table(headers, rows), "Paper notes:\n\n" + "\n".join(notes)] if notes else [table(headers, rows)]


def _paper_horizon(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> list[str]:
    """The section with success at the paper's horizon per task, beside the paper's; none when no Basic or Gen
    row records it (CSVs written before the column)."""
    if not _has_paper_horizon(frame):
        return []
    ours = cells(
        frame.loc[frame["split"].isin([s for s, _ in MAIN_SPLITS])], ["split", "task"], PAPER_HORIZON
    )
    ref = paper_cells(paper, "main", ["split", "task"])
    tasks = sorted({key[1] for key in ours} | {key[1] for key in ref})
    headers = ["task", "paper horizon", *(f"{m} {label}" for m in methods for _, label in MAIN_SPLITS)]
    rows = [
        [
            task,
            _horizons(task),
            *(cell(ours.get((s, task, m)), ref.get((s, task, m))) for m in methods for s, _ in MAIN_SPLITS),
        ]
        for task in tasks
    ]
    return ["## At the paper's horizon (Basic and Gen)", PAPER_HORIZON_CAPTION, table(headers, rows)]


def _horizons(task: str) -> str:
    """The paper's horizon of ``task`` on Basic and Gen: one number, with ABIL's beside it where its scripts
    differ (boxing_books_up_for_storage), per setting where the settings differ."""

    def text(variant: str) -> str:
        ours, abil = paper_horizon(task, variant, "bc"), paper_horizon(task, variant, "abil-bc")
        return DASH if ours is None else str(ours) if ours == abil else f"{ours} (ABIL {abil})"

    basic, gen = text("base"), text("gen")
    return basic if basic == gen else f"Basic {basic}; Gen {gen}"


def _intervals(frame: pd.DataFrame, methods: list[str]) -> str:
    """Per task and method x setting, the mean with its bootstrap interval over seeds and episodes."""
    main = frame.loc[frame["split"].isin([s for s, _ in MAIN_SPLITS])]
    groups = {key: group for key, group in main.groupby(["split", "task", "method"], sort=True)}
    tasks = sorted({key[1] for key in groups})

    def shown(group: pd.DataFrame | None) -> str:
        if group is None:
            return DASH
        low, high = intervals.cell_interval(group["success_rate"].tolist(), group["episodes"].tolist())
        return f"{group['success_rate'].mean():.2f} {bounds(low, high, 2)}"

    headers = ["task", *(f"{m} {label}" for m in methods for _, label in MAIN_SPLITS)]
    rows = [[t, *(shown(groups.get((s, t, m))) for m in methods for s, _ in MAIN_SPLITS)] for t in tasks]
    return table(headers, rows)


def _compositional(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> str:
    by = ["task", "train_variant", "eval_variant"]
    ours = cells(frame.loc[frame["split"] == "compositional"], by)
    ref = paper_cells(paper, "compositional", by)
    keys = {key[:3] for key in ours} | {key[:3] for key in ref}

    def count(task: str, variant: str) -> int | None:
        counts = {v: n for n, v in compositional_variants().get(task, {}).items()}
        return counts.get(variant)

    order = sorted(keys, key=lambda k: (k[0], k[1], count(k[0], k[2]) or math.inf, k[2]))
    headers = ["task", "train", "eval", "objects", *methods]
    rows = [
        [
            task,
            train,
            ev,
            str(count(task, ev) or DASH),
            *(cell(ours.get((task, train, ev, m)), ref.get((task, train, ev, m))) for m in methods),
        ]
        for task, train, ev in order
    ]
    return table(headers, rows)


def _data_efficiency(
    frame: pd.DataFrame, methods: list[str], figure_file: str = "data_efficiency.png"
) -> list[str]:
    rows_of_split = frame.loc[frame["split"] == DATA_EFFICIENCY_SPLIT]
    tasks = data_efficiency_tasks(frame)
    if not tasks:
        return [f"No rows with split `{DATA_EFFICIENCY_SPLIT}`, so the figure `{figure_file}` is not drawn."]
    by = ["task", "eval_variant", "demos"]
    ours = cells(rows_of_split, by)
    shown = ordered_methods(rows_of_split["method"])
    keys = sorted({key[:3] for key in ours})
    rows = [[t, v, str(d), *(cell(ours.get((t, v, d, m)), None) for m in shown)] for t, v, d in keys]
    names = ", ".join(f"`{task}`" for task in tasks)
    figure = f"![Success rate against demonstrations per task, {names}]({figure_file})"
    return [table(["task", "eval", "demos", *shown], rows), figure]


def _other_splits(frame: pd.DataFrame) -> list[str]:
    known = {*(s for s, _ in MAIN_SPLITS), "compositional", DATA_EFFICIENCY_SPLIT, robustness.SPLIT}
    parts = []
    for split in sorted(set(frame["split"]) - known):
        rows_of_split = frame.loc[frame["split"] == split]
        ours = cells(rows_of_split, ["task", "train_variant", "eval_variant"])
        shown = ordered_methods(rows_of_split["method"])
        keys = sorted({key[:3] for key in ours})
        rows = [[t, tr, ev, *(cell(ours.get((t, tr, ev, m)), None) for m in shown)] for t, tr, ev in keys]
        parts += [f"## Split `{split}`", table(["task", "train", "eval", *shown], rows)]
    return parts


def _timing(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> str:
    timing = paper.loc[paper["table"] == "timing"].set_index("method")["note"]
    rows = []
    for method in methods:
        ours = frame.loc[frame["method"] == method]
        note = str(timing.get(method, "")).removeprefix("averaged time per evaluation ")
        rows.append(
            [
                method,
                str(len(ours)),
                num(ours["seconds_per_episode"].mean()),
                num(ours["train_seconds"].mean(), 1),
                note or DASH,
            ]
        )
    headers = ["method", "runs", "s / evaluated episode", "training s", "paper: averaged time per evaluation"]
    caption = (
        "Ours: mean over all runs (rows) of the method, every split. The paper does not say whether its time is"
        " per episode or per 100-episode evaluation."
    )
    return table(headers, rows) + "\n\n" + caption


def _coverage(frame: pd.DataFrame) -> str:
    methods = ordered_methods(frame["method"])
    groups = {
        key: group for key, group in frame.groupby(["split", "task", "eval_variant", "method"], sort=True)
    }
    keys = sorted({key[:3] for key in groups}, key=lambda k: (_split_order(k[0]), k[1:]))
    rows = [[s, t, v, *(_coverage_cell(groups.get((s, t, v, m))) for m in methods)] for s, t, v in keys]
    return table(["split", "task", "eval", *methods], rows)


def _coverage_cell(group: pd.DataFrame | None) -> str:
    if group is None:
        return DASH
    seeds, episodes = group["seed"].nunique(), sorted(set(group["episodes"]))
    if len(group) == seeds and len(episodes) == 1:
        text = f"{seeds} × {episodes[0]}"
    else:
        text = f"{seeds} seeds, {len(group)} runs, {group['episodes'].sum()} ep"
    low, high = group["demos"].min(), group["demos"].max()
    return f"{text}, {low} demos" if low == high else f"{text}, {low}–{high} demos"


def _provenance(frame: pd.DataFrame) -> str:
    rows = []
    for (commit, version), group in frame.groupby(["git_commit", "package_version"], sort=True):
        dates = sorted(group["date"])
        span = dates[0] if dates[0] == dates[-1] else f"{dates[0]} … {dates[-1]}"
        shown = f"`{commit}`" if commit else DASH
        codes = ", ".join(f"`{c}`" for c in sorted(set(group["code_hash"])))
        rows.append(
            [shown, version or DASH, codes, str(len(group)), str(group["config_hash"].nunique()), span]
        )
    return table(["git commit", "package version", "code hash", "rows", "config hashes", "dates"], rows)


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
