"""Verified reads of a stored dataset: check its files against the manifest, then load its episodes.

The layout and the manifest are described in :mod:`minibehavior_abil.data.storage`, which writes them.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import minari
import numpy as np

from minibehavior_abil.data.digest import describe_files
from minibehavior_abil.data.episode import OBSERVATION_KEYS, Episode
from minibehavior_abil.data.privileged import read_privileged
from minibehavior_abil.data.storage import (
    FILES,
    MANIFEST,
    MANIFEST_FORMAT,
    MANIFEST_KEYS,
    PRIVILEGED,
    CorruptDatasetError,
    dataset_dir,
    minari_root,
    resolve_root,
)


def verify_demos(dataset_id: str, root: str | Path | None = None) -> dict[str, Any]:
    """Check a dataset's files against its manifest and Minari metadata; return the manifest.

    Raises:
        FileNotFoundError: no dataset directory.
        CorruptDatasetError: anything missing, altered or inconsistent.
    """
    directory = dataset_dir(dataset_id, root)
    if not directory.is_dir():
        raise FileNotFoundError(f"no dataset {dataset_id} under {resolve_root(root)}")
    try:
        manifest = json.loads((directory / MANIFEST).read_text())
        info = json.loads((directory / "data" / "metadata.json").read_text())
    except (OSError, ValueError) as error:
        raise CorruptDatasetError(f"{directory}: unreadable manifest or metadata ({error})") from error
    missing = MANIFEST_KEYS - manifest.keys() if isinstance(manifest, dict) else MANIFEST_KEYS
    if missing or not isinstance(manifest["metadata"], dict):
        raise CorruptDatasetError(f"{directory}: malformed manifest (missing {sorted(missing)})")
    problems = []
    if manifest.get("format") != MANIFEST_FORMAT or manifest.get("dataset_id") != dataset_id:
        problems.append("manifest format or id")
    if describe_files(directory, FILES) != manifest.get("files"):
        problems.append("file sizes or checksums differ from the manifest")
    expected = {
        "dataset_id": dataset_id,
        "total_episodes": manifest.get("num_episodes"),
        "total_steps": manifest.get("total_steps"),
        "jpeg_encoding": False,
    }
    if any(info.get(k) != v for k, v in expected.items()):
        problems.append("Minari metadata does not match the manifest")
    if len(manifest.get("episode_seeds", [])) != manifest.get("num_episodes"):
        problems.append("episode count")
    if problems:
        raise CorruptDatasetError(f"{directory}: " + "; ".join(problems))
    return manifest


def _ordered(observations: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Minari returns keys alphabetically; put the contract's keys first, in the contract's order."""
    rest = sorted(k for k in observations if k not in OBSERVATION_KEYS)
    return {k: observations[k] for k in (*OBSERVATION_KEYS, *rest) if k in observations}


def read_dataset(dataset_id: str, root: str | Path | None, manifest: Mapping[str, Any]) -> list[Episode]:
    """Read a dataset already checked by :func:`verify_demos` (whose ``manifest`` is passed in)."""
    directory = dataset_dir(dataset_id, root)
    try:
        with minari_root(root):
            dataset = minari.load_dataset(dataset_id)
        records = list(dataset.iterate_episodes())
        seeds = [int(m["seed"]) for m in dataset.storage.get_episode_metadata(range(dataset.total_episodes))]
        labels = read_privileged(directory / PRIVILEGED)
        if not (seeds == [s for s, _ in labels] == list(manifest["episode_seeds"])):
            raise ValueError("episode seeds differ between Minari, labels and manifest")
        return [
            Episode(
                task=manifest["task"],
                variant=manifest["variant"],
                seed=seed,
                observations=_ordered(record.observations),
                actions=record.actions,
                rewards=record.rewards,
                terminations=record.terminations,
                truncations=record.truncations,
                success=bool(record.infos["success"][-1]),
                goal_fraction=record.infos["goal_fraction"],
                privileged=privileged,
            )
            for record, seed, (_, privileged) in zip(records, seeds, labels, strict=True)
        ]
    except (OSError, KeyError, TypeError, ValueError) as error:
        raise CorruptDatasetError(f"{directory}: cannot read ({error})") from error


def load_demos(dataset_id: str, root: str | Path | None = None) -> list[Episode]:
    """Load (and verify) dataset ``dataset_id`` from ``root`` as :class:`Episode` records, labels attached."""
    return read_dataset(dataset_id, root, verify_demos(dataset_id, root))
