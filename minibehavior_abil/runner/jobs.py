"""One benchmark job: train one method on one (task, variant, seed), evaluate it on every target variant.

A job is a pure function of its config (:class:`Job`): its cache keys and the cache files of its checkpoint
and results follow from it. :mod:`minibehavior_abil.runner.stages` runs it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from minibehavior_abil.domains import get_domain
from minibehavior_abil.runner.cache import config_hash, read_record, sealed_metadata
from minibehavior_abil.runner.keys import demos_code, evaluation_code, job_inputs, learner_code
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN


@dataclass(frozen=True)
class EvalTarget:
    """Evaluate on ``variant`` and file the result under ``split``."""

    split: str
    variant: str
    config: str = ""
    """The split's named config variant this evaluation files its row under (``configs``; empty: none)."""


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
    domain: str = DEFAULT_DOMAIN
    """The suite's domain (:mod:`minibehavior_abil.domains`: its task module, env builder and expert;
    Mini-BEHAVIOR's by default), by key, so a job stays plain data that pickles to any worker."""
    perturbation: str = ""
    """``KIND:SEVERITY:SEED``: the learner abduces and acts with the task's KB perturbed so (the demonstrations
    still come from the expert with the correct KB); empty: the KB as written. Set only for methods whose config
    has a ``kb_perturbation`` field."""

    def spec(self, variant: str) -> Any:
        """The resolved task spec of ``variant`` from the domain's task module."""
        return get_domain(self.domain).tasks.load_task(self.task, variant)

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
        inputs = job_inputs(self.task, self.domain)
        if not self.perturbation:
            return inputs
        from minibehavior_abil.files import sha256_file
        from minibehavior_abil.resources import knowledge_dir
        from minibehavior_abil.spec.perturb.kinds import KINDS_FILE

        return {**inputs, "perturbations": sha256_file(knowledge_dir() / KINDS_FILE)}

    def code(self) -> dict[str, str]:
        """Digests of the code the job's result depends on: its demonstrations' (simulator, task machinery,
        expert, storage), its method's and the evaluation's (:mod:`minibehavior_abil.runner.keys`)."""
        return {
            "demonstrations": demos_code(self.task, self.domain),
            "method": learner_code(self.method),
            "evaluation": evaluation_code(self.domain),
        }

    def train_key(self) -> str:
        """Cache key of the trained policy: its config, exactly the data files it reads, and the code of its
        demonstrations and its method (not the evaluation's, the runner's or the reporting's)."""
        code = self.code()
        del code["evaluation"]
        return config_hash({"config": self.train_config(), "inputs": self.inputs(), "code": code})

    def eval_key(self, target: EvalTarget) -> str:
        """Cache key of one evaluation: the trained policy's key, what is evaluated, and the evaluation's code."""
        config = {"config": self.eval_config(target), "train": self.train_key()}
        return config_hash({**config, "code": self.code()["evaluation"]})


def checkpoint_path(job: Job, cache: str | Path) -> Path:
    """Where ``job``'s trained policy is cached (its digest sidecar sits beside it)."""
    return Path(cache) / "checkpoints" / f"{job.train_key()}.pt"


def result_path(job: Job, target: EvalTarget, cache: str | Path) -> Path:
    """Where ``job``'s evaluation on ``target`` is cached."""
    return Path(cache) / "results" / f"{job.eval_key(target)}.json"


def is_cached(job: Job, cache: str | Path) -> bool:
    """Whether the job's checkpoint and every evaluation are in the cache (a rerun costs nothing)."""
    if sealed_metadata(checkpoint_path(job, cache)) is None:
        return False
    return all(read_record(result_path(job, target, cache)) is not None for target in job.targets)


def running_marker(job: Job, cache: str | Path) -> Path:
    """A file that exists while the job runs; one left behind means the job was interrupted."""
    return Path(cache) / "running" / f"{job.train_key()}-{config_hash(job.eval_config(job.targets[0]))}"
