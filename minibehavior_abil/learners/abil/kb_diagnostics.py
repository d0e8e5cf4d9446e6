"""What a wrong knowledge base leaves behind in demonstrations: one diagnostic per kind of error.

The abduction's fit (:mod:`.fit`) asks whether a knowledge base *explains* the demonstrations. Some errors
keep every demonstration explained and still cost the most (docs/knowledge_robustness.md): a weaker guard or a
wrong priority explains the same paths, but the agent, which acts as the knowledge says, would act otherwise.
So beside the fit, :func:`diagnose` abduces each demonstration from its true atoms (privileged labels: a
diagnostic, never a training signal) and compares the knowledge base, read as a policy, with what the
demonstrations do at every *decision point* (the first step of each abduced segment, where the expert chose the
edge it then carried out):

``unexplained``
    demonstrations the knowledge base does not explain at zero cost (the fit): a step the demonstrations need
    is missing, mistyped or forbidden (dropped edges, retyped arguments, false preconditions on used edges,
    swapped consecutive steps).
``priority``
    decision points where the knowledge base ranks another edge first: the edge the agent would choose
    (:func:`.choice.choose_edge`, on the true atoms and the observation) has a higher priority than the edge
    the demonstration carried out (swapped priorities; a dropped guard that makes a higher-priority edge
    applicable too early).
``slack_guard``
    an edge whose guard admits bindings the demonstrations avoid: one literal over the edge's variables (a
    tracked atom or its negation, as :func:`~minibehavior_abil.spec.perturb.operations.spurious_atom` forms
    it) holds at every firing of the edge in the demonstrations, yet is false for some binding the guard
    admits at a decision point where the demonstration took this edge with another binding (dropped
    conditions: picking a board that is already laid; a dropped "first choice" edge whose condition the
    remaining edge lacks).
``dead_edge``
    an edge that applies in no reachable state of the knowledge base's own FSM (on any variant) although the demonstrations
    visit its source node: its guard, its precondition or its argument types can never hold together there
    (a false precondition or a retyped argument on an optional or order-free edge: the knowledge says
    something that no state supports).

A correct knowledge base is flagged by none of them on its task's expert demonstrations
(``tests/test_kb_diagnostics.py``, over every task). :func:`diagnosis_score` orders knowledge bases by how
much of this they leave (the search of :mod:`.repair`).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from minibehavior_abil.learners.abil.abduction import AbductionError
from minibehavior_abil.learners.abil.choice import choose_edge, realisable
from minibehavior_abil.learners.abil.fit import ZERO, KnowledgeFit, abduce_demonstration, true_atoms
from minibehavior_abil.learners.abil.symbolic import SymbolicModel
from minibehavior_abil.spec import logic

DIAGNOSTICS = ("unexplained", "priority", "slack_guard", "dead_edge")
"""The diagnostics, in the order of :func:`diagnosis_score` (the most serious first)."""


@dataclass(frozen=True)
class Finding:
    """One diagnostic: ``count`` occurrences over the demonstrations, and up to a few readable ``examples``."""

    name: str
    count: int
    examples: tuple[str, ...] = ()
    edges: tuple[int, ...] = ()  # the knowledge-base edges it points at (none: not one edge's fault)

    @property
    def flagged(self) -> bool:
        """Whether the diagnostic saw anything."""
        return self.count > 0


@dataclass(frozen=True)
class Diagnosis:
    """The fit and every diagnostic of one knowledge base on some demonstrations."""

    fit: KnowledgeFit
    findings: tuple[Finding, ...]

    def finding(self, name: str) -> Finding:
        """The finding called ``name`` (one of :data:`DIAGNOSTICS`)."""
        return next(f for f in self.findings if f.name == name)

    @property
    def flags(self) -> tuple[str, ...]:
        """The names of the diagnostics that saw something."""
        return tuple(f.name for f in self.findings if f.flagged)

    def lines(self) -> list[str]:
        """One line per diagnostic (and its examples), for the command line."""
        out = []
        for f in self.findings:
            out.append(
                f"  {f.name}: {f.count}{'  <- flagged' if f.flagged else ''}  ({DESCRIPTIONS[f.name]})"
            )
            out.extend(f"      e.g. {text}" for text in f.examples)
        return out

    def diagnostics(self) -> dict[str, float]:
        """Flat diagnostics: ``kb_diag_<name>`` counts."""
        return {f"kb_diag_{f.name}": float(f.count) for f in self.findings}


DESCRIPTIONS = {
    "unexplained": "demonstrations not explained at zero cost",
    "priority": "decision points where the knowledge ranks another edge first",
    "slack_guard": "guard-admitted bindings the demonstrations avoid, excluded by one literal",
    "dead_edge": "edges that apply in no reachable state, in a node the demonstrations visit",
}


def diagnosis_score(diagnosis: Diagnosis) -> tuple[float, ...]:
    """Lower is better: the counts in :data:`DIAGNOSTICS` order, then the fit's mean cost."""
    cost = diagnosis.fit.mean_cost
    return (
        *(float(diagnosis.finding(name).count) for name in DIAGNOSTICS),
        math.inf if math.isnan(cost) else cost,
    )


@dataclass(frozen=True)
class _Path:
    """One demonstration's abduced path and its true atoms."""

    episode: Any
    truth: np.ndarray  # (T + 1, A) float
    states: np.ndarray  # (T + 1,)
    fired: np.ndarray  # (T,)
    cost: float


def _paths(episodes: Sequence[Any], model: SymbolicModel, facing_weight: float) -> list[_Path | None]:
    out: list[_Path | None] = []
    for ep in episodes:
        truth = true_atoms(ep, model)
        try:
            result = abduce_demonstration(truth, ep, model, facing_weight, with_prior=False)
        except AbductionError:
            out.append(None)
            continue
        out.append(_Path(ep, truth, result.states, result.fired, float(result.total_cost)))
    return out


def _obs(episode: Any, t: int) -> dict[str, np.ndarray]:
    return {k: np.asarray(v)[t] for k, v in episode.observations.items()}


def _decisions(path: _Path) -> list[tuple[int, int]]:
    """``(decision step, fired edge)`` for each firing: the decision is the first step of the segment."""
    out, start = [], 0
    for t, edge in enumerate(path.fired):
        if edge >= 0:
            out.append((start, int(edge)))
            start = t + 1
    return out


def _edge_label(kb: Any, lifted: int) -> str:
    edge = kb.edges[lifted]
    args = " ".join(var for var, _ in edge.args)
    return f"edge {lifted} ({edge.source} -> {'|'.join(edge.targets)}: {edge.operator} {args})"


def diagnose(
    episodes: Sequence[Any], kb: Any, spec: Any, facing_weight: float = 1.0, ground: Any = None
) -> Diagnosis:
    """Every diagnostic of ``kb`` grounded on ``spec`` (one task variant) on ``episodes`` (see the module
    docstring).

    ``episodes`` must carry their true atoms (``privileged["facts"]``): expert demonstrations do. ``ground``:
    ``kb``'s grounded FSM on ``spec``, if the caller has it.

    Raises:
        SpecError: ``kb`` does not ground on ``spec``.
    """
    from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
    from minibehavior_abil.spec.fsm.machine import ground_fsm

    ground = ground if ground is not None else ground_fsm(kb, spec)
    model = build_symbolic_model(kb, spec)
    paths = _paths(episodes, model, facing_weight)
    costs = [p.cost for p in paths if p is not None]
    explained = sum(c < ZERO for c in costs)
    fit = KnowledgeFit(
        demos=len(paths),
        explained=explained,
        unexplainable=sum(p is None for p in paths),
        mean_cost=float(np.mean(costs)) if costs else math.nan,
    )
    missed = [ep.seed for ep, p in zip(episodes, paths, strict=True) if p is None or p.cost >= ZERO]
    shown = ", ".join(str(seed) for seed in missed[:8]) + (", ..." if len(missed) > 8 else "")
    unexplained = Finding("unexplained", len(missed), (f"env seeds {shown}",) if missed else ())
    usable = [p for p in paths if p is not None and p.cost < ZERO]
    return Diagnosis(
        fit,
        (
            unexplained,
            _priority(usable, model, kb),
            _slack_guards(usable, model, kb, spec, ground),
            _dead_edges(usable, model, kb, ground),
        ),
    )


def _priority(paths: Sequence[_Path], model: SymbolicModel, kb: Any) -> Finding:
    wrong: Counter[tuple[int, int]] = Counter()
    for path in paths:
        for t, edge in _decisions(path):
            chosen = choose_edge(model, int(path.states[t]), _obs(path.episode, t), path.truth[t] > 0.5)
            first, taken = int(model.edge_priority[chosen]), int(model.edge_priority[edge])
            if chosen >= 0 and first < taken:
                wrong[(first, taken)] += 1
    examples = tuple(
        f"{n}x the knowledge ranks {_edge_label(kb, a)} first, the demonstration takes {_edge_label(kb, b)}"
        for (a, b), n in wrong.most_common(3)
    )
    edges = tuple(sorted({e for pair in wrong for e in pair}))
    return Finding("priority", sum(wrong.values()), examples, edges)


def _literals(kb: Any, lifted: int) -> list[logic.Expr]:
    """The literals a guard of edge ``lifted`` could gain (:func:`~minibehavior_abil.spec.perturb.operations.edge_literals`)."""
    from minibehavior_abil.spec.perturb.operations import edge_literals

    return edge_literals(kb, lifted)


def _literal_check(literal: logic.Expr, binding: dict[str, str], spec: Any) -> Callable[..., bool]:
    ground = logic.ground(logic.substitute(literal, binding), spec.objects_by_category())
    return logic.compile_formula(ground)


def _slack_guards(paths: Sequence[_Path], model: SymbolicModel, kb: Any, spec: Any, ground: Any) -> Finding:
    bindings = [dict(e.binding) for e in ground.edges]
    taken: dict[int, list[tuple[int, int, int]]] = {}  # lifted -> (path index, t, grounded edge) of firings
    avoided: dict[int, list[tuple[int, int, int]]] = {}
    for p, path in enumerate(paths):
        for t, edge in _decisions(path):
            lifted = int(model.edge_priority[edge])
            taken.setdefault(lifted, []).append((p, t, edge))
            state, obs, atoms = int(path.states[t]), _obs(path.episode, t), path.truth[t] > 0.5
            for other in model.outgoing(state):
                other = int(other)
                if (
                    other != edge
                    and int(model.edge_priority[other]) == lifted
                    and bindings[other] != bindings[edge]
                    and realisable(model, other, obs, atoms)
                ):
                    avoided.setdefault(lifted, []).append((p, t, other))
    facts: dict[tuple[int, int], frozenset] = {}

    def state_facts(p: int, t: int) -> frozenset:
        if (p, t) not in facts:
            facts[(p, t)] = frozenset(model.atoms[a] for a in np.flatnonzero(paths[p].truth[t] > 0.5))
        return facts[(p, t)]

    compiled: dict[tuple[str, int], Callable[..., bool]] = {}

    def holds(literal: logic.Expr, at: tuple[int, int, int]) -> bool:
        p, t, edge = at
        key = (logic.to_text(literal), edge)
        if key not in compiled:
            compiled[key] = _literal_check(literal, bindings[edge], spec)
        return bool(compiled[key](state_facts(p, t).__contains__))

    count, examples, slack = 0, [], []
    for lifted, firings in sorted(taken.items()):
        options = avoided.get(lifted, [])
        if not options:
            continue
        best: tuple[int, str] | None = None
        for literal in _literals(kb, lifted):
            if not all(holds(literal, f) for f in firings):
                continue
            excluded = sum(not holds(literal, o) for o in options)
            if excluded and (best is None or excluded > best[0]):
                best = (excluded, logic.to_text(literal))
        if best is not None:
            count += best[0]
            slack.append(lifted)
            examples.append(
                f"{_edge_label(kb, lifted)}: {best[1]} holds at all {len(firings)} firings and excludes "
                f"{best[0]} of {len(options)} admitted bindings the demonstrations avoid"
            )
    return Finding("slack_guard", count, tuple(examples[:3]), tuple(slack))


def _dead_edges(paths: Sequence[_Path], model: SymbolicModel, kb: Any, ground: Any) -> Finding:
    visited = {int(s) for path in paths for s in path.states}
    visited_nodes = {ground.node_of_state[s] for s in visited}
    symbols = kb.domain.symbols
    live = {e.lifted for e in ground.edges}  # grounded from some reachable state of the KB's own FSM ...
    if len(live) < len(kb.edges):  # ... on some variant of the task
        from minibehavior_abil.spec.fsm.machine import ground_fsm

        for variant in symbols.variant_names(kb.task):
            if variant != ground.variant:
                live |= {e.lifted for e in ground_fsm(kb, symbols.load_task(kb.task, variant)).edges}
    dead = [e.index for e in kb.edges if e.source in visited_nodes and e.index not in live]
    examples = tuple(f"{_edge_label(kb, i)} never applies" for i in dead[:3])
    return Finding("dead_edge", len(dead), examples, tuple(dead))
