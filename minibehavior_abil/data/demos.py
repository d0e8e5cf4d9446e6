"""Demonstration datasets: one local Minari dataset per (task, variant, count, seed, suite version).

A dataset's id is ``minibehavior/<task>-<variant>-n<count>-s<seed>-v<version>`` (:func:`dataset_id`), stored
under a dataset root: by default ``<cache>/datasets`` (:func:`default_root`: ``$ABIL_BENCH_CACHE/datasets``,
else ``./.abil-cache/datasets``, the command line's cache), or the ``root`` argument. Nothing is read from or
written to a hub or ``~/.minari``.

**Seeds.** Episode ``i`` of the dataset with seed ``s`` starts from ``reset(seed=s + i)`` (:func:`demo_seeds`),
so a dataset is a pure function of its id and the generator. Different dataset seeds may share episode seeds;
the suite chooses dataset seeds and evaluation seeds so that demonstration and evaluation seeds never overlap.

Layout of one dataset under a dataset root::

    <root>/<namespace>/namespace_metadata.json                        Minari namespace record
    <root>/<namespace>/<name>-v<version>/
        data/main_data.hdf5, data/metadata.json                       the Minari dataset (hdf5, no JPEG)
        privileged.jsonl.gz                                           privileged labels (not for learners)
        manifest.json                                                 what was written, with file checksums

The Minari part holds exactly what learners may read: observations (the env's ``Dict`` space), actions,
rewards, flags, and ``infos`` with ``success`` and ``goal_fraction`` per state (``T + 1`` rows). Episode ``i``
carries its reset seed in Minari's episode metadata.

The privileged-label side file holds gzip-compressed JSON lines, one per episode:
``{"episode": i, "seed": s, "labels": {name: column}}`` where an array column is
``{"dtype": "int64", "data": [...]}`` and a list column is ``{"list": [...]}``. It is byte-for-byte
deterministic (sorted keys, gzip header without a timestamp), so equal labels give equal files; the fact strings
repeat a lot from one state to the next and gzip takes care of that (a few hundred bytes per episode for small
tasks).

**Atomicity.** A dataset is built in ``<root>/.staging/<random>/`` (hidden, so Minari ignores it) and moved
into place with one ``rename``: a dataset directory either is complete or does not exist (a killed writer
leaves only a hidden staging folder, safe to delete). ``manifest.json`` records the size and SHA-256 of every
file (:func:`describe_files`); :func:`verify_demos` rechecks them before any read, so a truncated, edited or
half-deleted dataset raises :class:`CorruptDatasetError` instead of being used.

Minari 0.5.4 finds datasets through ``MINARI_DATASETS_PATH`` only; :func:`minari_root` sets it for the
duration of one call and restores it (so these functions are not thread-safe; use processes).

Typical use::

    episodes = get_or_create_demos("installing_a_printer", "base", 200, 0, 0, root, generate=expert_episode)
"""

from __future__ import annotations

import gzip
import json
import logging
import os
import re
import shutil
import uuid
import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Any

import gymnasium as gym
import minari
import numpy as np
from minari.data_collector import EpisodeBuffer
from minari.dataset.minari_dataset import parse_dataset_id
from minari.namespace import NAMESPACE_METADATA_FILENAME, create_namespace

from minibehavior_abil._version import __version__
from minibehavior_abil.data.episode import OBSERVATION_KEYS, Episode, Labels
from minibehavior_abil.files import sha256_file
from minibehavior_abil.spec.task import load_task

__all__ = [
    "CorruptDatasetError",
    "dataset_dir",
    "dataset_id",
    "dataset_namespace",
    "default_root",
    "demo_seeds",
    "get_or_create_demos",
    "load_demos",
    "load_episode_actions",
    "load_minari_dataset",
    "minari_root",
    "verify_demos",
    "write_demos",
]


def describe_files(directory: str | Path, names: Iterable[str]) -> dict[str, dict[str, int | str] | None]:
    """``{name: {"bytes": size, "sha256": digest}}`` for files relative to ``directory``; ``None`` if missing."""
    base = Path(directory)
    out: dict[str, dict[str, int | str] | None] = {}
    for name in names:
        path = base / name
        out[name] = {"bytes": path.stat().st_size, "sha256": sha256_file(path)} if path.is_file() else None
    return out


def encode_labels(labels: Labels) -> dict[str, Any]:
    """Labels -> a JSON-able dict (arrays keep their dtype)."""
    out: dict[str, Any] = {}
    for key, value in labels.items():
        if isinstance(value, np.ndarray):
            if value.dtype.kind not in "biuf":
                raise TypeError(f"label {key!r}: only bool/int/float arrays can be stored, got {value.dtype}")
            out[key] = {"dtype": value.dtype.str, "shape": list(value.shape), "data": value.ravel().tolist()}
        else:
            out[key] = {"list": value}
    return out


def decode_labels(encoded: dict[str, Any]) -> Labels:
    """Inverse of :func:`encode_labels`."""
    out: Labels = {}
    for key, value in encoded.items():
        if "list" in value:
            out[key] = value["list"]
        else:
            out[key] = np.array(value["data"], dtype=np.dtype(value["dtype"])).reshape(value["shape"])
    return out


def write_privileged(path: str | Path, episodes: Sequence[Episode]) -> None:
    """Write the privileged labels of ``episodes`` (in order) to ``path`` (``*.jsonl.gz``)."""
    with open(path, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", compresslevel=6, mtime=0) as handle:
        for i, ep in enumerate(episodes):
            line = {"episode": i, "seed": ep.seed, "labels": encode_labels(ep.privileged)}
            handle.write(json.dumps(line, sort_keys=True, separators=(",", ":")).encode("utf-8") + b"\n")


def read_privileged(path: str | Path) -> list[tuple[int, Labels]]:
    """``[(seed, labels), ...]`` in episode order, from a file written by :func:`write_privileged`.

    Raises:
        ValueError: if the lines are not numbered 0, 1, 2, ... (a truncated or shuffled file).
    """
    rows: list[tuple[int, Labels]] = []
    with gzip.open(path, "rt", encoding="utf-8") as handle:
        for i, text in enumerate(handle):
            line = json.loads(text)
            if line.get("episode") != i:
                raise ValueError(f"{path}: line {i} holds episode {line.get('episode')!r}")
            rows.append((int(line["seed"]), decode_labels(line["labels"])))
    return rows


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
    space = env.observation_space
    assert isinstance(space, gym.spaces.Dict), f"{gym_id} observes a {type(space).__name__}, not a Dict"
    keys = set(space.spaces)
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
    seeds = demo_seeds(seed, n)
    request: dict[str, Any] = {"task": task, "variant": variant, "episode_seeds": seeds, "version": version}
    if source is not None:
        request["source"] = source
    cached = _reusable(did, root, request, regenerable=generate is not None)
    if cached is not None:
        return cached
    if generate is None:
        where = root if root is not None else default_root()
        raise FileNotFoundError(f"no dataset {did} under {where} and no generator given")
    episodes = _generated(generate, task, variant, seeds, progress)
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
