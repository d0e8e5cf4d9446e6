"""Render a suite's leaderboard markdown from its result rows, with the paper's numbers beside ours.

Used by :func:`minibehavior_abil.reporting.leaderboard.render_markdown` and ``write_leaderboard``. Output is
deterministic: rows and columns are sorted, floats have a fixed format (``cells.py``), tabulate's parsing is off.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from minibehavior_abil.reporting.cells import (
    DASH,
    cell,
    cells,
    mean_std,
    num,
    paper_cells,
    signed,
    table,
)
from minibehavior_abil.reporting.paper import PAPER_METHODS, compositional_variants
from minibehavior_abil.reporting.rows import (
    COLUMNS,
    DATA_EFFICIENCY_SPLIT,
    MAIN_SPLITS,
    METHOD_ORDER,
    LeaderboardError,
    read_rows,
)

if TYPE_CHECKING:
    import pandas as pd


def ordered_methods(methods: Iterable[str]) -> list[str]:
    """Methods in ``METHOD_ORDER``, then any others alphabetically (duplicates removed)."""
    unique = set(methods)
    return [m for m in METHOD_ORDER if m in unique] + sorted(unique - set(METHOD_ORDER))


def data_efficiency_task(frame: pd.DataFrame) -> str | None:
    """The task drawn in ``data_efficiency.png``: most demonstration budgets, ties alphabetical; None if no rows."""
    budgets = frame.loc[frame["split"] == DATA_EFFICIENCY_SPLIT].groupby("task")["demos"].nunique()
    return min(budgets.index, key=lambda task: (-budgets[task], task)) if len(budgets) else None


def load_suite(csv_path: str | os.PathLike[str], suite: str) -> tuple[pd.DataFrame, list[str]]:
    """Rows of ``suite`` at its latest suite version and each task's latest task version, plus notes on the rest.

    Raises:
        LeaderboardError: the CSV is malformed or has no rows for ``suite``.
    """
    import pandas as pd

    rows = read_rows(csv_path)
    chosen = [row for row in rows if row.suite == suite]
    if not chosen:
        present = ", ".join(sorted({row.suite for row in rows})) or "none"
        raise LeaderboardError(f"{csv_path}: no rows for suite {suite!r} (suites present: {present})")
    version = max(row.suite_version for row in chosen)
    latest = [row for row in chosen if row.suite_version == version]
    task_version: dict[str, int] = {}
    for row in latest:
        task_version[row.task] = max(row.task_version, task_version.get(row.task, row.task_version))
    kept = [row for row in latest if row.task_version == task_version[row.task]]
    notes = [f"Suite version {version}; {_rows(len(kept))}."]
    if len(latest) < len(chosen):
        notes.append(f"Not shown: {_rows(len(chosen) - len(latest))} of older suite versions.")
    if len(kept) < len(latest):
        notes.append(f"Not shown: {_rows(len(latest) - len(kept))} of older task versions.")
    records = [{name: getattr(row, name) for name in COLUMNS} for row in kept]
    frame = pd.DataFrame.from_records(records, columns=list(COLUMNS))
    return _label_configs(frame, notes), notes


def _label_configs(frame: pd.DataFrame, notes: list[str]) -> pd.DataFrame:
    """Give each (preset, learner config) of a method its own method label, so no table averages across them.

    A file written by one preset with one config per method keeps the plain method names; otherwise a method
    with several configs shows as ``bc [default 1a2b3c]`` per config (preset and the first characters of the
    learner config hash), and a note says so.
    """
    configs = frame.groupby("method")[["preset", "learner_config_hash"]].nunique()
    mixed = [m for m in configs.index if (configs.loc[m] > 1).any()]
    if not mixed:
        return frame
    frame = frame.copy()
    rows = frame["method"].isin(mixed)
    suffix = " [" + frame.loc[rows, "preset"] + " " + frame.loc[rows, "learner_config_hash"].str[:6] + "]"
    frame.loc[rows, "method"] = frame.loc[rows, "method"] + suffix
    notes.append(
        f"{', '.join(sorted(mixed))}: rows of different presets or learner configs are shown apart, labelled"
        " [preset learner-config-hash]; they are never averaged together."
    )
    return frame


def _presets_title(frame: pd.DataFrame) -> str:
    presets = sorted(set(frame["preset"]))
    return (
        f", preset `{presets[0]}`"
        if len(presets) == 1
        else f", presets {', '.join(map('`{}`'.format, presets))}"
    )


def _rows(count: int) -> str:
    return f"{count} row" if count == 1 else f"{count} rows"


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
) -> str:
    """The whole markdown document for one suite (``frame`` as returned by :func:`load_suite`)."""
    methods = ordered_methods([*PAPER_METHODS, *frame["method"]])
    parts = [
        f"<!-- generated by `abil-bench leaderboard --suite {suite}`; do not edit -->",
        f"# Leaderboard: `{suite}`" + _presets_title(frame),
        f"Generated from `{source}`. " + " ".join(notes),
        "Success rate over evaluated episodes: mean ± sample std (n − 1) over seeds; one seed shows the mean alone;"
        f" {DASH} means no run. *(paper x)* is the ABIL paper's number (KDD 2025), *n/a* where its slides are"
        " unreadable. The paper's PDSketch baseline is not re-run here.",
        "## Summary",
        "Macro average over tasks of the per-task mean. The std is over seeds of the per-seed macro average, using"
        " the seeds that cover every task. Δ is ours minus the paper's, both averaged over the tasks both have.",
        _summary(frame, paper, methods),
        "## Main table (Basic and Gen)",
        *_main(frame, paper, methods),
        f"![Per-task success rate, Basic and Gen; diamonds are the paper's values]({figure})",
        "## Compositional generalisation",
        _compositional(frame, paper, methods),
        "## Data efficiency",
        *_data_efficiency(frame, methods, figure.replace("success_by_task", "data_efficiency")),
        *_other_splits(frame),
        "## Timing",
        _timing(frame, paper, methods),
        "## Coverage (seeds × episodes per seed, demonstrations per task)",
        _coverage(frame),
        "## Provenance",
        _provenance(frame),
    ]
    return "\n\n".join(parts) + "\n"


def _summary(frame: pd.DataFrame, paper: pd.DataFrame, methods: list[str]) -> str:
    main = paper.loc[paper["table"] == "main"]
    rows = []
    for method in methods:
        for split, label in MAIN_SPLITS:
            ours = frame.loc[(frame["split"] == split) & (frame["method"] == method)]
            means = ours.groupby("task")["success_rate"].mean()
            per_seed = (
                ours.pivot_table(index="seed", columns="task", values="success_rate").dropna().mean(axis=1)
            )
            ref = main.loc[(main["split"] == split) & (main["method"] == method)].set_index("task")
            ref = ref["success_mean"].dropna()
            both = means.index.intersection(ref.index)
            seeds = ours["seed"].nunique()
            rows.append(
                [
                    method,
                    label,
                    mean_std(means.mean(), per_seed.std(), len(per_seed)) if len(means) else DASH,
                    num(ref.mean()) if len(ref) else DASH,
                    signed((means[both] - ref[both]).mean()) if len(both) else DASH,
                    f"{len(means)} / {len(ref)} / {len(both)}",
                    f"{seeds}" + (f" ({len(per_seed)} cover all)" if len(per_seed) < seeds else ""),
                ]
            )
    headers = [
        "method",
        "setting",
        "ours",
        "paper",
        "Δ on shared tasks",
        "tasks: ours / paper / both",
        "seeds",
    ]
    return table(headers, rows)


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
    task = data_efficiency_task(frame)
    if task is None:
        return [f"No rows with split `{DATA_EFFICIENCY_SPLIT}`, so the figure `{figure_file}` is not drawn."]
    by = ["task", "eval_variant", "demos"]
    ours = cells(rows_of_split, by)
    shown = ordered_methods(rows_of_split["method"])
    keys = sorted({key[:3] for key in ours})
    rows = [[t, v, str(d), *(cell(ours.get((t, v, d, m)), None) for m in shown)] for t, v, d in keys]
    figure = f"![Success rate against demonstrations per task, `{task}`]({figure_file})"
    return [table(["task", "eval", "demos", *shown], rows), figure]


def _other_splits(frame: pd.DataFrame) -> list[str]:
    known = {*(s for s, _ in MAIN_SPLITS), "compositional", DATA_EFFICIENCY_SPLIT}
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
