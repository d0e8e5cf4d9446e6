"""The symbolic side of ABIL: a task's grounded FSM as arrays, and an online state filter.

:class:`SymbolicModel` turns the knowledge base grounded on one task variant into what the learner needs:
the atoms perception predicts (as ``(predicate, row, row)`` index triples), each FSM state's truth assignment,
the edges with the primitive actions that can make them fire, and each operator's allowed actions. The
:class:`StateFilter` tracks the most likely FSM state online from perception's probabilities and the actions
taken, with the same costs and transitions as abduction (a forward Viterbi pass).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from minibehavior_abil.env.actions import Action
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY

PREDICATES: tuple[str, ...] = tuple(PREDICATE_ARITY)
"""Mini-BEHAVIOR's predicates in perception-head order (a model's own are ``SymbolicModel.predicates``)."""
NUM_ACTIONS = len(Action)
Check = Callable[[Callable[[tuple[str, ...]], bool]], bool]
"""A compiled ground condition: ``check(holds) -> bool`` for ``holds(atom) -> bool``."""
REACH = "reach"
"""The ``execute`` mode whose operator's effect appears with the move that makes the agent face its object."""
BESIDE = "face_free_floor_next_to"
"""The ``execute`` mode whose operator faces a free floor cell next to its target (not the target itself)."""


@dataclass(frozen=True)
class SymbolicModel:
    """A grounded FSM in array form, for one task variant (its object rows)."""

    atoms: tuple[tuple[str, ...], ...]
    atom_index: np.ndarray  # (A, 3) int64: predicate index, row of arg0 (-1), row of arg1 (-1)
    truth: np.ndarray  # (S, A) bool
    edges: np.ndarray  # (E, 2) int64: src, dst
    edge_actions: np.ndarray  # (E, NUM_ACTIONS) bool: which primitive makes the edge fire
    edge_operator: tuple[str, ...]
    edge_args: tuple[tuple[int, ...], ...]  # row indices of the operator's arguments
    edge_priority: np.ndarray  # (E,) int: knowledge-base edge order (lower first)
    edge_face: np.ndarray  # (E,) int: row of the object the operator must face when it fires (-1: none)
    edge_target: np.ndarray  # (E,) int: row of the operator's target (the object faced, or stood beside)
    edge_beside: np.ndarray  # (E,) bool: the operator faces a free floor cell next to its target
    edge_check: tuple[Check, ...]  # per edge: its ``if`` guard and its operator's precondition
    initial: tuple[int, ...]
    accepting: tuple[int, ...]
    operator_actions: dict[str, np.ndarray]  # operator -> (NUM_ACTIONS,) bool
    state_of: dict[frozenset, int]
    predicates: tuple[str, ...] = PREDICATES  # the KB domain's vocabulary, in perception-head order
    predicate_arity: tuple[int, ...] = tuple(PREDICATE_ARITY.values())
    state_prior: np.ndarray | None = None  # (S,) abduction's prior cost per state (static atoms; None: zeros)
    static_atoms: np.ndarray | None = None  # (A,) bool: atoms of the domain's static predicates (None: none)
    static_predicates: tuple[str, ...] = ()  # the domain's static predicates
    same_category: bool = False  # perception's pair head reads "same category" (the domain's symbols say)
    category_factors: tuple[tuple[int, ...], ...] = ()  # ... and "same factor value" per table (colour)
    front_interactions: bool = False  # interactions act on the front cell only (the domain's symbols say)
    edge_reach: np.ndarray | None = None  # (E,) int: row the agent faces *after* the edge fires (-1: none)

    def prior(self) -> np.ndarray:
        """(S,) the prior cost of every state (zeros unless the domain declares static predicates)."""
        return np.zeros(self.num_states) if self.state_prior is None else self.state_prior

    @property
    def num_states(self) -> int:
        """Number of grounded FSM states."""
        return int(self.truth.shape[0])

    def outgoing(self, state: int) -> np.ndarray:
        """Indices of the edges leaving ``state``, in priority order."""
        out = np.flatnonzero(self.edges[:, 0] == state)
        return out[np.argsort(self.edge_priority[out], kind="stable")]

    def atom_truth(self, facts) -> np.ndarray:
        """bool (A,): which of the model's atoms are in ``facts`` (privileged: oracle and diagnostics only)."""
        return np.array([atom in facts for atom in self.atoms], dtype=bool)

    def believed(self, state: int, perceived: np.ndarray) -> np.ndarray:
        """bool (A,): the perceived atoms, with static ones (fixed for an episode) read from ``state`` instead.

        The state filter weighs a static atom over every step seen so far (and its prior), so its belief is
        steadier than one frame's threshold; a domain without static predicates gets ``perceived`` back.
        """
        if self.static_atoms is None or not self.static_atoms.any():
            return perceived
        return np.where(self.static_atoms, self.truth[state], perceived)

    def applicable(self, edge: int, atoms: np.ndarray) -> bool:
        """Whether ``edge``'s guard and precondition hold when exactly the ``atoms`` (bool (A,)) are true."""
        true = {self.atoms[i] for i in np.flatnonzero(atoms)}
        return bool(self.edge_check[edge](true.__contains__))

    def state_from_facts(self, facts) -> int | None:
        """The FSM state whose truth matches the true atoms (oracle use), if any."""
        return self.state_of.get(frozenset(atom for atom in self.atoms if atom in facts))


def build_symbolic_model(kb, spec) -> SymbolicModel:
    """Ground ``kb`` on ``spec`` (one task variant) and pack it into arrays."""
    from minibehavior_abil.spec.fsm.machine import ground_fsm

    ground = ground_fsm(kb, spec)
    rows = {name: i for i, (name, _) in enumerate(spec.instances())}
    atoms = tuple(tuple(a) for a in ground.atoms)
    predicates = tuple(kb.domain.predicates)
    return SymbolicModel(
        atoms=atoms,
        atom_index=_atom_index(atoms, predicates, rows),
        truth=np.asarray(ground.truth, dtype=bool),
        **_edge_fields(kb, ground, spec, rows),
        initial=tuple(ground.initial_states),
        accepting=tuple(ground.accepting_states),
        operator_actions=_operator_actions(kb),
        state_of={frozenset(s): i for i, s in enumerate(ground.states)},
        predicates=predicates,
        predicate_arity=tuple(len(kb.domain.predicates[p]) for p in predicates),
        state_prior=np.asarray(ground.state_prior, dtype=np.float64),
        static_atoms=np.array([a[0] in kb.domain.static for a in atoms], dtype=bool),
        static_predicates=tuple(p for p in predicates if p in kb.domain.static),
        same_category=bool(getattr(kb.domain.symbols, "same_category_pairs", False)),
        category_factors=tuple(getattr(kb.domain.symbols, "category_factors", ())),
        front_interactions=bool(getattr(kb.domain.symbols, "interactions_act_in_front", False)),
    )


def _atom_index(
    atoms: tuple[tuple[str, ...], ...], predicates: tuple[str, ...], rows: dict[str, int]
) -> np.ndarray:
    """(A, 3) int64: each atom's predicate index and the rows of its arguments (-1 where it has fewer)."""
    return np.array(
        [
            [predicates.index(a[0]), rows[a[1]] if len(a) > 1 else -1, rows[a[2]] if len(a) > 2 else -1]
            for a in atoms
        ],
        dtype=np.int64,
    ).reshape(-1, 3)


def _edge_fields(kb, ground, spec, rows: dict[str, int]) -> dict[str, Any]:
    """The ``edge_*`` fields of :class:`SymbolicModel`, one entry per grounded edge."""
    edge_actions = np.zeros((len(ground.edges), NUM_ACTIONS), dtype=bool)
    for i, edge in enumerate(ground.edges):
        edge_actions[i, list(edge.effect_actions)] = True
    return {
        "edges": np.array([[e.src, e.dst] for e in ground.edges], dtype=np.int64).reshape(-1, 2),
        "edge_actions": edge_actions,
        "edge_operator": tuple(e.operator for e in ground.edges),
        "edge_args": tuple(tuple(rows[a] for a in e.args) for e in ground.edges),
        "edge_priority": np.array([e.lifted for e in ground.edges], dtype=np.int64),
        "edge_face": np.array(
            [_faced_row(kb.edges[e.lifted], e, rows) for e in ground.edges], dtype=np.int64
        ),
        "edge_target": np.array(
            [rows[dict(e.binding)[kb.edges[e.lifted].execute.var]] for e in ground.edges], dtype=np.int64
        ),
        "edge_reach": np.array(
            [_reached_row(kb.edges[e.lifted], e, rows) for e in ground.edges], dtype=np.int64
        ),
        "edge_beside": np.array(
            [kb.edges[e.lifted].execute.mode == BESIDE for e in ground.edges], dtype=bool
        ),
        "edge_check": tuple(_edge_check(kb.edges[e.lifted], e, spec) for e in ground.edges),
    }


def _operator_actions(kb) -> dict[str, np.ndarray]:
    """Operator -> (NUM_ACTIONS,) bool: the actions its head may choose.

    The task may restrict an operator's actions on some of its edges; the operator's one head allows their union.
    """
    operator_actions: dict[str, np.ndarray] = {}
    for edge in kb.edges:
        mask = operator_actions.setdefault(edge.operator, np.zeros(NUM_ACTIONS, dtype=bool))
        mask[list(edge.actions)] = True
    return operator_actions


def _edge_check(lifted, edge, spec) -> Check:
    """The grounded ``if`` guard and operator precondition of one grounded edge, compiled."""
    binding, by_category = dict(edge.binding), spec.objects_by_category()
    parts = [
        logic.compile_formula(logic.ground(logic.substitute(expr, binding), by_category))
        for expr in (lifted.guard, lifted.pre)
        if expr is not None
    ]
    return lambda holds: all(part(holds) for part in parts)


def _faced_row(lifted, edge, rows: dict[str, int]) -> int:
    """Row of the object the agent faces when this grounded edge fires (``face`` operators only)."""
    if lifted.execute.mode != "face":
        return -1
    name = dict(edge.binding).get(lifted.execute.var)
    return rows.get(name, -1) if name is not None else -1


def _reached_row(lifted, edge, rows: dict[str, int]) -> int:
    """Row of the object the agent faces right after this grounded edge fires (``reach`` operators only).

    A ``reach`` operator's effect appears with the move that makes the agent face its object, so the evidence
    is the observation *after* the action, not the one it was chosen in (as for ``face`` operators).
    """
    if lifted.execute.mode != REACH:
        return -1
    name = dict(edge.binding).get(lifted.execute.var)
    return rows.get(name, -1) if name is not None else -1


def facing_rows(obs: dict) -> np.ndarray:
    """bool (..., N): which object rows cover the cell the agent faces, from the observation alone."""
    objects, agent = np.asarray(obs["objects"]), np.asarray(obs["agent"])
    step = np.array([(1, 0), (0, 1), (-1, 0), (0, -1)])[agent[..., 2] % 4]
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
