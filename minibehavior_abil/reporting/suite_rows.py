"""One suite's leaderboard rows as a DataFrame: its latest suite and task versions, with notes on the rest.

Also the order methods are shown in and the tasks the data-efficiency figure draws, which the markdown and the
figures share. Rows of different presets or learner configs are shown apart in every table, never averaged
together: the leaderboard keeps one file per preset (``<suite>.csv``, ``<suite>-<preset>.csv``); inside a
file, a method run with several learner configs (``--set``) shows once per config (:func:`label_configs`).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from minibehavior_abil.reporting.rows import (
    COLUMNS,
    DATA_EFFICIENCY_SPLIT,
    METHOD_ORDER,
    LeaderboardError,
    read_rows,
)

if TYPE_CHECKING:
    import pandas as pd


def label_configs(frame: pd.DataFrame, notes: list[str]) -> pd.DataFrame:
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


def presets_title(frame: pd.DataFrame) -> str:
    """``, preset `default``` (or the presets listed) for the document title."""
    presets = sorted(set(frame["preset"]))
    return (
        f", preset `{presets[0]}`"
        if len(presets) == 1
        else f", presets {', '.join(map('`{}`'.format, presets))}"
    )


def ordered_methods(methods: Iterable[str]) -> list[str]:
    """Methods in ``METHOD_ORDER``, then any others alphabetically (duplicates removed)."""
    unique = set(methods)
    return [m for m in METHOD_ORDER if m in unique] + sorted(unique - set(METHOD_ORDER))


def data_efficiency_tasks(frame: pd.DataFrame) -> list[str]:
    """The tasks drawn in ``data_efficiency.png`` (one panel each): those with data-efficiency rows, sorted."""
    return sorted(set(frame.loc[frame["split"] == DATA_EFFICIENCY_SPLIT, "task"]))


def load_suite_rows(csv_path: str | os.PathLike[str], suite: str) -> tuple[pd.DataFrame, list[str]]:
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
    return label_configs(frame, notes), notes


def _rows(count: int) -> str:
    return f"{count} row" if count == 1 else f"{count} rows"
