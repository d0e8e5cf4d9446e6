"""One benchmark job: train one method on one (task, variant, seed), evaluate it on every target variant.

A job is a pure function of its config. Demonstrations, checkpoints and evaluation results are cached under
content hashes, so a killed run resumes where it stopped and a repeated run recomputes nothing.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from minibehavior_abil import __version__
from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.runner.cache import config_hash, read_record, seal_file, sealed_metadata, write_record
from minibehavior_abil.spec.task import load_task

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
    git_commit: str = "unknown"
    date: str = field(default="", compare=False)

    @property
    def label(self) -> str:
        """Short human-readable name."""
        return f"{self.method} {self.task}/{self.train_variant} seed {self.seed}"

    def train_config(self) -> dict[str, Any]:
        """Everything the trained policy depends on (its cache key)."""
        spec = load_task(self.task, self.train_variant)
        return {
            "task": self.task,
            "task_version": spec.version,
            "variant": self.train_variant,
            "method": self.method,
            "seed": self.seed,
            "demos": self.demos,
            "demo_seed": self.demo_seed,
            "overrides": dict(self.overrides),
            "package": __version__,
            "code": code_fingerprint(),
        }

    def eval_config(self, target: EvalTarget) -> dict[str, Any]:
        """Everything one evaluation depends on (its cache key)."""
        spec = load_task(self.task, target.variant)
        return {
            "train": self.train_config(),
            "variant": target.variant,
            "task_version": spec.version,
            "episodes": self.eval_episodes,
            "eval_seed": self.eval_seed,
        }


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """Hash of the package's Python sources and the task, suite and knowledge YAMLs.

    Part of every cache key, so a change to a learner, the simulator or a knowledge base never reuses an
    artefact computed by other code (the package version alone does not change between commits).
    """
    package = Path(__file__).resolve().parents[1]  # the whole minibehavior_abil package
    files = (
        sorted(package.rglob("*.py"))
        + sorted(tasks_dir().rglob("*.yaml"))
        + sorted(knowledge_dir().glob("*.yaml"))
    )
    digest = hashlib.sha256()
    for path in files:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def make_config(config_cls: type, overrides: dict[str, Any], seed: int) -> Any:
    """The learner's dataclass config with overrides applied.

    Unknown fields, values of the wrong type and a ``seed`` override (the learner seed also picks the
    demonstrations, so it comes from ``seed``) raise ``ValueError``.
    """
    names = {f.name for f in dataclasses.fields(config_cls)}
    unknown = sorted(set(overrides) - names)
    if unknown:
        raise ValueError(
            f"unknown {config_cls.__name__} field(s) {', '.join(unknown)}; valid: {', '.join(sorted(names))}"
        )
    if "seed" in overrides:
        raise ValueError("seed is the learner seed (abil-bench run --seeds, train --seed), not a --set field")
    for f in dataclasses.fields(config_cls):
        if f.name in overrides:
            _check_type(config_cls, f, overrides[f.name])
    values = dict(overrides)
    if "seed" in names:
        values["seed"] = seed
    return config_cls(**values)


def _check_type(config_cls: type, f: dataclasses.Field, value: Any) -> None:
    """A scalar field (bool, int, float, str default) accepts only a value of its type (an int for a float)."""
    kind = type(f.default)
    if kind not in (bool, int, float, str):
        return
    accepted = (int, float) if kind is float else (kind,)
    if isinstance(value, bool) != (kind is bool) or not isinstance(value, accepted):
        raise ValueError(f"{config_cls.__name__}.{f.name} expects {kind.__name__}, got {value!r}")


def _demonstrations(job: Job, cache: Path, report: Report) -> list:
    from minibehavior_abil.data.demos import get_or_create_demos
    from minibehavior_abil.data.expert_episodes import expert_episode

    spec = load_task(job.task, job.train_variant)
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
    )


def _trained_policy(job: Job, cache: Path, report: Report) -> tuple[Any, float, dict[str, Any]]:
    from minibehavior_abil.learners import get_learner
    from minibehavior_abil.learners.base import check_policy, needs_demos, policy_diagnostics

    learner = get_learner(job.method)
    path = cache / "checkpoints" / f"{config_hash(job.train_config())}.pt"
    meta = sealed_metadata(path)
    if meta is not None:
        policy = check_policy(learner.load(path), job.method)
        return policy, float(meta["train_seconds"]), meta.get("diagnostics", {})
    config = make_config(learner.config_cls, dict(job.overrides), job.seed)
    episodes = _demonstrations(job, cache, report) if needs_demos(learner) else []
    report("training", 0.0)
    start = time.perf_counter()
    policy = learner.fit(
        episodes,
        config,
        progress=lambda state: report("training", min(1.0, state.fraction)),
        task=load_task(job.task, job.train_variant),
    )
    seconds = time.perf_counter() - start
    check_policy(policy, job.method)
    diagnostics = policy_diagnostics(policy)
    learner.save(policy, path, {"job": job.train_config()})
    seal_file(
        path, {"train_seconds": seconds, "diagnostics": diagnostics, "config": dataclasses.asdict(config)}
    )
    return policy, seconds, diagnostics


def _evaluate(job: Job, target: EvalTarget, policy: Any, cache: Path, report: Report) -> dict[str, Any]:
    from minibehavior_abil.evaluation import evaluate
    from minibehavior_abil.learners.base import pop_grounding_accuracy

    path = cache / "results" / f"{config_hash(job.eval_config(target))}.json"
    record = read_record(path)
    if record is not None:
        return record
    seeds = range(job.eval_seed, job.eval_seed + job.eval_episodes)
    summary = evaluate(
        policy,
        job.task,
        target.variant,
        seeds,
        progress=lambda done: report(f"eval {target.variant}", done / job.eval_episodes),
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


def run_job(job: Job, cache: str | Path, report: Report | None = None) -> list[dict[str, Any]]:
    """Run (or reuse) the job; return one leaderboard row (as a dict) per evaluation target."""
    cache = Path(cache)
    report = report or (lambda stage, fraction: None)
    policy, train_seconds, _ = _trained_policy(job, cache, report)
    rows = []
    for target in job.targets:
        record = _evaluate(job, target, policy, cache, report)
        rows.append(
            {
                "suite": job.suite,
                "suite_version": job.suite_version,
                "split": target.split,
                "task": job.task,
                "task_version": load_task(job.task, target.variant).version,
                "train_variant": job.train_variant,
                "eval_variant": target.variant,
                "method": job.method,
                "seed": job.seed,
                "demos": job.demos,
                "git_commit": job.git_commit,
                "date": job.date,
                **record,
                "train_seconds": train_seconds,
                "config_hash": config_hash(job.eval_config(target)),
                "package_version": __version__,
            }
        )
    report("done", 1.0)
    return rows
