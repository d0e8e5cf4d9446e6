"""How a Ray job's artefacts travel between the driver's cache and a node's scratch cache (no cluster needed:
the task body is an ordinary function)."""

from __future__ import annotations

import pytest

from minibehavior_abil.runner.cache import verified_file
from minibehavior_abil.runner.cluster import (
    collect_artefacts,
    driver_inputs,
    remote_job,
    store_artefacts,
)
from minibehavior_abil.runner.jobs import checkpoint_path, result_path
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs
from minibehavior_abil.runner.stages import run_job


def same_numbers(rows: list[dict], reference: list[dict], *extra: str) -> bool:
    """The same rows up to timings (a job is a pure function of its config), and the ``extra`` fields."""
    fields = (
        "split",
        "eval_variant",
        "config_hash",
        "episodes",
        "success_rate",
        "goal_fraction",
        "mean_steps",
        *extra,
    )
    return [[r[f] for f in fields] for r in rows] == [[r[f] for f in fields] for r in reference]


@pytest.fixture(autouse=True)
def keep_torch_threads():
    """``remote_job`` sets one torch thread, as in a worker; give this test process its own setting back."""
    import torch

    threads = torch.get_num_threads()
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="module")
def job_and_cache(tmp_path_factory):
    """A cheap job (bc on installing_a_printer, smoke budget) run once into a driver cache."""
    (job,) = plan_jobs(
        RunOptions(
            preset="smoke",
            tasks=("installing_a_printer",),
            methods=("bc",),
            seeds=(0,),
            overrides=(("bc", "max_epochs", 1),),
        )
    )
    cache = tmp_path_factory.mktemp("driver-cache")
    rows = run_job(job, cache)
    return job, cache, rows


def test_a_finished_job_is_complete_in_the_driver_cache(job_and_cache):
    job, cache, _ = job_and_cache
    inputs, complete = driver_inputs(job, cache)
    assert complete
    checkpoint = checkpoint_path(job, cache).relative_to(cache).as_posix()
    assert {checkpoint, checkpoint + ".sha256.json"} <= set(inputs)
    assert not any(name.startswith("datasets/") for name in inputs)


def test_a_node_given_the_checkpoint_evaluates_without_training(job_and_cache, tmp_path, monkeypatch):
    job, cache, rows = job_and_cache
    inputs, _ = driver_inputs(job, cache)
    missing = result_path(job, job.targets[0], cache).relative_to(cache).as_posix()
    del inputs[missing]  # as if the driver was interrupted before this evaluation

    from minibehavior_abil.learners import get_learner

    def no_training(*args, **kwargs):
        raise AssertionError("the node retrained although the driver sent the checkpoint")

    monkeypatch.setattr(type(get_learner(job.method)), "fit", no_training)
    remote_rows, artefacts = remote_job(job, inputs)
    assert set(artefacts) == {missing}  # only what the node made; the checkpoint is not sent back
    assert same_numbers(remote_rows, rows, "train_seconds")  # the training time recorded with the checkpoint


def test_a_fresh_node_returns_checkpoint_digest_and_results_but_no_demonstrations(job_and_cache, tmp_path):
    job, cache, rows = job_and_cache
    remote_rows, artefacts = remote_job(job, {})
    assert same_numbers(remote_rows, rows)
    checkpoint = checkpoint_path(job, cache).relative_to(cache).as_posix()
    assert {checkpoint, checkpoint + ".sha256.json"} <= set(artefacts)
    assert {result_path(job, t, cache).relative_to(cache).as_posix() for t in job.targets} <= set(artefacts)
    assert not any(name.startswith("datasets/") for name in artefacts)
    home = tmp_path / "home"
    store_artefacts(home, artefacts)
    assert verified_file(checkpoint_path(job, home))
    assert driver_inputs(job, home)[1]  # a rerun on the driver resumes from what came home


def test_store_writes_sidecars_last_and_stays_inside_the_cache(tmp_path, monkeypatch):
    order = []
    monkeypatch.setattr(
        "minibehavior_abil.runner.cluster.atomic_write_bytes", lambda path, data: order.append(path.name)
    )
    store_artefacts(
        tmp_path, {"checkpoints/a.pt.sha256.json": b"{}", "checkpoints/a.pt": b"x", "results/r.json": b"{}"}
    )
    assert order[-1] == "a.pt.sha256.json"
    with pytest.raises(ValueError, match="outside the cache"):
        store_artefacts(tmp_path, {"../escape.json": b"{}"})


def test_collect_skips_demonstrations_temporary_files_and_unchanged_inputs(tmp_path):
    for name, data in {
        "datasets/d/data.h5": b"d",
        "checkpoints/.a.pt.123.tmp": b"t",
        "checkpoints/a.pt": b"a",
        "results/r.json": b"r",
    }.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes(data)
    assert collect_artefacts(tmp_path) == {"checkpoints/a.pt": b"a", "results/r.json": b"r"}
    assert collect_artefacts(tmp_path, skip={"checkpoints/a.pt": b"a"}) == {"results/r.json": b"r"}
    assert collect_artefacts(tmp_path, skip={"checkpoints/a.pt": b"old"})["checkpoints/a.pt"] == b"a"
