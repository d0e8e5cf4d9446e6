"""Grounding a knowledge base for one (task, variant): the finite symbolic state space and its edges.

A *symbolic state* is the set of tracked ground atoms that are true (the projection of the world's facts onto
the KB's atoms). Starting from every initial state (:mod:`minibehavior_abil.spec.fsm.initial`), breadth-first
search applies every grounded edge whose source node, ``if`` guard and operator precondition hold, giving
``states``, ``edges`` (``src -> dst``; edges that change nothing are dropped) and the truth matrix. Grounding
also checks the KB: every reached state belongs to a node, each edge lands in one of its ``to`` nodes, an
accepting state is reachable, every accepting state satisfies the task goal, and no state is a dead end.

Trace semantics (:func:`follow`, the ground truth abduction must recover): step ``t`` is in the symbolic state
of ``facts[t]``; between ``t`` and ``t + 1`` the state either stays (no edge, ``-1``) or exactly one grounded
edge ``s_t -> s_{t+1}`` fires; with ``actions``, only an edge whose ``effect_actions`` contain ``actions[t]``.
A sequence *leaves* the FSM at the first step whose state is not in the FSM (step 0: not an initial state) or
whose change no permitted edge explains. Among several edges explaining a change the first is reported.

>>> fsm = load_fsm("installing_a_printer")
>>> len(fsm.atoms), len(fsm.states), fsm.node_of_state[fsm.initial_states[0]]
(4, 6, 'find')
>>> trace = follow(load_fsm("opening_packages", "n1"), [set(), set(), {("open", "package_0")}])
>>> trace.fired_edges, trace.bindings, trace.left_at, trace.accepted
((-1, 0), (None, ('package_0',)), None, True)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.fsm import ground as fsm_ground
from minibehavior_abil.spec.fsm.initial import InitialStateError
from minibehavior_abil.spec.fsm.model import Fact, GroundEdge, GroundFsm
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.knowledge.domain import Domain
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase, load_knowledge, parse_knowledge_file
from minibehavior_abil.spec.task import TaskSpec


def ground_fsm(kb: KnowledgeBase, spec: TaskSpec) -> GroundFsm:
    """Ground ``kb`` for the variant ``spec`` and check it (raises SpecError naming the KB file and key).

    The initial states come from the KB's suite symbols (``kb.domain.symbols``, built with the catalog the KB
    was parsed with), filtered by the KB's ``init`` conditions.
    """
    if spec.key != kb.task:
        raise kb.fail(f"this knowledge base is for {kb.task!r}, not {spec.key!r}", ("task",))
    atoms = fsm_ground.ground_atoms(kb, spec)
    tracked = frozenset(atoms)
    fsm_ground.check_goal_tracked(kb, spec, tracked)
    try:
        starts = kb.domain.symbols.initial_states(spec, atoms)
    except InitialStateError as exc:
        raise kb.fail(f"variant {spec.variant!r}: {exc}", ("predicates",)) from None
    goal = logic.compile_formula(spec.grounded_goal())
    starts = [state for state in starts if not goal(state.__contains__)]  # the sampler resamples those
    starts = fsm_ground.satisfying(kb, spec, starts)
    if not starts:
        raise kb.fail(f"variant {spec.variant!r}: the goal holds in every initial state", ("predicates",))
    classify = fsm_ground.classifier(kb, spec)
    found = fsm_ground.search(kb, spec, starts, fsm_ground.rules(kb, spec, tracked), classify)
    index = {state: i for i, state in enumerate(found.states)}
    initial = list(dict.fromkeys(index[s] for s in starts))
    accepting = fsm_ground.check_search(kb, spec, found, initial)
    return GroundFsm(
        spec.key,
        spec.variant,
        atoms,
        tuple(found.states),
        kb.node_names,
        tuple(found.nodes),
        _ground_edges(found),
        tuple(initial),
        tuple(accepting),
        classify,
        dict(kb.domain.static),
    )


def _ground_edges(found: fsm_ground.Search) -> tuple[GroundEdge, ...]:
    """The search's transitions as edges between state indices, with the operator's objects."""
    return tuple(
        GroundEdge(
            src,
            dst,
            rule.edge.operator,
            rule.objects[: rule.edge.arity],
            frozenset(rule.edge.effect_actions),
            rule.edge.index,
            tuple((var, obj) for (var, _), obj in zip(rule.edge.args, rule.objects, strict=True)),
        )
        for src, dst, rule in found.transitions
    )


def check_knowledge_file(
    path: str | Path, text: str | None = None, catalog: Catalog | None = None
) -> KnowledgeBase | Domain:
    """Parse a knowledge file (see ``parse_knowledge_file``) and ground it on every variant of its task.

    Raises:
        SpecError: a parse problem, or a grounding check that fails on some variant.
    """
    kb = parse_knowledge_file(path, text, catalog)
    if isinstance(kb, KnowledgeBase):
        symbols = kb.domain.symbols
        for variant in symbols.variant_names(kb.task):
            ground_fsm(kb, symbols.load_task(kb.task, variant))
    return kb


@lru_cache(maxsize=128)
def load_fsm(key: str, variant: str = BASE) -> GroundFsm:
    """The grounded FSM of ``(key, variant)`` from the task's knowledge base (cached)."""
    kb = load_knowledge(key)
    return ground_fsm(kb, kb.domain.symbols.load_task(key, variant))


# ---------------------------------------------------------------------------------------------- traces
@dataclass(frozen=True)
class Trace:
    """The path a fact sequence follows (up to where it leaves the FSM).

    ``states`` and ``nodes`` have one entry per step followed; ``fired_edges`` and ``bindings`` one per
    transition (edge index or -1, and the fired edge's operator arguments or ``None``); ``left_at`` is the
    first step that no longer fits, or ``None`` if the whole sequence follows the FSM.
    """

    states: tuple[int, ...]
    nodes: tuple[str, ...]
    fired_edges: tuple[int, ...]
    bindings: tuple[tuple[str, ...] | None, ...]
    left_at: int | None

    @property
    def accepted(self) -> bool:
        """The whole sequence follows the FSM from an initial state and ends in an accepting node."""
        return self.left_at is None and bool(self.states) and self._accepting

    _accepting: bool = False


def follow(
    fsm: GroundFsm, facts_sequence: Sequence[Iterable[Fact]], actions: Sequence[int] | None = None
) -> Trace:
    """Follow ``facts_sequence`` (one fact set per step) through ``fsm``; see the module docstring."""
    if actions is not None and len(actions) < len(facts_sequence) - 1:
        raise ValueError(
            f"need {len(facts_sequence) - 1} actions for {len(facts_sequence)} steps, got {len(actions)}"
        )
    states: list[int] = []
    fired: list[int] = []
    bindings: list[tuple[str, ...] | None] = []
    left_at: int | None = None
    initial = set(fsm.initial_states)
    for t, facts in enumerate(facts_sequence):
        s = fsm.state_of(facts)
        if s is None or (t == 0 and s not in initial):
            left_at = t
            break
        if t > 0:
            edge = _explain(fsm, states[-1], s, None if actions is None else int(actions[t - 1]))
            if edge is None:
                left_at = t
                break
            fired.append(edge)
            bindings.append(None if edge < 0 else fsm.edges[edge].args)
        states.append(s)
    accepting = bool(states) and states[-1] in set(fsm.accepting_states)
    return Trace(
        tuple(states),
        tuple(fsm.node_of_state[s] for s in states),
        tuple(fired),
        tuple(bindings),
        left_at,
        accepting,
    )


def _explain(fsm: GroundFsm, src: int, dst: int, action: int | None) -> int | None:
    """The edge explaining ``src -> dst`` under ``action`` (-1: no change; ``None``: unexplained)."""
    if src == dst:
        return -1
    for e in fsm.edges_between(src, dst):
        if action is None or action in fsm.edges[e].effect_actions:
            return e
    return None
