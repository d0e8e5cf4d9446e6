"""The grounded FSM of one (task, variant) as data: its states, edges, truth matrix and the queries on them.

:func:`minibehavior_abil.spec.fsm.machine.ground_fsm` builds it from a knowledge base (the states are the
symbolic states reached from the initial ones, see that module's docstring); :func:`~.machine.follow` follows
a fact sequence through it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from minibehavior_abil.spec.vocabulary import ACTION_NAMES

Fact = tuple[str, ...]
State = frozenset[Fact]


@dataclass(frozen=True)
class GroundEdge:
    """One grounded edge ``src -> dst`` (state indices); fires on one of ``effect_actions`` (action indices).

    ``args`` are the operator's arguments (object names), ``binding`` every edge variable's object and
    ``lifted`` the index of the KB edge it grounds.
    """

    src: int
    dst: int
    operator: str
    args: tuple[str, ...]
    effect_actions: frozenset[int]
    lifted: int = -1
    binding: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True, eq=False)
class GroundFsm:
    """The grounded FSM of one (task, variant); see the module docstring. Build with :func:`ground_fsm`."""

    task: str
    variant: str
    atoms: tuple[Fact, ...]
    states: tuple[State, ...]
    node_names: tuple[str, ...]
    node_of_state: tuple[str, ...]
    edges: tuple[GroundEdge, ...]
    initial_states: tuple[int, ...]
    accepting_states: tuple[int, ...]
    classifier: Callable[[State], str | None] | None = field(default=None, repr=False)
    prior_costs: dict[str, float] = field(default_factory=dict, repr=False)
    state_prior: np.ndarray = field(init=False, repr=False)
    """(S,) abduction's prior cost of each state: the domain's ``static`` cost of every true atom (zeros when
    the domain declares none)."""
    truth: np.ndarray = field(init=False, repr=False)
    _atomset: frozenset[Fact] = field(init=False, repr=False)
    _index: dict[State, int] = field(init=False, repr=False)
    _out: tuple[tuple[int, ...], ...] = field(init=False, repr=False)
    _between: dict[tuple[int, int], tuple[int, ...]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        column = {a: i for i, a in enumerate(self.atoms)}
        truth = np.zeros((len(self.states), len(self.atoms)), dtype=bool)
        for s, state in enumerate(self.states):
            truth[s, [column[a] for a in state]] = True
        truth.setflags(write=False)
        out: list[list[int]] = [[] for _ in self.states]
        between: dict[tuple[int, int], list[int]] = {}
        for e, edge in enumerate(self.edges):
            out[edge.src].append(e)
            between.setdefault((edge.src, edge.dst), []).append(e)
        static = np.array([self.prior_costs.get(a[0], 0.0) for a in self.atoms], dtype=np.float64)
        prior = truth.astype(np.float64) @ static if len(self.atoms) else np.zeros(len(self.states))
        prior.setflags(write=False)
        for name, value in (
            ("state_prior", prior),
            ("truth", truth),
            ("_atomset", frozenset(self.atoms)),
            ("_index", {s: i for i, s in enumerate(self.states)}),
            ("_out", tuple(map(tuple, out))),
            ("_between", {k: tuple(v) for k, v in between.items()}),
        ):
            object.__setattr__(self, name, value)

    # ------------------------------------------------------------------------------------------ queries
    def symbolic_state(self, facts: Iterable[Fact]) -> State:
        """The true facts projected onto the tracked atoms."""
        return self._atomset.intersection(facts)

    def state_of(self, facts: Iterable[Fact]) -> int | None:
        """Index of the symbolic state of ``facts``, or ``None`` if it is not a state of the FSM."""
        return self._index.get(self.symbolic_state(facts))

    def index_of(self, state: State) -> int | None:
        """Index of a symbolic state (already projected), or ``None``."""
        return self._index.get(state)

    def classify(self, facts: Iterable[Fact]) -> str | None:
        """The FSM node of ``facts`` (also for symbolic states outside the grounded space)."""
        state = self.symbolic_state(facts)
        index = self._index.get(state)
        if index is not None:
            return self.node_of_state[index]
        return self.classifier(state) if self.classifier is not None else None

    def enabled_edges(self, state: int) -> list[GroundEdge]:
        """The edges leaving ``state``, in priority order (KB edge order, then binding order)."""
        return [self.edges[e] for e in self._out[state]]

    def out_edge_indices(self, state: int) -> tuple[int, ...]:
        """Indices of the edges leaving ``state``, in priority order."""
        return self._out[state]

    def edges_between(self, src: int, dst: int) -> tuple[int, ...]:
        """Indices of the edges ``src -> dst`` (priority order)."""
        return self._between.get((src, dst), ())

    def edge_pairs(self) -> list[tuple[int, int]]:
        """``(src, dst)`` of every edge (the abduction's ``edges`` argument)."""
        return [(e.src, e.dst) for e in self.edges]

    def edge_action_matrix(self, num_actions: int = len(ACTION_NAMES)) -> np.ndarray:
        """bool ``(E, num_actions)``: primitive ``a`` can make edge ``e`` fire."""
        out = np.zeros((len(self.edges), num_actions), dtype=bool)
        for e, edge in enumerate(self.edges):
            out[e, sorted(edge.effect_actions)] = True
        return out
