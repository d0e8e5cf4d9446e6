"""Evaluate a policy on fixed environment seeds: success, goal fraction, steps and seconds per episode.

Each episode also records the step at which its goal first held, so success within a shorter horizon (the
paper's ``MAX_STEPS``) comes from the same rollouts: :meth:`EvaluationSummary.success_rate_at`.

Every method is evaluated on the same seeds (the suite's evaluation range), so results are paired. The sampler
only yields layouts the expert can solve, so no episode is rejected or silently dropped.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.learners.base import BatchPolicy, Policy, runs_in_lockstep
from minibehavior_abil.spec.task import TaskSpec, load_task


@dataclass(frozen=True)
class EpisodeResult:
    """The outcome of one evaluation episode."""

    seed: int
    success: bool
    goal_fraction: float
    steps: int
    seconds: float
    success_step: int | None = None
    """The step (1-based) after which the goal first held, ``None`` when it never did."""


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

    @property
    def success_steps(self) -> tuple[int | None, ...]:
        """Each episode's :attr:`EpisodeResult.success_step`, in seed order."""
        return tuple(r.success_step for r in self.results)

    def success_rate_at(self, horizon: int) -> float:
        """The share of episodes whose goal held within ``horizon`` steps (see :func:`success_rate_within`)."""
        return success_rate_within(self.success_steps, horizon)


def success_rate_within(success_steps: Sequence[int | None], horizon: int) -> float:
    """The share of episodes that succeeded within ``horizon`` steps, from each episode's step to success.

    Exact only for ``horizon`` up to the horizon the episodes ran with: an episode cut off there may have
    succeeded later.

    >>> success_rate_within([3, None, 10, 31], 30)
    0.5
    """
    if not success_steps:
        raise ValueError("no evaluation episodes")
    return sum(step is not None and step <= horizon for step in success_steps) / len(success_steps)


def run_episode(env: HouseholdEnv, policy: Policy, seed: int) -> EpisodeResult:
    """Roll ``policy`` out greedily on one seeded layout until success or ``max_steps``.

    ``policy`` follows :class:`minibehavior_abil.learners.base.Policy`: ``reset(task)`` then ``act(obs, info)``;
    ``info`` carries privileged facts that only oracle and expert policies may read.
    """
    start = time.perf_counter()
    obs, info = env.reset(seed=seed)
    policy.reset(env.task)
    steps, done, success_step = 0, False, None
    while not done:
        action = policy.act(obs, info)
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
        if success_step is None and info["success"]:
            success_step = steps
        done = terminated or truncated
    return EpisodeResult(
        seed,
        bool(info["success"]),
        float(info["goal_fraction"]),
        steps,
        time.perf_counter() - start,
        success_step,
    )


def run_lockstep(
    spec: TaskSpec,
    policy: BatchPolicy,
    seeds: Sequence[int],
    progress=None,
    make_env: Callable = HouseholdEnv,
) -> list[EpisodeResult]:
    """Roll out one episode per seed in lockstep: the policy acts for all running episodes at once.

    For policies with ``reset_many(task, n)`` and ``act_many(slots, observations, infos)``, whose networks then
    make one forward pass per step for every running episode. Each episode's ``seconds`` is the wall time of
    the whole batch divided by its size (the cost per evaluated episode).
    """
    start = time.perf_counter()
    envs = [make_env(spec) for _ in seeds]
    observations, infos = map(
        list, zip(*(env.reset(seed=s) for env, s in zip(envs, seeds, strict=True)), strict=True)
    )
    policy.reset_many(spec, len(envs))
    steps, done = [0] * len(envs), [False] * len(envs)
    success_steps: list[int | None] = [None] * len(envs)
    active = list(range(len(envs)))
    while active:
        actions = policy.act_many(active, [observations[i] for i in active], [infos[i] for i in active])
        for i, action in zip(active, actions, strict=True):
            observations[i], _, terminated, truncated, infos[i] = envs[i].step(action)
            steps[i] += 1
            if success_steps[i] is None and infos[i]["success"]:
                success_steps[i] = steps[i]
            done[i] = terminated or truncated
        active = [i for i in active if not done[i]]
        if progress is not None:
            progress(sum(done))
    seconds = (time.perf_counter() - start) / len(envs)
    return [
        EpisodeResult(
            s,
            bool(infos[i]["success"]),
            float(infos[i]["goal_fraction"]),
            steps[i],
            seconds,
            success_steps[i],
        )
        for i, s in enumerate(seeds)
    ]


def evaluate(
    policy: Policy,
    task: str | TaskSpec | Any,
    variant: str,
    seeds: Iterable[int],
    progress: Callable[[int], None] | None = None,
    batch: int = 50,
    make_env: Callable = HouseholdEnv,
) -> EvaluationSummary:
    """Evaluate ``policy`` (a :class:`~minibehavior_abil.learners.base.Policy`) on every seed.

    Policies that can act for many episodes at once (:class:`~minibehavior_abil.learners.base.BatchPolicy`) run
    ``batch`` episodes in lockstep; the others (and any policy that binds to one environment, like the expert,
    which is bound to the evaluation env first) run them one after another. Both give the same actions: a
    policy's episodes never share state. ``make_env(spec)`` builds the suite's environment (``HouseholdEnv``
    for Mini-BEHAVIOR; a task spec of another suite comes with its builder).
    """
    spec = load_task(task, variant) if isinstance(task, str) else task
    seeds = list(seeds)
    env = make_env(spec)
    if hasattr(policy, "bind"):  # policies that act on the simulator itself (the expert) see this env
        policy.bind(env)
    results: list[EpisodeResult] = []
    if runs_in_lockstep(policy):
        for first in range(0, len(seeds), batch):
            chunk = seeds[first : first + batch]
            done_before = len(results)
            report = (lambda k, base=done_before: progress(base + k)) if progress is not None else None
            results.extend(run_lockstep(spec, policy, chunk, report, make_env))
    else:
        for index, seed in enumerate(seeds):
            results.append(run_episode(env, policy, seed))
            if progress is not None:
                progress(index + 1)
    env.close()
    return EvaluationSummary.from_results(spec.key, spec.variant, results)
