"""Exact abduction by enumerating every path: the reference the dynamic programme is checked (and, in
``benchmarks/abduction_speed.py``, timed) against. Exponential in the horizon, so for tiny FSMs only.

It shares no code with :mod:`minibehavior_abil.learners.abil.abduction` beyond the result type, so a bug in the
DP's preparation of the problem cannot hide in both.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

from minibehavior_abil.learners.abil.abduction import AbductionError, AbductionResult


def brute_force_abduce(
    cost: np.ndarray,
    edges: Sequence[tuple[int, int]],
    edge_allowed: np.ndarray,
    initial: Sequence[int],
    accepting: Sequence[int],
    edge_cost: np.ndarray | None = None,
) -> AbductionResult:
    """The cheapest path, with :func:`~minibehavior_abil.learners.abil.abduction.abduce`'s contract, found by
    depth-first enumeration of every path from every initial state (valid problems only: no shape checks)."""
    cost = np.asarray(cost, dtype=np.float64)
    edge_list = [(int(a), int(b)) for a, b in np.asarray(edges, dtype=np.int64).reshape(-1, 2)]
    # A forbidden edge costs +inf at that step, so it never extends a finite path.
    step_cost = np.zeros((cost.shape[0] - 1, len(edge_list))) if edge_cost is None else edge_cost
    step_cost = np.where(
        np.asarray(edge_allowed, dtype=bool), np.asarray(step_cost, dtype=np.float64), np.inf
    )
    acc = {int(a) for a in accepting}
    best: AbductionResult | None = None
    for start in sorted({int(s) for s in initial}):
        stack = [(start, [start], [], float(cost[0, start]))]
        while stack:
            state, states, fired, total = stack.pop()
            t = len(states) - 1
            if t == cost.shape[0] - 1:
                if state in acc and np.isfinite(total) and (best is None or total < best.total_cost):
                    best = AbductionResult(np.array(states), np.array(fired, dtype=np.int64), total)
                continue
            moves = itertools.chain(
                [(-1, state)], ((e, b) for e, (a, b) in enumerate(edge_list) if a == state)
            )
            for e, nxt in moves:
                step = 0.0 if e < 0 else float(step_cost[t, e])
                if np.isfinite(step):
                    stack.append((nxt, [*states, nxt], [*fired, e], total + step + float(cost[t + 1, nxt])))
    if best is None:
        raise AbductionError("no consistent path (brute force)")
    return best
