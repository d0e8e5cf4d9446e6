"""Rows of different presets or learner configs are shown apart in every table, never averaged together.

The leaderboard keeps one file per preset (``<suite>.csv``, ``<suite>-<preset>.csv``); inside a file, a method run
with several learner configs (``--set``) shows once per config.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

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
