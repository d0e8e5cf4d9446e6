"""ABIL's run-time state estimate: the online forward pass of the abduction DP over the grounded FSM."""

from __future__ import annotations

import numpy as np

from minibehavior_abil.learners.abil.facing import facing_cost, facing_rows
from minibehavior_abil.learners.abil.symbolic import SymbolicModel


def descendants(model: SymbolicModel, state: int) -> np.ndarray:
    """bool (S,): the states reachable from ``state`` along the FSM's edges (``state`` included)."""
    seen = np.zeros(model.num_states, dtype=bool)
    seen[state] = True
    frontier = [state]
    while frontier:
        out = model.edges[np.isin(model.edges[:, 0], frontier), 1]
        frontier = [int(s) for s in np.unique(out) if not seen[s]]
        seen[frontier] = True
    return seen


class StateFilter:
    """Online forward pass of the abduction DP: the cheapest FSM state given everything seen so far.

    With ``forward_only`` the filter never moves backwards past an observed effect: once its best state has
    advanced, only that state's descendants remain possible. Plain Viterbi may instead jump back to a path on
    which the effect never happened (say, "nothing opened") when perception later doubts it.
    """

    def __init__(self, model: SymbolicModel, facing_weight: float = 0.0, forward_only: bool = False) -> None:
        self.model, self.facing_weight, self.forward_only = model, facing_weight, forward_only
        self.cost: np.ndarray | None = None  # one filter per episode: the agent makes a new one at reset
        self._reach: dict[int, np.ndarray] = {}  # forward_only: state -> its descendants

    def update(
        self,
        state_cost: np.ndarray,
        last_action: int | None,
        obs: dict | None = None,
        now: dict | None = None,
    ) -> int:
        """Add one step's per-state cost (S,) after taking ``last_action``; return the current best state.

        ``obs`` is the observation the action was chosen in (the previous one), ``now`` the one it led to, for
        the facing evidence (``reach`` edges are judged on ``now``).
        """
        model = self.model
        if self.cost is None or last_action is None:
            cost = np.full(model.num_states, np.inf)
            cost[list(model.initial)] = 0.0
        else:
            cost = self.cost.copy()  # staying is always allowed
            allowed = model.edge_actions[:, last_action]
            if allowed.any():
                src, dst = model.edges[allowed, 0], model.edges[allowed, 1]
                extra = 0.0
                if obs is not None and self.facing_weight:
                    after = None if now is None else facing_rows(now)
                    extra = facing_cost(model, facing_rows(obs), self.facing_weight, after)[allowed]
                np.minimum.at(cost, dst, self.cost[src] + extra)
        self.cost = cost + state_cost
        # Keep costs bounded: only differences matter.
        finite = np.isfinite(self.cost)
        self.cost[finite] -= self.cost[finite].min()
        best = int(np.argmin(self.cost))
        if self.forward_only:
            if best not in self._reach:
                self._reach[best] = descendants(model, best)
            self.cost[~self._reach[best]] = np.inf
        return best
