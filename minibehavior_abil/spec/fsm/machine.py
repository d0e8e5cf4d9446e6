"""Grounding a knowledge base for one (task, variant): the finite symbolic state space and its edges.

A *symbolic state* is the set of tracked ground atoms that are true (the projection of the world's facts onto
the KB's atoms). Starting from every initial state (:mod:`minibehavior_abil.spec.fsm.initial`), breadth-first
search applies every grounded edge whose source node, ``if`` guard and operator precondition hold, giving
``states``, ``edges`` (``src -> dst``; edges that change nothing are dropped) and the truth matrix. Grounding
also checks the KB: every reached state belongs to a node, each edge lands in one of its ``to`` nodes, an
accepting state is reachable, every accepting state satisfies the task goal, and no state is a dead end.

Semantics (docs/knowledge.md): a state belongs to the first node (file order) whose condition holds; an
edge applies in state ``s`` under a binding of its variables to distinct objects when ``s`` belongs to its
``from`` node and its ``if`` guard and its operator's precondition hold; the successor is
``(s - del) | add``, restricted to the tracked atoms (``del`` wildcards match every tracked atom of their shape).
Atoms that are not tracked are false in conditions.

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

import itertools
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.fsm.initial import InitialStateError
from minibehavior_abil.spec.fsm.model import Fact, GroundEdge, GroundFsm
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.knowledge.domain import Domain
from minibehavior_abil.spec.knowledge.kb import Edge, KnowledgeBase, load_knowledge, parse_knowledge_file
from minibehavior_abil.spec.knowledge.syntax import is_wildcard
from minibehavior_abil.spec.task import TaskSpec

State = frozenset[Fact]
MAX_STATES = 50_000


@dataclass(frozen=True)
class Rule:
    """One lifted edge under one binding, ready to apply to symbolic states."""

    edge: Edge
    objects: tuple[str, ...]
    check: Callable[[Callable[[Fact], bool]], bool]
    add: State
    delete: State


@dataclass(frozen=True)
class Search:
    """What the breadth-first search found: states, their nodes, and ``(src, dst, rule)`` transitions."""

    states: list[State]
    nodes: list[str]
    transitions: list[tuple[int, int, Rule]]


def show(state: Iterable[Fact]) -> str:
    """A symbolic state as ``{(a b) (c)}`` (sorted), for messages."""
    return "{" + " ".join(sorted("(" + " ".join(f) + ")" for f in state)) + "}"


def _instances(categories: Sequence[str], by_category: dict[str, list[str]]) -> list[str]:
    return list(dict.fromkeys(name for cat in categories for name in by_category.get(cat, ())))


def ground_atoms(kb: KnowledgeBase, spec: TaskSpec) -> tuple[Fact, ...]:
    """The tracked ground atoms: every template over the variant's instances (distinct objects)."""
    by_category = spec.objects_by_category()
    out: dict[Fact, None] = {}
    for template in kb.predicates:
        pools = [_instances(cats, by_category) for _, cats in template.params]
        for combo in itertools.product(*pools):
            if len(set(combo)) == len(combo):
                out[(template.pred, *combo)] = None
    return tuple(out)


def _compile(expr: logic.Expr | None, binding: dict[str, str], by_category: dict) -> Callable:
    if expr is None:
        return lambda holds: True
    return logic.compile_formula(logic.ground(logic.substitute(expr, binding), by_category))


def _effects(atoms: Iterable[logic.Atom], binding: dict[str, str], tracked: frozenset[Fact]) -> State:
    out: set[Fact] = set()
    for atom in atoms:
        pattern = tuple(binding.get(a, a) for a in atom.args)
        if not any(is_wildcard(a) for a in pattern):
            fact = (atom.pred, *pattern)
            if fact in tracked:
                out.add(fact)
            continue
        for fact in tracked:
            if (
                fact[0] == atom.pred
                and len(fact) == len(pattern) + 1
                and all(is_wildcard(p) or p == f for p, f in zip(pattern, fact[1:], strict=True))
            ):
                out.add(fact)
    return frozenset(out)


def _both(first: Callable, second: Callable) -> Callable:
    return lambda holds: first(holds) and second(holds)


def rules(kb: KnowledgeBase, spec: TaskSpec, tracked: frozenset[Fact]) -> list[Rule]:
    """Every (edge, binding) of the KB for this variant, in priority order."""
    by_category = spec.objects_by_category()
    out = []
    for edge in kb.edges:
        pools = [_instances(cats, by_category) for _, cats in edge.args]
        for combo in itertools.product(*pools):
            if len(set(combo)) != len(combo):
                continue
            binding = {var: obj for (var, _), obj in zip(edge.args, combo, strict=True)}
            check = _both(
                _compile(edge.guard, binding, by_category), _compile(edge.pre, binding, by_category)
            )
            out.append(
                Rule(
                    edge,
                    combo,
                    check,
                    _effects(edge.add, binding, tracked),
                    _effects(edge.delete, binding, tracked),
                )
            )
    return out


def classifier(kb: KnowledgeBase, spec: TaskSpec) -> Callable[[State], str | None]:
    """``classify(state) -> node``: the first node whose grounded condition holds (``None``: no node)."""
    by_category = spec.objects_by_category()
    names = {n for group in by_category.values() for n in group}
    compiled = []
    for name, expr in kb.nodes:
        grounded = logic.ground(expr, by_category)
        for atom in logic.iter_atoms(grounded):
            unknown = [a for a in atom.args if a not in names]
            if unknown:
                raise kb.fail(
                    f"unknown object {unknown[0]!r} in variant {spec.variant!r}",
                    ("nodes", name),
                    sorted(names),
                )
        compiled.append((name, logic.compile_formula(grounded)))

    def classify(state: State) -> str | None:
        holds = state.__contains__
        return next((name for name, test in compiled if test(holds)), None)

    return classify


class _Space:
    """The states found so far, their nodes, and the queue of states still to expand."""

    def __init__(self, kb: KnowledgeBase, spec: TaskSpec, classify: Callable[[State], str | None]) -> None:
        self.kb, self.spec, self.classify = kb, spec, classify
        self.states: list[State] = []
        self.nodes: list[str] = []
        self.index: dict[State, int] = {}
        self.queue: deque[int] = deque()

    def visit(self, state: State, how: str) -> int:
        """The index of ``state``, adding (and queueing) it if it is new."""
        if state in self.index:
            return self.index[state]
        where = f"variant {self.spec.variant!r}"
        node = self.classify(state)
        if node is None:
            raise self.kb.fail(f"{where}: state {show(state)} ({how}) matches no node", ("nodes",))
        if len(self.states) >= MAX_STATES:
            raise self.kb.fail(f"{where}: more than {MAX_STATES} symbolic states", ("predicates",))
        self.index[state] = len(self.states)
        self.states.append(state)
        self.nodes.append(node)
        self.queue.append(self.index[state])
        return self.index[state]


def search(
    kb: KnowledgeBase,
    spec: TaskSpec,
    starts: list[State],
    all_rules: list[Rule],
    classify: Callable[[State], str | None],
) -> Search:
    """Breadth-first search from ``starts``; raises SpecError on a state without node or a wrong ``to``."""
    space = _Space(kb, spec, classify)
    for state in starts:
        space.visit(state, "an initial state")
    by_source: dict[str, list[Rule]] = {}
    for rule in all_rules:
        by_source.setdefault(rule.edge.source, []).append(rule)
    transitions = []
    while space.queue:
        s = space.queue.popleft()
        state, node = space.states[s], space.nodes[s]
        holds = state.__contains__
        for rule in by_source.get(node, ()):
            if not rule.check(holds):
                continue
            successor = (state - rule.delete) | rule.add
            if successor == state:
                continue
            edge, objects = rule.edge, " ".join(rule.objects)
            d = space.visit(successor, f"after edge {edge.index} {edge.operator} {objects}")
            if space.nodes[d] not in edge.targets:
                raise kb.fail(
                    f"variant {spec.variant!r}: edge {edge.index} ({edge.operator} {objects}) leads from "
                    f"node {node!r} to node {space.nodes[d]!r}, not {' or '.join(map(repr, edge.targets))}: "
                    f"{show(state)} -> {show(successor)}",
                    ("edges", edge.index, "to"),
                )
            transitions.append((s, d, rule))
    return Search(space.states, space.nodes, transitions)


def check_search(kb: KnowledgeBase, spec: TaskSpec, found: Search, initial: list[int]) -> list[int]:
    """Check the initial node, accepting states (goal implied) and dead ends; return the accepting states."""
    where = f"variant {spec.variant!r}"
    if not any(found.nodes[s] == kb.initial for s in initial):
        seen = sorted({found.nodes[s] for s in initial})
        raise kb.fail(
            f"{where}: no initial state belongs to the initial node {kb.initial!r} (they belong to "
            f"{', '.join(seen)})",
            ("initial",),
        )
    accepting = [s for s, node in enumerate(found.nodes) if node in kb.accepting]
    if not accepting:
        raise kb.fail(f"{where}: no accepting state is reachable from the initial states", ("accepting",))
    goal = spec.grounded_goal()
    for s in accepting:
        if not logic.evaluate(goal, found.states[s].__contains__):
            raise kb.fail(
                f"{where}: accepting node {found.nodes[s]!r} does not imply the task goal: state "
                f"{show(found.states[s])} belongs to it but fails {spec.goal_text.strip()}",
                ("accepting",),
            )
    back: dict[int, list[int]] = {}
    for src, dst, _ in found.transitions:
        back.setdefault(dst, []).append(src)
    alive, frontier = set(accepting), list(accepting)
    while frontier:
        for src in back.get(frontier.pop(), ()):
            if src not in alive:
                alive.add(src)
                frontier.append(src)
    for s, state in enumerate(found.states):
        if s not in alive:
            raise kb.fail(
                f"{where}: dead end: state {show(state)} (node {found.nodes[s]!r}) cannot reach an "
                "accepting state",
                ("nodes", found.nodes[s]),
            )
    return accepting


def satisfying(kb: KnowledgeBase, spec: TaskSpec, states: list[State]) -> list[State]:
    """The states that satisfy every ``init`` condition of the KB (all of them without conditions)."""
    if not kb.init:
        return states
    by_category = spec.objects_by_category()
    tests = [logic.compile_formula(logic.ground(expr, by_category)) for expr in kb.init]
    kept = [state for state in states if all(test(state.__contains__) for test in tests)]
    if not kept:
        raise kb.fail(f"variant {spec.variant!r}: no initial state satisfies the init conditions", ("init",))
    return kept


def check_goal_tracked(kb: KnowledgeBase, spec: TaskSpec, tracked: frozenset[Fact]) -> None:
    """Every atom of the grounded goal must be tracked, so accepting states can be checked against it.

    Atoms relating an object to itself (``(nextto p p)`` from a quantifier) are never true and need no template.
    """
    for fact in logic.atoms(spec.grounded_goal()):
        if fact not in tracked and len(set(fact[1:])) == len(fact) - 1:
            raise kb.fail(
                f"variant {spec.variant!r}: the goal atom ({' '.join(fact)}) is not tracked; add a "
                "predicate template that covers it",
                ("predicates",),
            )


def ground_fsm(kb: KnowledgeBase, spec: TaskSpec) -> GroundFsm:
    """Ground ``kb`` for the variant ``spec`` and check it (raises SpecError naming the KB file and key).

    The initial states come from the KB's suite symbols (``kb.domain.symbols``, built with the catalog the KB
    was parsed with), filtered by the KB's ``init`` conditions.
    """
    if spec.key != kb.task:
        raise kb.fail(f"this knowledge base is for {kb.task!r}, not {spec.key!r}", ("task",))
    atoms = ground_atoms(kb, spec)
    tracked = frozenset(atoms)
    check_goal_tracked(kb, spec, tracked)
    try:
        starts = kb.domain.symbols.initial_states(spec, atoms)
    except InitialStateError as exc:
        raise kb.fail(f"variant {spec.variant!r}: {exc}", ("predicates",)) from None
    goal = logic.compile_formula(spec.grounded_goal())
    starts = [state for state in starts if not goal(state.__contains__)]  # the sampler resamples those
    starts = satisfying(kb, spec, starts)
    if not starts:
        raise kb.fail(f"variant {spec.variant!r}: the goal holds in every initial state", ("predicates",))
    classify = classifier(kb, spec)
    found = search(kb, spec, starts, rules(kb, spec, tracked), classify)
    index = {state: i for i, state in enumerate(found.states)}
    initial = list(dict.fromkeys(index[s] for s in starts))
    accepting = check_search(kb, spec, found, initial)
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


def _ground_edges(found: Search) -> tuple[GroundEdge, ...]:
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
