"""Running one job: its demonstrations, training and evaluations, each cached, and the rows they give.

Demonstrations, checkpoints and evaluation results are cached under content hashes, so a killed run resumes
where it stopped and a repeated run recomputes nothing.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from minibehavior_abil import __version__
from minibehavior_abil.runner.cache import config_hash, read_record, seal_file, sealed_metadata, write_record
from minibehavior_abil.runner.configs import make_config
from minibehavior_abil.runner.jobs import EvalTarget, Job, checkpoint_path, result_path, running_marker
from minibehavior_abil.runner.keys import code_hash, demos_source

Report = Callable[[str, float], None]
"""``report(stage, fraction)``: progress of the running job (stage text, 0..1)."""


def resolve(path: str) -> Any:
    """The object an import path ``package.module:name`` names."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


def _dataset(job: Job) -> tuple[Any, dict[str, Any]]:
    """The spec ``job`` trains on and what identifies its demonstration set: the arguments of
    :func:`~minibehavior_abil.data.demos.dataset_id` (and of ``get_or_create_demos``)."""
    from minibehavior_abil.data.demos import dataset_namespace

    spec = job.spec(job.train_variant)
    identity = {
        "task": job.task,
        "variant": job.train_variant,
        "n": job.demos,
        "seed": job.demo_seed,
        "version": spec.version,
        "namespace": dataset_namespace(spec.gym_id),
    }
    return spec, identity


def _demonstrations(job: Job, cache: Path, report: Report) -> list:
    from minibehavior_abil.data.demos import get_or_create_demos

    spec, identity = _dataset(job)
    expert_episode = resolve(job.environment.expert)
    made = [0]

    def generate(seed: int):
        made[0] += 1
        report("demonstrations", made[0] / job.demos)
        return expert_episode(spec, seed)

    return get_or_create_demos(
        **identity,
        root=cache / "datasets",
        generate=generate,
        metadata={"gym_id": spec.gym_id},
        source=demos_source(job.task, job.environment.tasks),
    )


def demonstrations_id(job: Job) -> str:
    """The dataset id of the demonstrations ``job`` trains on (two jobs with one id share the set)."""
    from minibehavior_abil.data.demos import dataset_id

    return dataset_id(**_dataset(job)[1])


def demonstration_jobs(jobs: list[Job]) -> list[Job]:
    """One job per distinct demonstration set that ``jobs`` train on (learners that read none left out), in
    plan order: what :func:`prepare_demonstrations` needs to make every set once."""
    from minibehavior_abil.learners import get_learner
    from minibehavior_abil.learners.base import needs_demos

    distinct: dict[str, Job] = {}
    for job in jobs:
        if needs_demos(get_learner(job.method)):
            distinct.setdefault(demonstrations_id(job), job)
    return list(distinct.values())


def prepare_demonstrations(job: Job, cache: str | Path, report: Report | None = None) -> list[dict[str, Any]]:
    """Generate (or reuse) the demonstrations ``job`` trains on, nothing else; one record: the dataset id,
    its episodes, and whether it was generated now (``abil-bench run --demos-only``)."""
    report = report or (lambda stage, fraction: None)
    generated = [False]

    def note(stage: str, fraction: float) -> None:
        generated[0] = True  # _demonstrations reports only while it generates episodes
        report(stage, fraction)

    episodes = _demonstrations(job, Path(cache), note)
    report("done", 1.0)
    return [{"dataset": demonstrations_id(job), "episodes": len(episodes), "generated": generated[0]}]


def _trained_policy(job: Job, cache: Path, report: Report) -> tuple[Any, float, dict[str, Any]]:
    from minibehavior_abil.learners import get_learner
    from minibehavior_abil.learners.base import check_policy, needs_demos, policy_diagnostics

    learner = get_learner(job.method)
    path = checkpoint_path(job, cache)
    meta = sealed_metadata(path)
    if meta is not None:
        policy = check_policy(learner.load(path), job.method)
        return policy, float(meta["train_seconds"]), meta.get("diagnostics", {})
    config = make_config(learner.config_cls, job.learner_overrides(), job.seed)
    episodes = _demonstrations(job, cache, report) if needs_demos(learner) else []
    report("training", 0.0)
    start = time.perf_counter()
    policy = learner.fit(
        episodes,
        config,
        progress=lambda state: report("training", min(1.0, state.fraction)),
        task=job.spec(job.train_variant),
    )
    seconds = time.perf_counter() - start
    check_policy(policy, job.method)
    diagnostics = policy_diagnostics(policy)
    learner.save(policy, path, {"job": job.train_config(), "code": code_hash()})
    seal_file(
        path, {"train_seconds": seconds, "diagnostics": diagnostics, "config": dataclasses.asdict(config)}
    )
    return policy, seconds, diagnostics


def _evaluate(job: Job, target: EvalTarget, policy: Any, cache: Path, report: Report) -> dict[str, Any]:
    from minibehavior_abil.evaluation import evaluate
    from minibehavior_abil.learners.base import pop_grounding_accuracy

    path = result_path(job, target, cache)
    record = read_record(path)
    if record is not None:
        return record
    seeds = range(job.eval_seed, job.eval_seed + job.eval_episodes)
    summary = evaluate(
        policy,
        job.spec(target.variant),
        target.variant,
        seeds,
        progress=lambda done: report(f"eval {target.variant}", done / job.eval_episodes),
        make_env=resolve(job.environment.builder),
    )
    record = {
        "git_commit": job.git_commit,
        "date": job.date,  # provenance of this number, kept when reused
        "episodes": summary.episodes,
        "success_rate": summary.success_rate,
        "goal_fraction": summary.goal_fraction,
        "mean_steps": summary.mean_steps,
        "seconds_per_episode": summary.seconds_per_episode,
        "grounding_accuracy": pop_grounding_accuracy(policy),
    }
    write_record(path, record)
    return record


def _fit_columns(diagnostics: dict[str, Any]) -> dict[str, float]:
    """The knowledge-fit cells of a row from the trained model's diagnostics (NaN where it has none)."""
    return {name: float(diagnostics.get(name, math.nan)) for name in ("kb_fit_explained", "kb_fit_mean_cost")}


def run_job(job: Job, cache: str | Path, report: Report | None = None) -> list[dict[str, Any]]:
    """Run (or reuse) the job; return one leaderboard row (as a dict) per evaluation target."""
    cache = Path(cache)
    report = report or (lambda stage, fraction: None)
    marker = running_marker(job, cache)
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text(job.label)
    try:
        rows = _run_job(job, cache, report)
    finally:
        marker.unlink(missing_ok=True)
    return rows


def _cached_results(job: Job, cache: Path) -> tuple[float, dict[str, Any], list[dict[str, Any]]] | None:
    """``(train_seconds, diagnostics, records)`` of a job whose checkpoint and evaluations are all cached.

    Its rows need only the checkpoint's sealed metadata and the records, so the policy is not loaded (nor torch
    imported). None when anything is missing.
    """
    meta = sealed_metadata(checkpoint_path(job, cache))
    if meta is None:
        return None
    records = [read_record(result_path(job, target, cache)) for target in job.targets]
    if any(record is None for record in records):
        return None
    return float(meta["train_seconds"]), meta.get("diagnostics", {}), records


def _run_job(job: Job, cache: Path, report: Report) -> list[dict[str, Any]]:
    cached = _cached_results(job, cache)
    if cached is not None:
        train_seconds, diagnostics, records = cached
    else:
        policy, train_seconds, diagnostics = _trained_policy(job, cache, report)
        records = [_evaluate(job, target, policy, cache, report) for target in job.targets]
    rows = []
    for target, record in zip(job.targets, records, strict=True):
        rows.append(
            {
                "suite": job.suite,
                "suite_version": job.suite_version,
                "preset": job.preset,
                "split": target.split,
                "task": job.task,
                "task_version": job.spec(target.variant).version,
                "train_variant": job.train_variant,
                "eval_variant": target.variant,
                "method": job.method,
                "learner_config_hash": job.learner_config_hash,
                "seed": job.seed,
                "demos": job.demos,
                "git_commit": job.git_commit,
                "date": job.date,
                **record,
                "train_seconds": train_seconds,
                "config_hash": config_hash(job.eval_config(target)),
                "code_hash": code_hash(),
                "package_version": __version__,
                **job.perturbation_columns(),
                **_fit_columns(diagnostics),
            }
        )
    report("done", 1.0)
    return rows
