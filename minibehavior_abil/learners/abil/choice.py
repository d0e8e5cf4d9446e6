"""The ABIL agent's choices, made as the knowledge-driven expert makes them (design D8').

**Which edge.** The expert takes, among the edges leaving its state, the first knowledge-base edge that it can
realise, and binds it to the nearest object. The agent sees only the observation, so "can realise" becomes:
every argument object is observable (``mask`` 1; an item inside a closed container is not), and the edge's
``if`` guard and its operator's precondition hold on the perceived atoms. The first such priority group wins and
its nearest binding is taken; an object that cannot be seen is unreachable, never at (0, 0). If no edge passes,
the agent falls back to the observable edges, then to every edge (the expert would stop; the agent keeps going,
since its state may be wrong).

**The loop breaker.** A deterministic operator policy that made no progress (a failed pickup, turning back and
forth) would repeat itself forever, so within one operator segment an action is not repeated in an observation
it was already taken in. The breaker overrides the policy, so it must not push it into an interaction it did not
want: while the operator's target is not in front of the agent, the breaker allows movements only (the policy's
next-best movement). Interactions stay allowed when the target is in front (say, ``pickup_1`` after a failed
``pickup_0``).

**Interactions in front.** Where the domain's symbols say an interaction acts on the cell in front of the agent
only (BabyAI), an operator that faces its target (or a free cell beside it) may not interact before it does,
from its first action on (:func:`front_mask`): an interaction then could only act on another object (a
Decision Transformer trained on pickups of one of two objects of different kinds picks whichever key it faces).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from minibehavior_abil.env.actions import NAVIGATION
from minibehavior_abil.env.world import DIR_TO_VEC
from minibehavior_abil.learners.abil.facing import facing_rows
from minibehavior_abil.learners.abil.symbolic import NUM_ACTIONS, SymbolicModel

INTERACTIONS = np.ones(NUM_ACTIONS, dtype=bool)
INTERACTIONS[[int(a) for a in NAVIGATION]] = False
INTERACTIONS.setflags(write=False)
"""bool (NUM_ACTIONS,): every primitive that acts on an object (all but left, right, forward)."""


def observable(obs: dict, rows: Sequence[int]) -> bool:
    """Whether every object row in ``rows`` can be seen (carried objects can)."""
    mask = np.asarray(obs["mask"])
    return all(mask[row] > 0 for row in rows)


def distance(obs: dict, rows: Sequence[int]) -> float:
    """Summed Manhattan distance from the agent to the rows' top-left cells; carried objects count 0, hidden
    ones are unreachable (``inf``)."""
    if not observable(obs, rows):
        return math.inf
    ax, ay = int(obs["agent"][0]), int(obs["agent"][1])
    total = 0
    for row in rows:
        x, y = int(obs["objects"][row, 1]), int(obs["objects"][row, 2])
        total += 0 if x < 0 else abs(x - ax) + abs(y - ay)
    return float(total)


def realisable(model: SymbolicModel, edge: int, obs: dict, atoms: np.ndarray) -> bool:
    """Whether ``edge`` can be realised as far as the agent can tell: its objects are observable and its guard
    and precondition hold on the perceived atoms (bool (A,))."""
    rows = (*model.edge_args[edge], int(model.edge_target[edge]))
    return observable(obs, rows) and model.applicable(edge, atoms)


def choose_edge(model: SymbolicModel, state: int, obs: dict, atoms: np.ndarray) -> int:
    """The edge to execute in ``state`` (-1: none leaves it): see the module docstring."""
    out = [int(e) for e in model.outgoing(state)]
    if not out:
        return -1
    pool = [e for e in out if realisable(model, e, obs, atoms)]
    pool = pool or [e for e in out if observable(obs, model.edge_args[e])] or out
    best = min(int(model.edge_priority[e]) for e in pool)
    group = [e for e in pool if model.edge_priority[e] == best]
    return min(group, key=lambda e: (distance(obs, model.edge_args[e]), e))


def target_in_front(model: SymbolicModel, edge: int, obs: dict) -> bool:
    """Whether the agent faces what ``edge``'s operator acts on: a cell of its target, or (for operators that
    drop beside the target) a walkable cell edge-adjacent to the target."""
    row = int(model.edge_target[edge])
    if row < 0 or np.asarray(obs["mask"])[row] == 0 or int(obs["objects"][row, 1]) < 0:
        return False
    if not model.edge_beside[edge]:
        return bool(facing_rows(obs)[row])
    agent = np.asarray(obs["agent"])
    fx, fy = agent[:2] + np.asarray(DIR_TO_VEC[int(agent[2]) % 4])
    x, y, w, h = (int(obs["objects"][row, i]) for i in (1, 2, 4, 5))
    gap_x = max(x - fx, fx - (x + max(w, 1) - 1))
    gap_y = max(y - fy, fy - (y + max(h, 1) - 1))
    beside = (gap_x == 1 and gap_y <= 0) or (gap_y == 1 and gap_x <= 0)
    walkable = bool(np.asarray(obs.get("surroundings", np.ones(4)))[0])
    return beside and walkable


def front_mask(
    model: SymbolicModel, edge: int, allowed: np.ndarray | None, mask: np.ndarray | None, in_front: bool
) -> np.ndarray | None:
    """``mask`` (None: ``allowed``, the operator's actions) without interactions while ``edge`` faces a target
    (or a cell beside it) that is not ``in_front``, when the model's interactions act in front only; ``mask``
    unchanged otherwise, or when nothing but interactions would be left."""
    faces = model.edge_face[edge] >= 0 or bool(model.edge_beside[edge])
    if not model.front_interactions or in_front or not faces or allowed is None:
        return mask
    moves = (allowed if mask is None else mask) & ~INTERACTIONS
    return moves if moves.any() else mask


def loop_breaker_mask(allowed: np.ndarray | None, tried: set[int], in_front: bool) -> np.ndarray | None:
    """Legal actions (bool (NUM_ACTIONS,)) once ``tried`` were taken in this observation; ``None`` lets the
    policy choose freely (nothing tried yet, an operator without a mask, or nothing left to try).

    Never the tried actions; while the target is not ``in_front``, no interaction either.
    """
    if allowed is None or not tried:
        return None
    mask = allowed.copy()
    mask[list(tried)] = False
    if not in_front:
        mask &= ~INTERACTIONS
    return mask if mask.any() else None
