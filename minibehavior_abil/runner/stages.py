"""Running one job: its demonstrations, training and evaluations, each cached, and the rows they give.

Demonstrations, checkpoints and evaluation results are cached under content hashes, so a killed run resumes
where it stopped and a repeated run recomputes nothing.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from minibehavior_abil._version import __version__
from minibehavior_abil.domains import get_domain
from minibehavior_abil.runner.cache import config_hash, read_record, seal_file, sealed_metadata, write_record
from minibehavior_abil.runner.configs import make_config
from minibehavior_abil.runner.jobs import EvalTarget, Job, checkpoint_path, result_path, running_marker
from minibehavior_abil.runner.keys import code_hash, demos_source
from minibehavior_abil.runner.provenance import machine_columns
from minibehavior_abil.spec.knowledge.reference import METADATA_KEY, reference_record

SUCCESS_STEPS = "success_steps"
"""The evaluation record's per-episode step to success (``None``: never), kept out of the row: the row holds
only what :func:`paper_horizon_success` makes of it."""

Report = Callable[[str, float], None]
"""``report(stage, fraction)``: progress of the running job (stage text, 0..1)."""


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
    expert_episode = get_domain(job.domain).expert_episode
    made = [0]

    def generate(seed: int):
        made[0] += 1
        report("demonstrations", made[0] / job.demos)
        return expert_episode(spec, seed)

    return get_or_create_demos(
        **identity,
        root=cache / "datasets",
        generate=generate,
        metadata={"gym_id": spec.gym_id, METADATA_KEY: reference_record(job.task)},
        source=demos_source(job.task, job.domain),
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


@dataclasses.dataclass(frozen=True)
class Trained:
    """A trained (or cached) policy and what its row says of its training."""

    policy: Any
    seconds: float
    """Wall seconds of ``fit``."""
    cpu_seconds: float
    """CPU seconds of the worker process during ``fit`` (NaN for checkpoints cached before it was recorded)."""
    diagnostics: dict[str, Any]
    machine: dict[str, Any]
    """Where it was trained (:func:`~minibehavior_abil.runner.provenance.machine_columns`)."""


def _trained_policy(job: Job, cache: Path, report: Report) -> Trained:
    from minibehavior_abil.learners import get_learner
    from minibehavior_abil.learners.base import check_policy, needs_demos, policy_diagnostics

    learner = get_learner(job.method)
    path = checkpoint_path(job, cache)
    meta = sealed_metadata(path)
    if meta is not None:
        return _sealed_training(meta, check_policy(learner.load(path), job.method))
    config = make_config(learner.config_cls, job.learner_overrides(), job.seed)
    episodes = _demonstrations(job, cache, report) if needs_demos(learner) else []
    report("training", 0.0)
    start, start_cpu = time.perf_counter(), time.process_time()
    policy = learner.fit(
        episodes,
        config,
        progress=lambda state: report("training", min(1.0, state.fraction)),
        task=job.spec(job.train_variant),
    )
    trained = Trained(
        policy,
        time.perf_counter() - start,
        time.process_time() - start_cpu,
        policy_diagnostics(check_policy(policy, job.method)),
        machine_columns(),
    )
    path.parent.mkdir(parents=True, exist_ok=True)  # docs/custom_method.md: save finds its folder made
    learner.save(policy, path, {"job": job.train_config(), "code": code_hash()})
    seal_file(
        path,
        {
            "train_seconds": trained.seconds,
            "train_cpu_seconds": trained.cpu_seconds,
            "diagnostics": trained.diagnostics,
            "machine": trained.machine,
            "config": dataclasses.asdict(config),
        },
    )
    return trained


def _evaluate(job: Job, target: EvalTarget, policy: Any, cache: Path, report: Report) -> dict[str, Any]:
    from minibehavior_abil.evaluation import evaluate
    from minibehavior_abil.learners.base import pop_grounding_accuracy

    path = result_path(job, target, cache)
    record = read_record(path)
    if record is not None:
        return record
    seeds = range(job.eval_seed, job.eval_seed + job.eval_episodes)
    start_cpu = time.process_time()
    summary = evaluate(
        policy,
        job.spec(target.variant),
        target.variant,
        seeds,
        progress=lambda done: report(f"eval {target.variant}", done / job.eval_episodes),
        make_env=get_domain(job.domain).make_env,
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
        "eval_cpu_seconds": time.process_time() - start_cpu,
        SUCCESS_STEPS: list(summary.success_steps),
    }
    write_record(path, record)
    return record


def paper_horizon_success(job: Job, target: EvalTarget, success_steps: list[int | None] | None) -> float:
    """Success within the paper's horizon for ``job``'s method on ``target``, from the episodes' steps to
    success; NaN where the paper has no horizon for the task, where ours is shorter (an episode cut off at
    ours might have succeeded by the paper's), or for a record that predates the steps."""
    from minibehavior_abil.evaluation import success_rate_within
    from minibehavior_abil.paper.horizons import paper_horizon

    horizon = paper_horizon(job.task, target.variant, job.method)
    if horizon is None or not success_steps or horizon > job.spec(target.variant).max_steps:
        return math.nan
    return success_rate_within(success_steps, horizon)


def _fit_columns(diagnostics: dict[str, Any]) -> dict[str, float]:
    """The knowledge-fit and abduction cells of a row from the trained model's diagnostics (NaN and 0 where
    it has none): the starts tried and what the kept start leaves unexplained
    (:mod:`minibehavior_abil.learners.abil.coverage`)."""
    cells = {
        name: float(diagnostics.get(name, math.nan)) for name in ("kb_fit_explained", "kb_fit_mean_cost")
    }
    counted = {
        "abduction_starts": "perception_start_losses",
        "abduction_unexplained": "unexplained_operators",
    }
    for column, key in counted.items():
        cells[column] = len(diagnostics.get(key, ()))
    return cells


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


def _cached_results(job: Job, cache: Path) -> tuple[Trained, list[dict[str, Any]]] | None:
    """The training (without its policy) and the evaluation records of a job whose checkpoint and evaluations
    are all cached.

    Its rows need only the checkpoint's sealed metadata and the records, so the policy is not loaded (nor torch
    imported). None when anything is missing.
    """
    meta = sealed_metadata(checkpoint_path(job, cache))
    if meta is None:
        return None
    records = [read_record(result_path(job, target, cache)) for target in job.targets]
    present = [record for record in records if record is not None]
    if len(present) < len(records):
        return None
    return _sealed_training(meta, policy=None), present


def _sealed_training(meta: dict[str, Any], policy: Any) -> Trained:
    """What a cached checkpoint's seal says of its training (CPU seconds and machine are unknown, NaN and empty,
    for checkpoints sealed before they were recorded)."""
    return Trained(
        policy,
        float(meta["train_seconds"]),
        float(meta.get("train_cpu_seconds", math.nan)),
        meta.get("diagnostics", {}),
        meta.get("machine", {}),
    )


def _run_job(job: Job, cache: Path, report: Report) -> list[dict[str, Any]]:
    cached = _cached_results(job, cache)
    if cached is not None:
        trained, records = cached
    else:
        trained = _trained_policy(job, cache, report)
        records = [_evaluate(job, target, trained.policy, cache, report) for target in job.targets]
    rows = []
    for target, cached_record in zip(job.targets, records, strict=True):
        record = dict(cached_record)
        success_steps = record.pop(SUCCESS_STEPS, None)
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
                "paper_horizon_success": paper_horizon_success(job, target, success_steps),
                "train_seconds": trained.seconds,
                "train_cpu_seconds": trained.cpu_seconds,
                "config_hash": config_hash(job.eval_config(target)),
                "code_hash": code_hash(),
                "package_version": __version__,
                **job.perturbation_columns(),
                "config_label": target.config,
                **_fit_columns(trained.diagnostics),
                **trained.machine,
            }
        )
    report("done", 1.0)
    return rows
