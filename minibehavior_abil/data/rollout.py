"""Record one episode of an environment driven by an actor.

An *actor* is any callable ``actor(env) -> int`` that chooses the next primitive action by looking at the
environment (the knowledge-driven expert reads ``env.unwrapped.world``; a test actor may ignore it). A
*label function* ``label_fn(env) -> dict`` returns the privileged labels of the current state (FSM node,
operator, arguments, ...); it is called once after ``reset`` and once after every step, so every label has
``T + 1`` entries, like the observations. The true atoms are always recorded, from ``info["facts"]``, under
``privileged["facts"]``.

>>> import gymnasium as gym, minibehavior_abil
>>> env = gym.make("MiniBehavior/InstallingAPrinter-v0")
>>> ep = record_episode(env, lambda env: 0, seed=3)   # turn left until the horizon
>>> len(ep), ep.success, ep.observations["objects"].shape[0]
(30, False, 31)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Protocol, TypeVar, runtime_checkable

import gymnasium as gym
import numpy as np

from minibehavior_abil.data.episode import Episode, facts_to_strs, labels_from_steps

EnvT = TypeVar("EnvT", bound=gym.Env)
"""The environment an actor and a label function are handed (a ``HouseholdEnv``, a ``BabyAIEnv``, wrapped)."""


class _Task(Protocol):
    key: str
    variant: str


@runtime_checkable
class _HasTask(Protocol):
    """An environment that says which task and variant it runs (``HouseholdEnv``, ``BabyAIEnv``)."""

    task: _Task


def _task_of(env: gym.Env) -> tuple[str, str]:
    """``(task key, variant)`` of the environment under ``env``'s wrappers."""
    base = env.unwrapped
    if not isinstance(base, _HasTask):
        raise TypeError(f"{type(base).__name__} has no task: record_episode needs a suite's environment")
    return base.task.key, base.task.variant


def _state_labels(
    env: EnvT, info: Mapping[str, Any], label_fn: Callable[[EnvT], Mapping[str, Any]] | None
) -> dict[str, Any]:
    labels: dict[str, Any] = {"facts": facts_to_strs(info["facts"])}
    if label_fn is not None:
        extra = dict(label_fn(env))
        if "facts" in extra:
            raise ValueError("label_fn must not return 'facts': they are recorded from info['facts']")
        labels.update(extra)
    return labels


def record_episode(
    env: EnvT,
    actor: Callable[[EnvT], int],
    seed: int,
    label_fn: Callable[[EnvT], Mapping[str, Any]] | None = None,
) -> Episode:
    """Reset ``env`` with ``seed`` and step it with ``actor`` until it terminates or truncates.

    Args:
        env: a ``HouseholdEnv`` (wrapped or not), e.g. from ``gymnasium.make("MiniBehavior/...")``.
        actor: ``actor(env) -> int``, called before every step.
        seed: passed to ``env.reset(seed=seed)``; the episode is a pure function of (env, actor, seed) for a
            deterministic actor.
        label_fn: optional ``label_fn(env) -> dict`` of privileged labels for the current state.

    Returns:
        The :class:`Episode`; ``observations`` and ``goal_fraction`` have ``T + 1`` rows.
    """
    task, variant = _task_of(env)
    obs, info = env.reset(seed=seed)
    states = [(obs, info["goal_fraction"], _state_labels(env, info, label_fn))]
    steps: list[tuple[int, float, bool, bool]] = []  # (action, reward, terminated, truncated)
    done = False
    while not done:
        action = int(actor(env))
        obs, reward, terminated, truncated, info = env.step(action)
        steps.append((action, float(reward), bool(terminated), bool(truncated)))
        states.append((obs, info["goal_fraction"], _state_labels(env, info, label_fn)))
        done = terminated or truncated
    return _episode(task, variant, seed, states, steps, bool(info["success"]))


def _episode(
    task: str, variant: str, seed: int, states: list[tuple], steps: list[tuple], success: bool
) -> Episode:
    """The :class:`Episode` of ``T + 1`` states ``(observation, goal_fraction, labels)`` and ``T`` steps
    ``(action, reward, terminated, truncated)``; an episode has at least one step."""
    observations, goal_fraction, labels = zip(*states, strict=True)
    actions, rewards, terminations, truncations = zip(*steps, strict=True)
    return Episode(
        task=task,
        variant=variant,
        seed=seed,
        observations={k: np.stack([o[k] for o in observations]) for k in observations[0]},
        actions=np.array(actions, dtype=np.int64),
        rewards=np.array(rewards, dtype=np.float32),
        terminations=np.array(terminations, dtype=bool),
        truncations=np.array(truncations, dtype=bool),
        success=success,
        goal_fraction=np.array(goal_fraction, dtype=np.float32),
        privileged=labels_from_steps(list(labels)),
    )
