"""Planning a run: expand a suite and preset into jobs, validating every choice before any work starts.

The jobs then run on an executor (:mod:`minibehavior_abil.runner.executors`); ``abil-bench run`` upserts
their rows into the leaderboard as each job finishes.
"""

from __future__ import annotations

import datetime as dt
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from minibehavior_abil.runner.jobs import EvalTarget, Job
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.suite import Suite, load_suite


@dataclass(frozen=True)
class RunOptions:
    """What ``abil-bench run`` was asked to do."""

    suite: str = "minibehavior"
    preset: str = "default"
    tasks: tuple[str, ...] | None = None
    methods: tuple[str, ...] | None = None
    splits: tuple[str, ...] | None = None
    seeds: tuple[int, ...] | None = None
    overrides: tuple[tuple[str, str, Any], ...] = ()  # (method, field, value) from --set
    jobs: int = 1
    executor: str = "local"
    out: Path = Path("leaderboard")
    cache: Path = Path(".abil-cache")


def git_commit() -> str:
    """The checkout's commit (with ``-dirty`` when it has uncommitted changes), or ``unknown``."""
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short=12", "HEAD"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("-dirty" if dirty else "")


def _choose(
    kind: str, asked: Sequence[str] | None, preset: Sequence[str] | None, valid: Sequence[str], path: str
):
    chosen = tuple(asked or preset or valid)
    for value in chosen:
        if value not in valid:
            raise SpecError(path, f"unknown {kind} {value!r}", key=f"--{kind}s", choices=valid)
    return chosen


def plan_jobs(options: RunOptions, suite: Suite | None = None) -> list[Job]:
    """Expand the suite and preset into jobs (one per distinct training), validating every choice."""
    suite = suite or load_suite(options.suite)
    preset = suite.preset(options.preset)
    tasks = _choose("task", options.tasks, preset.tasks, suite.tasks, suite.path)
    splits = _choose("split", options.splits, preset.splits, list(suite.splits), suite.path)
    methods = _choose_methods(options, suite, preset)
    seeds = tuple(options.seeds or preset.seeds)
    commit, date = git_commit(), dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
    jobs = []
    for (task, train_variant, demos), targets in _targets_by_training(
        suite, splits, tasks, preset.demos
    ).items():
        for method in methods:
            overrides = {
                **preset.learners.get(method, {}),
                **{f: v for m, f, v in options.overrides if m == method},
            }
            for seed in seeds:
                jobs.append(
                    Job(
                        suite=suite.name,
                        suite_version=suite.version,
                        task=task,
                        train_variant=train_variant,
                        method=method,
                        seed=seed,
                        demos=demos,
                        demo_seed=suite.demo_seeds(seed, demos).start,
                        eval_episodes=preset.eval_episodes,
                        eval_seed=suite.eval_seeds(preset.eval_episodes).start,
                        targets=tuple(targets),
                        overrides=tuple(sorted(overrides.items())),
                        git_commit=commit,
                        date=date,
                    )
                )
    return jobs


def _choose_methods(options: RunOptions, suite: Suite, preset: Any) -> tuple[str, ...]:
    """The run's methods (asked, else the preset's, else the suite's); every ``--set`` must name one of them."""
    from minibehavior_abil.learners import learner_names

    valid_methods = [*suite.methods, *suite.diagnostics, *learner_names()]
    methods = tuple(options.methods or preset.methods or suite.methods)
    for method in methods:
        if method not in valid_methods and ":" not in method:
            raise SpecError(
                suite.path,
                f"unknown method {method!r}",
                key="--methods",
                choices={*valid_methods, "package.module:factory"},
            )
    not_run = sorted({m for m, _, _ in options.overrides} - set(methods))
    if not_run:  # a typo in METHOD would otherwise be ignored silently
        raise SpecError("--set", f"{not_run[0]!r} is not a method of this run", choices=methods)
    return methods


def _targets_by_training(
    suite: Suite, splits: Sequence[str], tasks: Sequence[str], demos: int
) -> dict[tuple[str, str, int], list[EvalTarget]]:
    """``(task, train_variant, demos) -> evaluation targets``: one training serves every split that shares it.

    ``demos`` is the preset's count; a split with its own counts (the data-efficiency split) trains once per
    count, and its run at the preset's count is the same training as the other splits'.
    """
    grouped: dict[tuple[str, str, int], list[EvalTarget]] = {}
    for split in splits:
        for entry in (e for e in suite.splits[split] if e.task in tasks):
            for count in entry.demos or (demos,):
                targets = grouped.setdefault((entry.task, entry.train_variant, count), [])
                targets.extend(EvalTarget(split, v) for v in entry.eval_variants)
    return grouped


def check_overrides(jobs: Sequence[Job]) -> None:
    """Build every job's learner config once in the parent, so a bad ``--set`` fails before any work starts.

    Raises:
        SpecError: an unknown method or config field, naming the valid choices.
    """
    from minibehavior_abil.learners import UnknownLearnerError, get_learner, learner_names
    from minibehavior_abil.learners.base import ContractError
    from minibehavior_abil.runner.jobs import make_config

    for method, overrides in sorted({(job.method, job.overrides) for job in jobs}):
        try:
            learner = get_learner(method)
        except (UnknownLearnerError, ContractError, ImportError, AttributeError) as exc:  # a broken plug-in
            named = isinstance(exc, (UnknownLearnerError, ContractError))
            text = str(exc) if named else f"cannot load method {method!r}: {exc}"
            raise SpecError("--methods", text, choices=[*learner_names(), "package.module:factory"]) from None
        try:
            make_config(learner.config_cls, dict(overrides), 0)
        except (ValueError, TypeError) as exc:
            raise SpecError("--set", f"{method}: {exc}") from None
