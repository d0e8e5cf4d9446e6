"""One benchmark job: train one method on one (task, variant, seed), evaluate it on every target variant.

A job is a pure function of its config. Demonstrations, checkpoints and evaluation results are cached under
content hashes, so a killed run resumes where it stopped and a repeated run recomputes nothing.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from minibehavior_abil import __version__
from minibehavior_abil.runner.cache import config_hash, read_record, seal_file, sealed_metadata, write_record
from minibehavior_abil.runner.keys import code_hash, job_inputs
from minibehavior_abil.spec.suite_model import Environment

Report = Callable[[str, float], None]
"""``report(stage, fraction)``: progress of the running job (stage text, 0..1)."""


@dataclass(frozen=True)
class EvalTarget:
    """Evaluate on ``variant`` and file the result under ``split``."""

    split: str
    variant: str


@dataclass(frozen=True)
class Job:
    """Train ``method`` on ``demos`` demonstrations of (task, train_variant) with ``seed``; evaluate targets."""

    suite: str
    suite_version: int
    preset: str
    task: str
    train_variant: str
    method: str
    seed: int
    demos: int
    demo_seed: int
    eval_episodes: int
    eval_seed: int
    targets: tuple[EvalTarget, ...]
    overrides: tuple[tuple[str, Any], ...] = ()
    learner_config: str = "{}"
    """The learner's effective config as canonical JSON, seed and device left out (see :func:`learner_config`)."""
    git_commit: str = "unknown"
    date: str = field(default="", compare=False)
    environment: Environment = Environment()
    """The suite's task module, env builder and expert (Mini-BEHAVIOR's by default)."""
    perturbation: str = ""
    """``KIND:SEVERITY:SEED``: the learner abduces and acts with the task's KB perturbed so (the demonstrations
    still come from the expert with the correct KB); empty: the KB as written. Set only for methods whose config
    has a ``kb_perturbation`` field."""

    def spec(self, variant: str) -> Any:
        """The resolved task spec of ``variant`` from the suite's task module."""
        return self.environment.task_module().load_task(self.task, variant)

    @property
    def label(self) -> str:
        """Short human-readable name."""
        extra = f" kb {self.perturbation}" if self.perturbation else ""
        return f"{self.method} {self.task}/{self.train_variant} seed {self.seed}{extra}"

    def learner_overrides(self) -> dict[str, Any]:
        """The learner config fields this job sets: its overrides, plus its perturbation."""
        extra = {"kb_perturbation": self.perturbation} if self.perturbation else {}
        return {**dict(self.overrides), **extra}

    def perturbation_columns(self) -> dict[str, Any]:
        """The leaderboard's ``perturbation``, ``severity`` and ``perturbation_seed`` cells of this job."""
        if not self.perturbation:
            return {"perturbation": "none", "severity": 0, "perturbation_seed": 0}
        from minibehavior_abil.spec.perturb.kinds import Perturbation

        parsed = Perturbation.parse(self.perturbation)
        return {"perturbation": parsed.kind, "severity": parsed.severity, "perturbation_seed": parsed.seed}

    @property
    def learner_config_hash(self) -> str:
        """Hash of the effective learner config: equal for every seed of one experiment."""
        return config_hash({"method": self.method, "config": json.loads(self.learner_config)})

    def train_config(self) -> dict[str, Any]:
        """What the trained policy is: the experiment, without the code or the data files' bytes."""
        return {
            "task": self.task,
            "variant": self.train_variant,
            "method": self.method,
            "learner_config": json.loads(self.learner_config),
            "seed": self.seed,
            "demos": self.demos,
            "demo_seed": self.demo_seed,
            **({"kb_perturbation": self.perturbation} if self.perturbation else {}),
        }

    def eval_config(self, target: EvalTarget) -> dict[str, Any]:
        """What one evaluation is (its row's ``config_hash``): the training plus the evaluated variant and seeds."""
        return {
            "train": self.train_config(),
            "variant": target.variant,
            "episodes": self.eval_episodes,
            "eval_seed": self.eval_seed,
        }

    def inputs(self) -> dict[str, Any]:
        """The data files the job reads (:func:`job_inputs`), plus the perturbation kinds file if it has one."""
        inputs = job_inputs(self.task, self.environment.tasks)
        if not self.perturbation:
            return inputs
        from minibehavior_abil.files import sha256_file
        from minibehavior_abil.resources import knowledge_dir
        from minibehavior_abil.spec.perturb.kinds import KINDS_FILE

        return {**inputs, "perturbations": sha256_file(knowledge_dir() / KINDS_FILE)}

    def train_key(self) -> str:
        """Cache key of the trained policy: its config, exactly the data files it reads, and the code."""
        return config_hash({"config": self.train_config(), "inputs": self.inputs(), "code": code_hash()})

    def eval_key(self, target: EvalTarget) -> str:
        """Cache key of one evaluation."""
        inputs, code = self.inputs(), code_hash()
        return config_hash({"config": self.eval_config(target), "inputs": inputs, "code": code})


def resolve(path: str) -> Any:
    """The object an import path ``package.module:name`` names."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


def make_config(config_cls: type, overrides: dict[str, Any], seed: int) -> Any:
    """The learner's dataclass config with overrides applied, every value checked (type and range).

    Unknown fields, values of the wrong type or out of range (:mod:`minibehavior_abil.learners.settings`) and
    a ``seed`` override (the learner seed also picks the demonstrations, so it comes from ``seed``) raise
    ``ValueError``.
    """
    from minibehavior_abil.learners.settings import validated_config

    if "seed" in overrides:
        raise ValueError("seed is the learner seed (abil-bench run --seeds, train --seed), not a --set field")
    values = dict(overrides)
    if "seed" in {f.name for f in dataclasses.fields(config_cls)}:
        values["seed"] = seed
    return validated_config(config_cls, values)


def _demonstrations(job: Job, cache: Path, report: Report) -> list:
    from minibehavior_abil.data.demos import get_or_create_demos

    spec = job.spec(job.train_variant)
    expert_episode = resolve(job.environment.expert)
    made = [0]

    def generate(seed: int):
        made[0] += 1
        report("demonstrations", made[0] / job.demos)
        return expert_episode(spec, seed)

    return get_or_create_demos(
        job.task,
        job.train_variant,
        job.demos,
        job.demo_seed,
        spec.version,
        root=cache / "datasets",
        generate=generate,
        metadata={"gym_id": spec.gym_id},
    )


def checkpoint_path(job: Job, cache: str | Path) -> Path:
    """Where ``job``'s trained policy is cached (its digest sidecar sits beside it)."""
    return Path(cache) / "checkpoints" / f"{job.train_key()}.pt"


def result_path(job: Job, target: EvalTarget, cache: str | Path) -> Path:
    """Where ``job``'s evaluation on ``target`` is cached."""
    return Path(cache) / "results" / f"{job.eval_key(target)}.json"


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


def is_cached(job: Job, cache: str | Path) -> bool:
    """Whether the job's checkpoint and every evaluation are in the cache (a rerun costs nothing)."""
    cache = Path(cache)
    if sealed_metadata(cache / "checkpoints" / f"{job.train_key()}.pt") is None:
        return False
    return all(read_record(cache / "results" / f"{job.eval_key(t)}.json") is not None for t in job.targets)


def running_marker(job: Job, cache: str | Path) -> Path:
    """A file that exists while the job runs; one left behind means the job was interrupted."""
    return Path(cache) / "running" / f"{job.train_key()}-{config_hash(job.eval_config(job.targets[0]))}"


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


def _run_job(job: Job, cache: Path, report: Report) -> list[dict[str, Any]]:
    policy, train_seconds, diagnostics = _trained_policy(job, cache, report)
    rows = []
    for target in job.targets:
        record = _evaluate(job, target, policy, cache, report)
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
