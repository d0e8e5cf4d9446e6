"""Demonstration datasets: one local Minari dataset per (task, variant, count, seed, suite version).

A dataset's id is ``minibehavior/<task>-<variant>-n<count>-s<seed>-v<version>`` (:func:`dataset_id`), stored
under a dataset root: by default ``<cache>/datasets`` (:func:`default_root`: ``$ABIL_BENCH_CACHE/datasets``,
else ``./.abil-cache/datasets``, the command line's cache), or the ``root`` argument. Nothing is read from or written to a
hub or ``~/.minari``. The file layout, atomic publication and corruption checks are described in
:mod:`minibehavior_abil.data.storage`.

**Seeds.** Episode ``i`` of the dataset with seed ``s`` starts from ``reset(seed=s + i)`` (:func:`demo_seeds`),
so a dataset is a pure function of its id and the generator. Different dataset seeds may share episode seeds;
the suite chooses dataset seeds and evaluation seeds so that demonstration and evaluation seeds never overlap.

Typical use::

    episodes = get_or_create_demos("installing_a_printer", "base", 200, 0, 0, root, generate=expert_episode)
"""

from __future__ import annotations

import json
import logging
import re
from collections.abc import Callable, Mapping
from contextlib import suppress
from pathlib import Path
from typing import Any

import minari
import numpy as np
from minari.dataset.minari_dataset import parse_dataset_id

from minibehavior_abil.data.episode import Episode
from minibehavior_abil.data.reading import load_demos, read_dataset, verify_demos
from minibehavior_abil.data.storage import (
    MANIFEST,
    CorruptDatasetError,
    dataset_dir,
    default_root,
    minari_root,
    write_demos,
)

__all__ = [
    "CorruptDatasetError",
    "dataset_dir",
    "dataset_id",
    "default_root",
    "load_minari_dataset",
    "demo_seeds",
    "dataset_namespace",
    "get_or_create_demos",
    "load_demos",
    "load_episode_actions",
    "minari_root",
    "verify_demos",
    "write_demos",
]

NAMESPACE = "minibehavior"
_KEY_RE = re.compile(r"[a-z0-9_]+")
log = logging.getLogger(__name__)
_METADATA_KEYS = ("version", "source")  # request keys that the manifest keeps under "metadata"


def dataset_namespace(gym_id: str) -> str:
    """The Minari namespace of a task's demonstration sets: its gymnasium namespace, lower-cased, so that two
    suites' tasks of the same name never share a dataset.

    >>> dataset_namespace("MiniBehavior/MakingTea-v1"), dataset_namespace("AbilBabyAI/Unlock-v0")
    ('minibehavior', 'abilbabyai')
    """
    namespace, slash, _ = gym_id.partition("/")
    return namespace.lower() if slash else NAMESPACE


def dataset_id(task: str, variant: str, n: int, seed: int, version: int, namespace: str = NAMESPACE) -> str:
    """The Minari id of a demonstration set, ``<namespace>/<task>-<variant>-n<n>-s<seed>-v<version>``.

    >>> dataset_id("installing_a_printer", "base", 200, 0, 0)
    'minibehavior/installing_a_printer-base-n200-s0-v0'
    """
    for name, key in (("task", task), ("variant", variant), ("namespace", namespace)):
        if not _KEY_RE.fullmatch(key):
            raise ValueError(f"{name} {key!r} must be lower-case letters, digits and underscores")
    if n < 1 or seed < 0 or version < 0:
        raise ValueError(f"need n >= 1, seed >= 0, version >= 0; got n={n}, seed={seed}, version={version}")
    result = f"{namespace}/{task}-{variant}-n{n}-s{seed}-v{version}"
    parse_dataset_id(result)  # Minari's own grammar: (namespace/)name-v<version>
    return result


def demo_seeds(seed: int, n: int) -> list[int]:
    """The reset seeds of a dataset's episodes: ``seed, seed + 1, ..., seed + n - 1``."""
    return [seed + i for i in range(n)]


def get_or_create_demos(
    task: str,
    variant: str,
    n: int,
    seed: int,
    version: int,
    root: str | Path | None = None,
    generate: Callable[[int], Episode] | None = None,
    *,
    metadata: Mapping[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
    source: str | None = None,
    namespace: str = NAMESPACE,
) -> list[Episode]:
    """The ``n`` demonstrations of (task, variant) for ``seed``: from the cache, else generated and cached.

    Args:
        task, variant, n, seed, version: identify the dataset (:func:`dataset_id`); episode ``i`` has reset
            seed ``seed + i``.
        root: the dataset root (default :func:`default_root`).
        generate: ``generate(episode_seed) -> Episode``; called only when the dataset is missing or corrupt.
            ``None`` means load-only (:class:`FileNotFoundError` when missing).
        metadata: extra JSON-able facts for the manifest (e.g. the expert's name as ``algorithm_name``).
        progress: ``progress(done, n)`` after each generated episode.
        source: a digest of what makes the episodes (the simulator's and expert's code, the task's files),
            stored in the manifest. A cached dataset made from another source is stale and is regenerated (or,
            load-only, refused): the id alone does not change when the expert does. ``None`` accepts any.
        namespace: the id's namespace (:func:`dataset_namespace` of the task's gymnasium id).
    """
    did = dataset_id(task, variant, n, seed, version, namespace)
    request = {"task": task, "variant": variant, "episode_seeds": demo_seeds(seed, n), "version": version}
    if source is not None:
        request["source"] = source
    cached = _reusable(did, root, request, regenerable=generate is not None)
    if cached is not None:
        return cached
    if generate is None:
        where = root if root is not None else default_root()
        raise FileNotFoundError(f"no dataset {did} under {where} and no generator given")
    episodes = _generated(generate, task, variant, request["episode_seeds"], progress)
    with suppress(CorruptDatasetError):
        if _cached(did, root, request) is not None:  # another process published it meanwhile
            return episodes
    meta = {**(metadata or {}), "task": task, "variant": variant, "n": n, "seed": seed, "version": version}
    if source is not None:
        meta["source"] = source
    meta["seed_scheme"] = "episode i uses reset seed `seed + i`"
    write_demos(episodes, did, root, meta, overwrite=True)
    return episodes


def _reusable(
    did: str, root: str | Path | None, request: Mapping[str, Any], *, regenerable: bool
) -> list[Episode] | None:
    """The cached episodes of ``did``, ``None`` if absent or (when ``regenerable``) damaged."""
    try:
        return _cached(did, root, request)
    except CorruptDatasetError as error:
        if not regenerable:
            raise
        # the error says why (damaged files, or a stale manifest: other code, task files or seeds)
        log.warning("regenerating demonstrations: %s", error)
        return None


def _generated(
    generate: Callable[[int], Episode],
    task: str,
    variant: str,
    seeds: list[int],
    progress: Callable[[int, int], None] | None,
) -> list[Episode]:
    """One generated episode per reset seed, each checked to be of (task, variant) and that seed."""
    episodes = []
    for i, episode_seed in enumerate(seeds):
        ep = generate(episode_seed)
        if (ep.task, ep.variant, ep.seed) != (task, variant, episode_seed):
            raise ValueError(f"generate({episode_seed}) returned {ep.task}/{ep.variant} seed {ep.seed}")
        episodes.append(ep)
        if progress is not None:
            progress(i + 1, len(seeds))
    return episodes


def _cached(did: str, root: str | Path | None, request: Mapping[str, Any]) -> list[Episode] | None:
    """The verified episodes of ``did``, ``None`` if absent; :class:`CorruptDatasetError` if damaged."""
    if not dataset_dir(did, root).exists():
        return None
    manifest = verify_demos(did, root)
    found = {
        key: manifest["metadata"].get(key) if key in _METADATA_KEYS else manifest[key] for key in request
    }
    differing = [key for key in request if found[key] != request[key]]
    if differing:
        stale = " (made by other code or task files)" if differing == ["source"] else ""
        raise CorruptDatasetError(
            f"{did}: the manifest describes another dataset: {', '.join(differing)} differ{stale}"
        )
    return read_dataset(did, root, manifest)


def _resolve(path_or_id: str | Path, root: str | Path | None) -> Path:
    path = Path(path_or_id)
    if path.exists():
        if path.name == "main_data.hdf5":
            path = path.parent
        return path.parent if path.name == "data" else path
    return dataset_dir(str(path_or_id), root)


def load_minari_dataset(path_or_id: str | Path, root: str | Path | None = None) -> minari.MinariDataset:
    """The :class:`minari.MinariDataset` of a dataset directory or id (looked up under ``root``), read locally.

    >>> # load_minari_dataset("minibehavior/installing_a_printer-base-n100-s0-v0").total_episodes  -> 100
    """
    return minari.MinariDataset(_resolve(path_or_id, root) / "data")


def load_episode_actions(
    path_or_id: str | Path, index: int, root: str | Path | None = None
) -> tuple[str, str, int, np.ndarray]:
    """``(task, variant, seed, actions)`` of episode ``index`` of a dataset (for replaying it, e.g. as a GIF).

    ``path_or_id`` is a dataset directory (or its ``data/`` folder or ``main_data.hdf5``) or a dataset id
    looked up under ``root``. Replaying ``actions`` after ``reset(seed=seed)`` reproduces the episode.
    """
    directory = _resolve(path_or_id, root)
    dataset = minari.MinariDataset(directory / "data")
    if not -dataset.total_episodes <= index < dataset.total_episodes:
        raise IndexError(f"episode {index} out of range: {directory} has {dataset.total_episodes} episodes")
    record = dataset[index]
    position = int(dataset.episode_indices[index])
    seed = int(next(iter(dataset.storage.get_episode_metadata([position])))["seed"])
    manifest_path = directory / MANIFEST
    if manifest_path.exists():
        manifest = json.loads(manifest_path.read_text())
        task, variant = manifest["task"], manifest["variant"]
    else:  # a Minari dataset written elsewhere: the env spec names the task
        kwargs = dataset.spec.env_spec.kwargs
        task, variant = kwargs["task"], kwargs.get("variant", "base")
    return task, variant, seed, np.asarray(record.actions, dtype=np.int64)
