"""Episodes, rollouts and demonstration datasets (Minari round trips, caching, corruption, determinism)."""

from __future__ import annotations

import json
import logging
import os
from pathlib import Path

import gymnasium as gym
import minari
import numpy as np
import pytest
from minari.dataset.minari_dataset import parse_dataset_id
from random_actor import random_actor

import minibehavior_abil  # noqa: F401  (registers the MiniBehavior/* ids)
from minibehavior_abil.data.demos import (
    CorruptDatasetError,
    dataset_dir,
    dataset_id,
    dataset_namespace,
    demo_seeds,
    get_or_create_demos,
    load_demos,
    load_episode_actions,
    minari_root,
    read_privileged,
    verify_demos,
    write_demos,
)
from minibehavior_abil.data.episode import (
    OBSERVATION_KEYS,
    Episode,
    concat_steps,
    stack_episodes,
    str_to_fact,
)
from minibehavior_abil.data.rollout import record_episode
from minibehavior_abil.domains import suite_domain
from minibehavior_abil.spec.suite import load_suite, suite_names

# (gym id, task key, variant key)
CASES = [
    ("MiniBehavior/InstallingAPrinter-v0", "installing_a_printer", "base"),
    ("MiniBehavior/OpeningPackages-N1-v0", "opening_packages", "n1"),
    ("MiniBehavior/SortingBooks-Gen-v1", "sorting_books", "gen"),
]


def labels(env: gym.Env) -> dict:
    """Stand-in for the expert's labels: an int node, a string operator and a tuple of arguments."""
    world = env.unwrapped.world
    return {
        "fsm_node": env.unwrapped.step_count % 3,
        "operator": "navigate" if world.carrying is None else "place",
        "operator_args": tuple(obj.name for obj in world.objects[:2]),
    }


def generator(gid: str, calls: list[int] | None = None):
    """``generate(seed) -> Episode`` with a seeded random actor; appends each seed to ``calls``."""
    env = gym.make(gid)

    def generate(seed: int) -> Episode:
        if calls is not None:
            calls.append(seed)
        return record_episode(env, random_actor(seed), seed, label_fn=labels)

    return generate


@pytest.fixture(autouse=True)
def _no_home_minari(tmp_path, monkeypatch):
    """Nothing may land in ``~/.minari``; a MINARI_DATASETS_PATH set by the user must survive."""
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "elsewhere"))
    yield
    assert not (tmp_path / "home" / ".minari").exists()
    assert os.environ["MINARI_DATASETS_PATH"] == str(tmp_path / "elsewhere")
    assert not (tmp_path / "elsewhere").exists() or not any((tmp_path / "elsewhere").iterdir())


@pytest.mark.parametrize(("gid", "task", "variant"), CASES)
def test_write_load_round_trip_is_exact(tmp_path, gid, task, variant):
    episodes = [generator(gid)(seed) for seed in (5, 6, 7)]
    did = dataset_id(task, variant, 3, 5, 0)
    path = write_demos(episodes, did, tmp_path, {"version": 0})
    assert path == tmp_path / "minibehavior" / f"{task}-{variant}-n3-s5-v0"
    assert {p.name for p in path.iterdir()} == {"data", "manifest.json", "privileged.jsonl.gz"}
    loaded = load_demos(did, tmp_path)
    assert loaded == episodes
    for ep, back in zip(episodes, loaded, strict=True):
        assert list(back.observations) == list(OBSERVATION_KEYS)
        for key, value in ep.observations.items():  # no JPEG or dtype change: bytes identical
            assert back.observations[key].dtype == value.dtype
            assert back.observations[key].tobytes() == value.tobytes()
        assert back.privileged["facts"] == ep.privileged["facts"]
        assert back.privileged["operator_args"][0] == list(ep.privileged["operator_args"][0])
        assert back.privileged["fsm_node"].dtype == np.int64
        assert back.goal_fraction.dtype == np.float32 and back.rewards.dtype == np.float32


def test_episode_record_contents():
    env = gym.make("MiniBehavior/InstallingAPrinter-v0")
    ep = record_episode(env, random_actor(1), 11, label_fn=labels)
    steps = len(ep)
    assert steps == env.unwrapped.max_steps and ep.truncations[-1] and not ep.success
    assert ep.observations["objects"].shape == (steps + 1, 2, 15)
    assert ep.observations["objects"].dtype == np.int16
    assert ep.observations["mask"].shape == (steps + 1, 2)
    assert ep.observations["agent"].shape == (steps + 1, 3)
    assert ep.observations["carrying"].shape == (steps + 1, 1)
    assert ep.actions.dtype == np.int64 and ep.goal_fraction.shape == (steps + 1,)
    first = ep.privileged["facts"][0]
    assert first == sorted(first) and "(onfloor printer_0)" in first
    obs, info = env.reset(seed=11)
    assert {str_to_fact(f) for f in first} == set(info["facts"])
    assert np.array_equal(obs["objects"], ep.observations["objects"][0])
    assert "T=30" in repr(ep) and "(31, 2, 15) int16" in repr(ep)
    batch = stack_episodes([ep, record_episode(gym.make(CASES[1][0]), random_actor(2), 3)])
    assert batch.observations["objects"].shape[:2] == (2, max(batch.lengths) + 1)
    assert batch.step_mask.sum() == batch.lengths.sum()
    flat_obs, flat_actions = concat_steps([ep, ep])
    assert flat_obs["objects"].shape[0] == flat_actions.shape[0] == 2 * steps
    with pytest.raises(ValueError, match="T \\+ 1"):
        Episode(**{**vars(ep), "goal_fraction": ep.goal_fraction[:-1]})


def test_minari_api_reads_the_dataset(tmp_path):
    gid, task, variant = CASES[1]
    episodes = [generator(gid)(seed) for seed in (0, 1)]
    did = dataset_id(task, variant, 2, 0, 0)
    write_demos(episodes, did, tmp_path)
    with minari_root(tmp_path):
        assert did in minari.list_local_datasets()
        dataset = minari.load_dataset(did)
        assert dataset.total_episodes == 2 and dataset.storage.metadata["jpeg_encoding"] is False
        assert dataset.spec.env_spec.id == gid
        for ep, record in zip(episodes, dataset.iterate_episodes(), strict=True):
            assert set(record.observations) == set(OBSERVATION_KEYS)
            assert record.observations["objects"].shape == ep.observations["objects"].shape
            assert np.array_equal(record.actions, ep.actions)
            assert np.array_equal(record.infos["goal_fraction"], ep.goal_fraction)
            assert "facts" not in record.infos  # privileged labels stay outside the Minari data
    direct = minari.MinariDataset(dataset_dir(did, tmp_path) / "data")  # no env var needed either
    assert np.array_equal(direct[1].observations["mask"], episodes[1].observations["mask"])


def test_get_or_create_reuses_the_cache(tmp_path):
    gid, task, variant = CASES[0]
    calls: list[int] = []
    first = get_or_create_demos(task, variant, 3, 100, 0, tmp_path, generator(gid, calls))
    assert calls == demo_seeds(100, 3) == [100, 101, 102]
    assert [ep.seed for ep in first] == calls
    second = get_or_create_demos(task, variant, 3, 100, 0, tmp_path, generator(gid, calls))
    assert calls == [100, 101, 102]  # not called again
    assert second == first
    assert get_or_create_demos(task, variant, 3, 100, 0, tmp_path) == first  # load-only mode
    with pytest.raises(FileNotFoundError):
        get_or_create_demos(task, variant, 4, 100, 0, tmp_path)
    assert not any((tmp_path / ".staging").iterdir())


@pytest.mark.parametrize(
    "damage",
    [
        "delete_labels",
        "delete_manifest",
        "flip_hdf5_byte",
        "truncate_hdf5",
        "edit_metadata",
        "manifest_seeds",
        "manifest_count",
    ],
)
def test_corrupt_cache_is_regenerated(tmp_path, damage):
    gid, task, variant = CASES[0]
    calls: list[int] = []
    original = get_or_create_demos(task, variant, 2, 0, 0, tmp_path, generator(gid, calls))
    did = dataset_id(task, variant, 2, 0, 0)
    path = dataset_dir(did, tmp_path)
    hdf5 = path / "data" / "main_data.hdf5"
    if damage == "delete_labels":
        (path / "privileged.jsonl.gz").unlink()
    elif damage == "delete_manifest":
        (path / "manifest.json").unlink()
    elif damage == "flip_hdf5_byte":
        data = bytearray(hdf5.read_bytes())
        data[len(data) // 2] ^= 0xFF
        hdf5.write_bytes(bytes(data))
    elif damage == "truncate_hdf5":
        hdf5.write_bytes(hdf5.read_bytes()[:1000])
    elif damage == "edit_metadata":
        meta = json.loads((path / "data" / "metadata.json").read_text())
        meta["jpeg_encoding"] = True
        (path / "data" / "metadata.json").write_text(json.dumps(meta))
    else:  # a manifest whose file checksums still hold but which describes another dataset
        manifest = json.loads((path / "manifest.json").read_text())
        if damage == "manifest_seeds":
            manifest["episode_seeds"] = [7, 8]
        else:
            manifest["num_episodes"] = 3
        (path / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(CorruptDatasetError):
        load_demos(did, tmp_path)
    with pytest.raises(CorruptDatasetError):
        get_or_create_demos(task, variant, 2, 0, 0, tmp_path)  # never silently used
    again = get_or_create_demos(task, variant, 2, 0, 0, tmp_path, generator(gid, calls))
    assert calls == [0, 1, 0, 1]
    assert again == original and load_demos(did, tmp_path) == original
    verify_demos(did, tmp_path)
    assert not any((tmp_path / ".trash").iterdir())


def test_interrupted_write_leaves_no_dataset(tmp_path):
    gid, task, variant = CASES[0]
    import minibehavior_abil.data.demos as storage

    def crash(*args, **kwargs):
        raise KeyboardInterrupt

    did = dataset_id(task, variant, 2, 0, 0)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(storage, "write_privileged", crash)  # dies after the Minari part was written
        with pytest.raises(KeyboardInterrupt):
            get_or_create_demos(task, variant, 2, 0, 0, tmp_path, generator(gid))
    assert not dataset_dir(did, tmp_path).exists()
    assert not any((tmp_path / ".staging").iterdir())
    assert len(get_or_create_demos(task, variant, 2, 0, 0, tmp_path, generator(gid))) == 2


def test_same_seed_gives_identical_bytes(tmp_path):
    gid, task, variant = CASES[1]
    a = get_or_create_demos(task, variant, 3, 0, 0, tmp_path / "a", generator(gid))
    b = get_or_create_demos(task, variant, 3, 0, 0, tmp_path / "b", generator(gid))
    assert [ep.actions.tobytes() for ep in a] == [ep.actions.tobytes() for ep in b]
    assert a == b
    did = dataset_id(task, variant, 3, 0, 0)
    labels_a = (dataset_dir(did, tmp_path / "a") / "privileged.jsonl.gz").read_bytes()
    assert labels_a == (dataset_dir(did, tmp_path / "b") / "privileged.jsonl.gz").read_bytes()
    seeds = [seed for seed, _ in read_privileged(dataset_dir(did, tmp_path / "a") / "privileged.jsonl.gz")]
    assert seeds == [0, 1, 2]


def test_load_episode_actions_replays_the_demo(tmp_path):
    gid, task, variant = CASES[1]
    episodes = get_or_create_demos(task, variant, 3, 40, 0, tmp_path, generator(gid))
    did = dataset_id(task, variant, 3, 40, 0)
    for where in (did, dataset_dir(did, tmp_path), dataset_dir(did, tmp_path) / "data" / "main_data.hdf5"):
        got_task, got_variant, seed, actions = load_episode_actions(where, 2, root=tmp_path)
        assert (got_task, got_variant, seed) == (task, variant, 42)
        assert np.array_equal(actions, episodes[2].actions)
    env = gym.make(gid)
    obs, _ = env.reset(seed=seed)
    for t, action in enumerate(actions):
        assert np.array_equal(obs["objects"], episodes[2].observations["objects"][t])
        obs, *_ = env.step(int(action))
    with pytest.raises(IndexError):
        load_episode_actions(did, 3, root=tmp_path)


def test_dataset_ids_follow_minari_grammar(tmp_path):
    did = dataset_id("installing_a_printer", "base", 200, 0, 0)
    assert did == "minibehavior/installing_a_printer-base-n200-s0-v0"
    assert parse_dataset_id(did) == ("minibehavior", "installing_a_printer-base-n200-s0", 0)
    assert parse_dataset_id(dataset_id("opening_packages", "n3", 5, 1000, 2))[2] == 2
    for bad in (("Installing", "base", 1, 0, 0), ("a b", "base", 1, 0, 0), ("x", "base", 0, 0, 0)):
        with pytest.raises(ValueError):
            dataset_id(*bad)
    assert (
        dataset_dir(did, tmp_path) == Path(tmp_path) / "minibehavior" / "installing_a_printer-base-n200-s0-v0"
    )


def test_demonstrations_from_another_source_are_regenerated(tmp_path, caplog):
    """The id does not change when the expert's code does; the manifest's source digest catches it, and the
    warning says the set is stale, not damaged."""
    gid, task, variant = CASES[0]
    calls: list[int] = []
    made = get_or_create_demos(task, variant, 2, 0, 0, tmp_path, generator(gid, calls), source="code-a")
    assert get_or_create_demos(task, variant, 2, 0, 0, tmp_path, source="code-a") == made
    assert get_or_create_demos(task, variant, 2, 0, 0, tmp_path) == made  # no source asked: any is fine
    with pytest.raises(CorruptDatasetError, match="source differ"):
        get_or_create_demos(task, variant, 2, 0, 0, tmp_path, source="code-b")  # load-only: refused
    with caplog.at_level(logging.WARNING):
        get_or_create_demos(task, variant, 2, 0, 0, tmp_path, generator(gid, calls), source="code-b")
    assert "made by other code or task files" in caplog.text
    assert "corrupt" not in caplog.text
    assert calls == [0, 1, 0, 1]
    manifest = json.loads(
        (dataset_dir(dataset_id(task, variant, 2, 0, 0), tmp_path) / "manifest.json").read_text()
    )
    assert manifest["metadata"]["source"] == "code-b"


def test_each_suite_environment_has_its_own_dataset_namespace() -> None:
    """Two suites on different environments never share a dataset id, even for tasks of the same name."""
    namespaces: dict[str, set[str]] = {}
    for name in suite_names():
        suite = load_suite(name)
        module = suite_domain(suite).tasks
        found = {dataset_namespace(module.load_task(key, "base").gym_id) for key in suite.tasks}
        namespaces.setdefault(suite.domain, set()).update(found)
    assert all(len(found) == 1 for found in namespaces.values()), namespaces
    flat = [next(iter(found)) for found in namespaces.values()]
    assert len(set(flat)) == len(flat), namespaces
    assert namespaces["minibehavior"] == {"minibehavior"}  # the ids the README shows
