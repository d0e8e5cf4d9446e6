"""Minari storage of episodes: atomic writes and checksummed manifests (verified reads: ``data.reading``).

Layout of one dataset under a dataset root (default :func:`default_root`; never a hub, never ``~/.minari``)::

    <root>/<namespace>/namespace_metadata.json                        Minari namespace record
    <root>/<namespace>/<name>-v<version>/
        data/main_data.hdf5, data/metadata.json                       the Minari dataset (hdf5, no JPEG)
        privileged.jsonl.gz                                           privileged labels (not for learners)
        manifest.json                                                 what was written, with file checksums

The Minari part holds exactly what learners may read: observations (the env's ``Dict`` space), actions,
rewards, flags, and ``infos`` with ``success`` and ``goal_fraction`` per state (``T + 1`` rows). Episode ``i``
carries its reset seed in Minari's episode metadata.

**Atomicity.** A dataset is built in ``<root>/.staging/<random>/`` (hidden, so Minari ignores it) and moved
into place with one ``rename``: a dataset directory either is complete or does not exist (a killed writer
leaves only a hidden staging folder, safe to delete). ``manifest.json`` records the size and SHA-256 of every
file; :func:`~minibehavior_abil.data.reading.verify_demos` rechecks them, so a truncated, edited or half-deleted dataset raises
:class:`CorruptDatasetError` instead of being used.

Minari 0.5.4 finds datasets through ``MINARI_DATASETS_PATH`` only; :func:`minari_root` sets it for the
duration of one call and restores it (so these functions are not thread-safe; use processes).
"""

from __future__ import annotations

import json
import os
import shutil
import uuid
import warnings
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Any

import gymnasium as gym
import minari
from minari.data_collector import EpisodeBuffer
from minari.dataset.minari_dataset import parse_dataset_id
from minari.namespace import NAMESPACE_METADATA_FILENAME, create_namespace

from minibehavior_abil.data.digest import describe_files
from minibehavior_abil.data.episode import Episode
from minibehavior_abil.data.privileged import write_privileged
from minibehavior_abil.spec.task import load_task
from minibehavior_abil.version import __version__

MANIFEST = "manifest.json"
PRIVILEGED = "privileged.jsonl.gz"
MANIFEST_FORMAT = 1
FILES = ("data/main_data.hdf5", "data/metadata.json", PRIVILEGED)
MANIFEST_KEYS = frozenset(
    {
        "format",
        "dataset_id",
        "task",
        "variant",
        "num_episodes",
        "total_steps",
        "episode_seeds",
        "metadata",
        "files",
    }
)
CACHE_ENV_VAR = "ABIL_BENCH_CACHE"


class CorruptDatasetError(RuntimeError):
    """A dataset directory exists but is incomplete, altered or not the dataset that was asked for."""


def default_root() -> Path:
    """``$ABIL_BENCH_CACHE/datasets``, else ``./.abil-cache/datasets``.

    The one cache root of the command line: ``abil-bench run`` and ``train`` (``--cache``), ``demos`` (``--out``)
    and ``render --demo`` all default to ``.abil-cache``, so a dataset ``demos`` wrote is found by its id.
    """
    return Path(os.environ.get(CACHE_ENV_VAR) or ".abil-cache") / "datasets"


def resolve_root(root: str | Path | None) -> Path:
    """``root`` as a path, or :func:`default_root` when it is ``None``."""
    return Path(root) if root is not None else default_root()


@contextmanager
def minari_root(root: str | Path | None) -> Iterator[Path]:
    """Point Minari at ``root`` (``MINARI_DATASETS_PATH``) inside the ``with`` block, then restore it."""
    path = resolve_root(root).resolve()
    previous = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(path)
    try:
        yield path
    finally:
        if previous is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = previous


def dataset_dir(dataset_id: str, root: str | Path | None = None) -> Path:
    """Where dataset ``dataset_id`` lives under ``root``."""
    parse_dataset_id(dataset_id)
    return resolve_root(root) / dataset_id


# ------------------------------------------------------------------------------------------------ writing
def _buffer(index: int, ep: Episode) -> EpisodeBuffer:
    success = ep.goal_fraction >= 1.0
    success[-1] = ep.success
    return EpisodeBuffer(
        id=index,
        seed=ep.seed,
        observations=dict(ep.observations),
        actions=ep.actions,
        rewards=ep.rewards,
        terminations=ep.terminations,
        truncations=ep.truncations,
        infos={"success": success, "goal_fraction": ep.goal_fraction},
    )


def _create_minari(
    episodes: Sequence[Episode], dataset_id: str, staging: Path, meta: Mapping[str, Any]
) -> None:
    """Build the Minari part of the dataset under the staging root ``staging``.

    The environment is ``meta["gym_id"]`` when given (another suite's id), else the Mini-BEHAVIOR task's.
    """
    gym_id = meta.get("gym_id") or load_task(episodes[0].task, episodes[0].variant).gym_id
    env = gym.make(gym_id)
    keys = set(env.observation_space.spaces)
    for i, ep in enumerate(episodes):
        if set(ep.observations) != keys:
            raise ValueError(
                f"episode {i} has observation keys {sorted(ep.observations)}, {gym_id} has {sorted(keys)}"
            )
    with minari_root(staging), warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r".*is set to None", category=UserWarning)
        minari.create_dataset_from_buffers(
            dataset_id,
            [_buffer(i, ep) for i, ep in enumerate(episodes)],
            env=env,
            eval_env=gym_id,
            algorithm_name=str(meta.get("algorithm_name", "unspecified")),
            author=str(meta.get("author", "minibehavior-abil")),
            code_permalink=meta.get("code_permalink"),
            description=str(meta.get("description", f"{len(episodes)} demonstrations of {gym_id}")),
            data_format="hdf5",
            jpeg_encoding=False,
        )
    env.close()


def _ensure_namespace(root: Path, dataset_id: str) -> None:
    namespace = parse_dataset_id(dataset_id)[0]
    if namespace is None or (root / namespace / NAMESPACE_METADATA_FILENAME).exists():
        return
    with minari_root(root), suppress(ValueError):  # ValueError: created meanwhile elsewhere
        create_namespace(namespace, description="minibehavior-abil demonstrations")


def write_demos(
    episodes: Sequence[Episode],
    dataset_id: str,
    root: str | Path | None = None,
    metadata: Mapping[str, Any] | None = None,
    *,
    overwrite: bool = False,
) -> Path:
    """Write ``episodes`` (one task and variant) as Minari dataset ``dataset_id`` under ``root``, atomically.

    Args:
        episodes: at least one episode, all of the same (task, variant).
        dataset_id: a Minari id (see :func:`dataset_id`).
        root: the dataset root (default :func:`default_root`).
        metadata: JSON-able facts kept in ``manifest.json``; ``algorithm_name``, ``author``, ``description``
            and ``code_permalink`` are also handed to Minari.
        overwrite: replace an existing dataset of that id (otherwise :class:`FileExistsError`).

    Returns:
        The dataset directory.
    """
    _check_one_setting(episodes)
    root_path = resolve_root(root)
    final = dataset_dir(dataset_id, root_path)
    if final.exists() and not overwrite:
        raise FileExistsError(f"dataset {dataset_id} already exists at {final}")
    meta = dict(metadata or {})
    staging = root_path / ".staging" / uuid.uuid4().hex
    try:
        _create_minari(episodes, dataset_id, staging, meta)
        built = staging / dataset_id
        write_privileged(built / PRIVILEGED, episodes)
        manifest = _manifest(episodes, dataset_id, meta, built)
        (built / MANIFEST).write_text(json.dumps(manifest, indent=1, sort_keys=True))
        _ensure_namespace(root_path, dataset_id)
        _publish(built, final, root_path)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return final


def _check_one_setting(episodes: Sequence[Episode]) -> None:
    """At least one episode, all of one (task, variant); else ``ValueError``."""
    if not episodes:
        raise ValueError("write_demos needs at least one episode")
    task, variant = episodes[0].task, episodes[0].variant
    if any((ep.task, ep.variant) != (task, variant) for ep in episodes):
        raise ValueError("all episodes of a dataset must share one (task, variant)")


def _publish(built: Path, final: Path, root: Path) -> None:
    """Move ``built`` to ``final`` with one rename, first moving an existing ``final`` aside."""
    final.parent.mkdir(parents=True, exist_ok=True)
    trash = None
    if final.exists():
        trash = root / ".trash" / uuid.uuid4().hex
        trash.parent.mkdir(parents=True, exist_ok=True)
        os.rename(final, trash)
    os.rename(built, final)
    if trash is not None:
        shutil.rmtree(trash, ignore_errors=True)


def _manifest(
    episodes: Sequence[Episode], dataset_id: str, meta: Mapping[str, Any], built: Path
) -> dict[str, Any]:
    """What ``manifest.json`` records of the dataset built in ``built``, file checksums included."""
    return {
        "format": MANIFEST_FORMAT,
        "dataset_id": dataset_id,
        "task": episodes[0].task,
        "variant": episodes[0].variant,
        "num_episodes": len(episodes),
        "total_steps": int(sum(len(ep) for ep in episodes)),
        "episode_seeds": [ep.seed for ep in episodes],
        "package_version": __version__,
        "minari_version": minari.__version__,
        "metadata": meta,
        "files": describe_files(built, FILES),
    }
