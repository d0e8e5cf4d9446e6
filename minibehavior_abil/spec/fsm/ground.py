"""The search behind :func:`minibehavior_abil.spec.fsm.machine.ground_fsm`: rules, breadth-first search, checks.

Semantics (docs/knowledge.md): a state belongs to the first node (file order) whose condition holds; an
edge applies in state ``s`` under a binding of its variables to distinct objects when ``s`` belongs to its
``from`` node and its ``if`` guard and its operator's precondition hold; the successor is
``(s - del) | add``, restricted to the tracked atoms (``del`` wildcards match every tracked atom of their shape).
Atoms that are not tracked are false in conditions.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.knowledge.kb import Edge, KnowledgeBase
from minibehavior_abil.spec.knowledge.syntax import is_wildcard
from minibehavior_abil.spec.task import TaskSpec

Fact = tuple[str, ...]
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
