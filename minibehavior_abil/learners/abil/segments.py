"""Cutting demonstrations into operator segments at their abduced edge firings, and the operator's view of an
observation (its argument objects marked, every other object anonymous)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from minibehavior_abil.learners.abil.symbolic import SymbolicModel

NUM_ROLES = 2


@dataclass
class Segment:
    """Steps ``start..stop-1`` of an episode, executing ``operator`` on the argument rows ``args``."""

    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    timesteps: np.ndarray
    operator: str
    args: tuple[int, ...]


def with_roles(obs: dict[str, np.ndarray], args: Sequence[int]) -> dict[str, np.ndarray]:
    """The operator's view: ``roles`` (T, N, 2) or (N, 2) mark its argument objects, and every other object
    keeps its geometry and state but loses its category (index 0, "some other object").

    This is the operator's focus: a policy that picks up the printer needs to know where things are, not what
    the things that are in the way are, so an unseen distractor looks like any other obstacle.
    """
    objects = np.array(obs["objects"], copy=True)
    roles = np.zeros((*objects.shape[:-1], NUM_ROLES), dtype=np.float32)
    for slot, row in enumerate(args[:NUM_ROLES]):
        roles[..., row, slot] = 1.0
    objects[..., 0] = np.where(roles.any(axis=-1), objects[..., 0], 0)
    return {**obs, "objects": objects, "roles": roles}


def segments(
    episodes: Sequence, paths: Sequence[tuple[np.ndarray, np.ndarray]], model: SymbolicModel
) -> list[Segment]:
    """Cut each demonstration at its abduced edge firings into per-operator segments."""
    out = []
    for ep, (_, fired) in zip(episodes, paths, strict=True):
        start = 0
        for t, edge in enumerate(fired):
            if edge < 0:
                continue
            args = model.edge_args[edge]
            obs = with_roles({k: np.asarray(v)[start : t + 1] for k, v in ep.observations.items()}, args)
            rewards = np.zeros(t + 1 - start, dtype=np.float32)
            rewards[-1] = 1.0  # the operator's goal: its edge fires
            actions = np.asarray(ep.actions[start : t + 1])
            steps = np.arange(start, t + 1)
            out.append(Segment(obs, actions, rewards, steps, model.edge_operator[edge], args))
            start = t + 1
    return out
