"""Evaluate a policy on fixed environment seeds: success, goal fraction, steps and seconds per episode.

Every method is evaluated on the same seeds (the suite's evaluation range), so results are paired. The sampler
only yields layouts the expert can solve, so no episode is rejected or silently dropped.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.spec.task import TaskSpec, load_task


@dataclass(frozen=True)
class EpisodeResult:
    """The outcome of one evaluation episode."""

    seed: int
    success: bool
    goal_fraction: float
    steps: int
    seconds: float


@dataclass(frozen=True)
class EvaluationSummary:
    """Aggregates over the episodes of one (policy, task, variant)."""

    task: str
    variant: str
    episodes: int
    success_rate: float
    goal_fraction: float
    mean_steps: float
    seconds_per_episode: float
    results: tuple[EpisodeResult, ...]

    @classmethod
    def from_results(cls, task: str, variant: str, results: Sequence[EpisodeResult]) -> EvaluationSummary:
        """Average the per-episode outcomes (``mean_steps`` over every episode, failures count in full)."""
        if not results:
            raise ValueError("no evaluation episodes")
        return cls(
            task=task,
            variant=variant,
            episodes=len(results),
            success_rate=float(np.mean([r.success for r in results])),
            goal_fraction=float(np.mean([r.goal_fraction for r in results])),
            mean_steps=float(np.mean([r.steps for r in results])),
            seconds_per_episode=float(np.mean([r.seconds for r in results])),
            results=tuple(results),
        )


def run_episode(env: HouseholdEnv, policy, seed: int) -> EpisodeResult:
    """Roll ``policy`` out greedily on one seeded layout until success or ``max_steps``.

    ``policy`` follows :class:`minibehavior_abil.learners.base.Policy`: ``reset(task)`` then ``act(obs, info)``;
    ``info`` carries privileged facts that only oracle and expert policies may read.
    """
    start = time.perf_counter()
    obs, info = env.reset(seed=seed)
    policy.reset(env.task)
    steps, done = 0, False
    while not done:
        action = policy.act(obs, info)
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
        done = terminated or truncated
    return EpisodeResult(
        seed, bool(info["success"]), float(info["goal_fraction"]), steps, time.perf_counter() - start
    )


def evaluate(
    make_policy: Callable[[HouseholdEnv], object],
    task: str | TaskSpec,
    variant: str,
    seeds: Iterable[int],
    progress: Callable[[int], None] | None = None,
) -> EvaluationSummary:
    """Evaluate on every seed. ``make_policy(env)`` builds the policy once for the env (experts need it)."""
    spec = task if isinstance(task, TaskSpec) else load_task(task, variant)
    env = HouseholdEnv(spec)
    policy = make_policy(env)
    bind = getattr(policy, "bind", None)
    if bind is not None:  # policies that act on the simulator itself (the expert) see this env
        bind(env)
    results = []
    for index, seed in enumerate(seeds):
        results.append(run_episode(env, policy, seed))
        if progress is not None:
            progress(index + 1)
    env.close()
    return EvaluationSummary.from_results(spec.key, spec.variant, results)
