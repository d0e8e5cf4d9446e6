"""The symbolic side of ABIL: a task's grounded FSM as arrays.

:class:`SymbolicModel` turns the knowledge base grounded on one task variant into what the learner needs:
the atoms perception predicts (as ``(predicate, row, row)`` index triples), each FSM state's truth assignment,
the edges with the primitive actions that can make them fire, and each operator's allowed actions. The
run-time :class:`~.state_filter.StateFilter` tracks the most likely FSM state on it online, from perception's
probabilities and the actions taken, with the same costs and transitions as abduction (a forward Viterbi pass).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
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
    labels: Mapping[str, str] | None = None  # observed grounding: instance -> the env's name (for the facts)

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
        if self.labels is not None:
            named = self.labels
            return np.array(
                [tuple(named.get(a, a) for a in atom) in facts for atom in self.atoms], dtype=bool
            )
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
        truth = self.atom_truth(facts)
        return self.state_of.get(
            frozenset(atom for atom, true in zip(self.atoms, truth, strict=True) if true)
        )


def build_symbolic_model(
    kb, spec, rows: Mapping[str, int] | None = None, labels: Mapping[str, str] | None = None
) -> SymbolicModel:
    """Ground ``kb`` on ``spec`` (one task variant) and pack it into arrays.

    ``rows`` maps each instance to its observation row (default: ``spec.instances()`` order, the declared
    instances; observed grounding passes the rows the observation shows, :mod:`.observed`, and ``labels``,
    the environment's name of each, with which :meth:`SymbolicModel.atom_truth` reads the true facts).
    """
    from minibehavior_abil.spec.fsm.machine import ground_fsm

    ground = ground_fsm(kb, spec)
    if rows is None:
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
        labels=labels,
    )


def _atom_index(
    atoms: tuple[tuple[str, ...], ...], predicates: tuple[str, ...], rows: Mapping[str, int]
) -> np.ndarray:
    """(A, 3) int64: each atom's predicate index and the rows of its arguments (-1 where it has fewer)."""
    return np.array(
        [
            [predicates.index(a[0]), rows[a[1]] if len(a) > 1 else -1, rows[a[2]] if len(a) > 2 else -1]
            for a in atoms
        ],
        dtype=np.int64,
    ).reshape(-1, 3)


def _edge_fields(kb, ground, spec, rows: Mapping[str, int]) -> dict[str, Any]:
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


def _faced_row(lifted, edge, rows: Mapping[str, int]) -> int:
    """Row of the object the agent faces when this grounded edge fires (``face`` operators only)."""
    if lifted.execute.mode != "face":
        return -1
    name = dict(edge.binding).get(lifted.execute.var)
    return rows.get(name, -1) if name is not None else -1


def _reached_row(lifted, edge, rows: Mapping[str, int]) -> int:
    """Row of the object the agent faces right after this grounded edge fires (``reach`` operators only).

    A ``reach`` operator's effect appears with the move that makes the agent face its object, so the evidence
    is the observation *after* the action, not the one it was chosen in (as for ``face`` operators).
    """
    if lifted.execute.mode != REACH:
        return -1
    name = dict(edge.binding).get(lifted.execute.var)
    return rows.get(name, -1) if name is not None else -1
