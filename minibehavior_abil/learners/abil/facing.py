"""The facing evidence of abduction: which object rows the agent faces, and what that costs each edge (an edge
whose operator acts on the faced object fires only while the agent faces it)."""

from __future__ import annotations

import numpy as np

from minibehavior_abil.env.world import DIR_TO_VEC
from minibehavior_abil.learners.abil.symbolic import SymbolicModel


def facing_rows(obs: dict) -> np.ndarray:
    """bool (..., N): which object rows cover the cell the agent faces, from the observation alone."""
    objects, agent = np.asarray(obs["objects"]), np.asarray(obs["agent"])
    step = np.array(DIR_TO_VEC)[agent[..., 2] % 4]
    fx, fy = (agent[..., 0] + step[..., 0])[..., None], (agent[..., 1] + step[..., 1])[..., None]
    x, y, w, h = (objects[..., i] for i in (1, 2, 4, 5))
    placed = (x >= 0) & (np.asarray(obs["mask"]) > 0)
    return placed & (fx >= x) & (fx < x + np.maximum(w, 1)) & (fy >= y) & (fy < y + np.maximum(h, 1))


def facing_cost(
    model: SymbolicModel, facing: np.ndarray, weight: float, facing_after: np.ndarray | None = None
) -> np.ndarray:
    """(..., E) cost of firing each edge given which rows are faced (..., N) before its action and, for
    ``reach`` edges, after it (``facing_after``, same shape): ``weight`` if its object is not faced.

    Without ``facing_after`` (or in a model without ``reach`` edges) only the faced-before evidence counts.
    """
    rows = np.maximum(model.edge_face, 0)
    faced = np.take(facing, rows, axis=-1) | (model.edge_face < 0)
    reach = model.edge_reach
    if facing_after is not None and reach is not None and (reach >= 0).any():
        faced = faced & (np.take(facing_after, np.maximum(reach, 0), axis=-1) | (reach < 0))
    return np.where(faced, 0.0, weight)


def step_facing_cost(model: SymbolicModel, obs: dict, actions: int, weight: float) -> np.ndarray:
    """(T, E) facing cost of every edge at each of the ``actions`` steps of an episode's observations
    (T + 1 states): before each action, and after it for ``reach`` edges."""
    keys = ("objects", "mask", "agent")
    before = {k: np.asarray(obs[k])[:actions] for k in keys}
    after = {k: np.asarray(obs[k])[1 : actions + 1] for k in keys}
    return facing_cost(model, facing_rows(before), weight, facing_rows(after))
