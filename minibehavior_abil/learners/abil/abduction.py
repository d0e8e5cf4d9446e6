"""Exact abduction: the cheapest FSM-consistent state sequence for a demonstration, by dynamic programming.

Given a per-step cost of being in each grounded FSM state (e.g. the squared distance between the perception's
atom probabilities and the state's truth assignment, :func:`cost_from_probabilities`), find

    argmin over paths  sum_t cost[t, state_t] + sum_t edge_cost[t, fired_t]

among paths that start in an initial state, end in an accepting state, and at each step either stay (free) or
fire one edge that ``edge_allowed`` permits there (the demonstrated primitive action is the evidence). This is
Viterbi over time x states in O(T * (S + E)), vectorised over states and edges at every step.

Tie-breaking (deterministic): at each step and state, staying beats firing an edge of equal cost, and among
edges of equal cost the lowest edge index wins; among accepting end states of equal cost the lowest state
index wins.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


class AbductionError(ValueError):
    """No path from an initial to an accepting state is consistent with the evidence."""


@dataclass(frozen=True)
class AbductionResult:
    """An optimal path: ``states`` (T,) state indices, ``fired`` (T-1,) edge index or -1 (stayed), its cost."""

    states: np.ndarray
    fired: np.ndarray
    total_cost: float


def _validate(
    cost: np.ndarray,
    edges: Sequence[tuple[int, int]],
    edge_allowed: np.ndarray,
    initial: Sequence[int],
    accepting: Sequence[int],
    edge_cost: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Check shapes and indices; return (cost, src, dst, step_cost, initial) as arrays.

    ``step_cost`` is ``edge_cost`` (zeros if None) with +inf where ``edge_allowed`` forbids the edge, so that
    the DP needs no separate mask.
    """
    cost = _checked_cost(cost)
    t, s = cost.shape
    src, dst = _checked_edges(edges, s)
    step_cost = _checked_step_cost(edge_allowed, edge_cost, (t - 1, len(src)))
    _check_states("initial", initial, s)
    _check_states("accepting", accepting, s)
    return cost, src, dst, step_cost, np.unique(np.asarray(initial, dtype=np.int64))


def _checked_cost(cost: np.ndarray) -> np.ndarray:
    """``cost`` as float64 (T, S), T and S >= 1, without NaN or -inf (+inf forbids a state)."""
    cost = np.asarray(cost, dtype=np.float64)
    if cost.ndim != 2 or cost.shape[0] < 1 or cost.shape[1] < 1:
        raise ValueError(f"cost must be (T, S) with T, S >= 1, got shape {cost.shape}")
    if np.isnan(cost).any() or (cost == -np.inf).any():
        raise ValueError("cost contains NaN or -inf")
    return cost


def _checked_edges(edges: Sequence[tuple[int, int]], states: int) -> tuple[np.ndarray, np.ndarray]:
    """The (src, dst) index arrays of ``edges``: state indices, no self-loops (staying is implicit)."""
    edge_arr = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    src, dst = edge_arr[:, 0], edge_arr[:, 1]
    if ((edge_arr < 0) | (edge_arr >= states)).any():
        raise ValueError(f"edge endpoints must be state indices in [0, {states})")
    if (src == dst).any():
        raise ValueError(
            f"self-loop edges are not allowed (staying is implicit): {np.flatnonzero(src == dst)}"
        )
    return src, dst


def _checked_step_cost(
    edge_allowed: np.ndarray, edge_cost: np.ndarray | None, shape: tuple[int, int]
) -> np.ndarray:
    """(T-1, E) cost of firing each edge at each step: ``edge_cost`` (or 0) where allowed, +inf elsewhere."""
    allowed = np.asarray(edge_allowed, dtype=bool)
    if allowed.shape != shape:
        raise ValueError(f"edge_allowed must have shape (T-1, E) = {shape}, got {allowed.shape}")
    step_cost = np.zeros(allowed.shape) if edge_cost is None else np.asarray(edge_cost, dtype=np.float64)
    if step_cost.shape != allowed.shape or np.isnan(step_cost).any() or (step_cost == -np.inf).any():
        raise ValueError(
            f"edge_cost must be finite-or-+inf with shape {allowed.shape}, got {step_cost.shape}"
        )
    return np.where(allowed, step_cost, np.inf)


def _check_states(name: str, indices: Sequence[int], states: int) -> None:
    """``indices`` (the initial or accepting states) must be a non-empty list of state indices."""
    arr = np.asarray(indices, dtype=np.int64)
    if arr.size == 0 or ((arr < 0) | (arr >= states)).any():
        raise ValueError(
            f"{name} must be a non-empty list of state indices in [0, {states}), got {list(indices)}"
        )


def abduce(
    cost: np.ndarray,
    edges: Sequence[tuple[int, int]],
    edge_allowed: np.ndarray,
    initial: Sequence[int],
    accepting: Sequence[int],
    edge_cost: np.ndarray | None = None,
) -> AbductionResult:
    """Minimum-cost FSM-consistent path (Viterbi); see the module docstring for the objective and ties.

    Args:
        cost: (T, S) cost of being in state s at step t (+inf forbids it).
        edges: E pairs (src, dst) of state indices, src != dst; parallel edges are allowed.
        edge_allowed: bool (T-1, E): edge e may fire between step t and t + 1.
        initial: states the path may start in.
        accepting: states the path may end in.
        edge_cost: optional (T-1, E) cost added when edge e fires between t and t + 1.

    Returns:
        The optimal :class:`AbductionResult`.

    Raises:
        AbductionError: if no consistent path has finite cost.
        ValueError: on malformed inputs.

    >>> r = abduce(np.array([[0., 1.], [1., 0.], [1., 0.]]), [(0, 1)], np.array([[True], [True]]), [0], [1])
    >>> r.states.tolist(), r.fired.tolist(), r.total_cost
    ([0, 1, 1], [0, -1], 0.0)
    """
    cost, src, dst, step_cost, init = _validate(cost, edges, edge_allowed, initial, accepting, edge_cost)
    best, back = _forward(cost, src, dst, step_cost, init)
    end = _best_end(best, accepting, init, len(cost))
    states, fired = _backtrack(back, src, end)
    return AbductionResult(states=states, fired=fired, total_cost=float(best[end]))


def _forward(
    cost: np.ndarray, src: np.ndarray, dst: np.ndarray, step_cost: np.ndarray, init: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The Viterbi forward pass: the (S,) cost of the best path ending in each state at the last step, and
    ``back`` (T-1, S): the edge used to enter each state at step t + 1 on its best path (-1: stayed)."""
    t_len, s_len = cost.shape
    best = np.full(s_len, np.inf)
    best[init] = cost[0, init]
    back = np.full((t_len - 1, s_len), -1, dtype=np.int64)
    for t in range(t_len - 1):
        if not np.isfinite(best).any():
            raise AbductionError(f"no consistent path: no state is reachable at step {t} of {t_len}")
        arrive, first = _best_arrivals(best, src, dst, step_cost[t])
        fire = arrive < best  # strict: staying wins ties
        back[t] = np.where(fire, first, -1)
        best = np.where(fire, arrive, best) + cost[t + 1]
    return best, back


def _best_arrivals(
    best: np.ndarray, src: np.ndarray, dst: np.ndarray, step_cost: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per state, the cheapest cost of arriving by an edge this step and the lowest edge index achieving it
    (E where no edge arrives), vectorised over edges."""
    s_len, e_len = len(best), len(src)
    cand = best[src] + step_cost  # (E,) cost of arriving at dst[e] via e
    arrive = np.full(s_len, np.inf)
    np.minimum.at(arrive, dst, cand)
    hit = np.isfinite(cand) & (cand == arrive[dst])
    first = np.full(s_len, e_len, dtype=np.int64)
    np.minimum.at(first, dst[hit], np.flatnonzero(hit))  # lowest edge index among the best
    return arrive, first


def _best_end(best: np.ndarray, accepting: Sequence[int], init: np.ndarray, t_len: int) -> int:
    """The cheapest accepting state at the last step (lowest index on ties); raises if none is reachable."""
    acc = np.unique(np.asarray(accepting, dtype=np.int64))
    end = int(acc[np.argmin(best[acc])])
    if not np.isfinite(best[end]):
        raise AbductionError(
            f"no consistent path from initial states {init.tolist()} to accepting states {acc.tolist()} "
            f"over {t_len} steps with the allowed edges"
        )
    return end


def _backtrack(back: np.ndarray, src: np.ndarray, end: int) -> tuple[np.ndarray, np.ndarray]:
    """The optimal (states (T,), fired (T-1,)) ending in ``end``, followed back through ``back``."""
    t_len = len(back) + 1
    states = np.empty(t_len, dtype=np.int64)
    fired = np.full(t_len - 1, -1, dtype=np.int64)
    states[-1] = end
    for t in range(t_len - 2, -1, -1):
        fired[t] = back[t, states[t + 1]]
        states[t] = src[fired[t]] if fired[t] >= 0 else states[t + 1]
    return states, fired


def path_cost(
    cost: np.ndarray, states: np.ndarray, fired: np.ndarray, edge_cost: np.ndarray | None = None
) -> float:
    """Total cost of a given path (state costs plus the costs of the fired edges)."""
    cost = np.asarray(cost, dtype=np.float64)
    total = float(cost[np.arange(len(states)), states].sum())
    if edge_cost is not None:
        steps = np.flatnonzero(fired >= 0)
        total += float(np.asarray(edge_cost, dtype=np.float64)[steps, fired[steps]].sum())
    return total


def cost_from_probabilities(probs: np.ndarray, state_truth: np.ndarray, atom_mask: np.ndarray) -> np.ndarray:
    """Squared distance between atom probabilities and each state's truth, over the atoms it constrains.

    Args:
        probs: (T, A) perception probabilities of A ground atoms.
        state_truth: bool (S, A) truth value each state assigns to each atom.
        atom_mask: bool (S, A) atoms each state constrains (others do not count).

    Returns:
        cost (T, S) with ``cost[t, s] = sum_a mask[s, a] * (probs[t, a] - truth[s, a]) ** 2``.

    >>> c = cost_from_probabilities(np.array([[0.9, 0.2]]), np.array([[1, 0], [0, 1]], bool), np.ones((2, 2), bool))
    >>> np.round(c, 6).tolist()
    [[0.05, 1.45]]
    """
    probs = np.asarray(probs, dtype=np.float64)
    truth = np.asarray(state_truth, dtype=np.float64)
    mask = np.asarray(atom_mask, dtype=np.float64)
    if probs.ndim != 2 or truth.shape != mask.shape or truth.ndim != 2 or truth.shape[1] != probs.shape[1]:
        raise ValueError(
            f"shapes must be probs (T, A), truth and mask (S, A); got {probs.shape}, {truth.shape}"
        )
    # (p - z)^2 summed under the mask, expanded: no (T, S, A) intermediate.
    cost = (probs**2) @ mask.T - 2.0 * probs @ (mask * truth).T + (mask * truth**2).sum(1)
    return np.maximum(cost, 0.0)


def edge_allowed_from_actions(actions: np.ndarray, edge_actions: np.ndarray) -> np.ndarray:
    """Edges permitted by the demonstrated actions: bool (T-1, E) from actions (T-1,) and (E, num_actions).

    ``edge_actions[e, a]`` says whether primitive ``a`` can make edge ``e`` fire (e.g. the operator's
    completing primitive: ``toggle`` for ``toggle_on``).

    >>> edge_allowed_from_actions(np.array([2, 3]), np.array([[False, False, False, True]])).tolist()
    [[False], [True]]
    """
    return np.asarray(edge_actions, dtype=bool)[:, np.asarray(actions, dtype=np.int64)].T
