"""The generic operations that perturbation kinds name: edits of a knowledge file's data, no per-task code.

Each :class:`Operation` lists its *sites* in a knowledge base (every place it could apply, in a fixed order)
and applies itself at one site to a copy of the KB file's data (the mapping ``load_yaml`` returns), giving new
data and a one-line description. :mod:`minibehavior_abil.spec.perturb.apply` draws the sites from a seed and
validates every result. Sites are read from the parsed :class:`KnowledgeBase` of the current data.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase
from minibehavior_abil.spec.knowledge.syntax import Param

Site = tuple
"""Where an operation applies, e.g. ``(edge index,)``; hashable and ordered."""


@dataclass(frozen=True)
class Context:
    """What sites are read from: the current KB and its task's base-variant categories (name -> the argument type
    of the category in the KB's suite, e.g. ``item`` or ``furniture``; ``None``: unknown)."""

    kb: KnowledgeBase
    categories: Mapping[str, str | None]


@dataclass(frozen=True)
class Operation:
    """A generic perturbation: ``sites(ctx, params)`` and ``apply(data, site) -> (data, description)``."""

    name: str
    params: Mapping[str, tuple[str, ...]]  # parameter -> its valid values (the first is the default)
    sites: Callable[[Context, Mapping[str, Any]], list[Site]]
    apply: Callable[[dict, Site, KnowledgeBase], tuple[dict, str]]

    def check_params(self, params: Mapping[str, Any]) -> str | None:
        """A message if ``params`` has an unknown key or value, else ``None``."""
        for key, value in params.items():
            if key not in self.params:
                return f"operation {self.name!r} has no parameter {key!r} (valid: {', '.join(self.params) or 'none'})"
            if value not in self.params[key]:
                return f"{key}: {value!r} is not one of {', '.join(self.params[key])}"
        return None

    def param(self, params: Mapping[str, Any], key: str) -> str:
        """The value of ``key`` (its default if absent)."""
        return str(params.get(key, self.params[key][0]))


def _edge_text(kb: KnowledgeBase, index: int) -> str:
    edge = kb.edges[index]
    args = " ".join(var for var, _ in edge.args)
    return f"edge {index} ({edge.source} -> {'|'.join(edge.targets)}: {edge.operator} {args})"


def format_params(params: tuple[Param, ...]) -> str:
    """A typed variable list as text: ``(?b - book hardback ?s - shelf)``."""
    return "(" + " ".join(f"{var} - {' '.join(cats)}" for var, cats in params) + ")"


# ---------------------------------------------------------------------------------------------- drop_edge
def _drop_edge_sites(ctx: Context, params: Mapping[str, Any]) -> list[Site]:
    edges = ctx.kb.edges
    if OPERATIONS["drop_edge"].param(params, "select") == "any":
        return [(e.index,) for e in edges]
    shared = {e.source for e in edges if sum(o.source == e.source for o in edges) > 1}
    return [(e.index,) for e in edges if e.source in shared]


def _drop_edge(data: dict, site: Site, kb: KnowledgeBase) -> tuple[dict, str]:
    out = copy.deepcopy(data)
    del out["edges"][site[0]]
    return out, f"dropped {_edge_text(kb, site[0])}"


# ----------------------------------------------------------------------------------- drop_condition_atom
def without_atom(expr: logic.Expr, index: int) -> logic.Expr | None:
    """``expr`` without its ``index``-th atom occurrence (reading order); ``None`` if nothing is left.

    >>> logic.to_text(without_atom(logic.parse("(and (a) (not (b)) (c))"), 1))
    '(and (a) (c))'
    """
    counter = [0]

    def walk(node: logic.Expr) -> logic.Expr | None:
        match node:
            case logic.Atom():
                counter[0] += 1
                return None if counter[0] - 1 == index else node
            case logic.Not(item):
                inner = walk(item)
                return None if inner is None else logic.Not(inner)
            case logic.And(items) | logic.Or(items):
                kept = [x for x in (walk(i) for i in items) if x is not None]
                if not kept:
                    return None
                if len(kept) == 1 and len(items) > 1:
                    return kept[0]
                return type(node)(tuple(kept))
            case logic.Imply(premise, conclusion):
                a, b = walk(premise), walk(conclusion)
                return None if b is None else (b if a is None else logic.Imply(a, b))
            case logic.Exists(var, types, body) | logic.Forall(var, types, body):
                inner = walk(body)
                return None if inner is None else type(node)(var, types, inner)
            case logic.ForN(count, var, types, body):
                inner = walk(body)
                return None if inner is None else logic.ForN(count, var, types, inner)
            case logic.Exactly(count, items):
                kept = [x for x in (walk(i) for i in items) if x is not None]
                return logic.Exactly(count, tuple(kept)) if kept else None
        raise TypeError(f"not a formula: {node!r}")

    return walk(expr)


def _conditions(kb: KnowledgeBase, which: str) -> list[tuple[str, str | int, logic.Expr]]:
    """``("node", name, condition)`` and ``("edge", index, guard)`` entries selected by ``which``."""
    out: list[tuple[str, str | int, logic.Expr]] = []
    if which in ("nodes", "any"):
        out.extend(("node", name, expr) for name, expr in kb.nodes if name not in kb.accepting)
    if which in ("guards", "any"):
        out.extend(("edge", e.index, e.guard) for e in kb.edges if e.guard is not None)
    return out


def _drop_atom_sites(ctx: Context, params: Mapping[str, Any]) -> list[Site]:
    which = OPERATIONS["drop_condition_atom"].param(params, "conditions")
    out: list[Site] = []
    for where, name, expr in _conditions(ctx.kb, which):
        out.extend((where, name, k) for k in range(sum(1 for _ in logic.iter_atoms(expr))))
    return out


def _drop_atom(data: dict, site: Site, kb: KnowledgeBase) -> tuple[dict, str]:
    where, name, k = site
    out = copy.deepcopy(data)
    after: logic.Expr | None
    if where == "node":
        before = dict(kb.nodes)[name]
        after = without_atom(before, k) or logic.And(())  # nothing left: the node's condition is "true"
        out["nodes"][name] = logic.to_text(after)
        place = f"node {name}"
    else:
        guard = kb.edges[name].guard
        assert guard is not None, f"edge {name} has no guard, so no site in it"
        before, after = guard, without_atom(guard, k)
        if after is None:
            out["edges"][name].pop("if", None)
        else:
            out["edges"][name]["if"] = logic.to_text(after)
        place = f"the guard of {_edge_text(kb, name)}"
    dropped = logic.to_text(list(logic.iter_atoms(before))[k])
    shown = "nothing" if after is None else logic.to_text(after)
    return out, f"{place}: dropped {dropped}, now {shown}"


# ------------------------------------------------------------------------------------- add_precondition
def spurious_atom(
    template_pred: str, template: tuple[Param, ...], edge_args: tuple[Param, ...], negate: bool
) -> logic.Expr:
    """An atom of a tracked template over the edge's variables where the categories agree, else quantified.

    >>> logic.to_text(spurious_atom("ontop", (("?b", ("book",)), ("?s", ("shelf",))), (("?x", ("book",)),), True))
    '(not (exists (?q1 - shelf) (ontop ?x ?q1)))'
    """
    args, fresh, used = [], [], set()
    for position, (_, cats) in enumerate(template):
        match = next((v for v, c in edge_args if set(c) <= set(cats) and v not in used), None)
        if match is None:
            match = f"?q{position}"
            fresh.append((match, cats))
        used.add(match)
        args.append(match)
    expr: logic.Expr = logic.Atom(template_pred, tuple(args))
    for var, cats in reversed(fresh):
        expr = logic.Exists(var, tuple(cats), expr)
    return logic.Not(expr) if negate else expr


def _precondition_sites(ctx: Context, params: Mapping[str, Any]) -> list[Site]:
    polarity = OPERATIONS["add_precondition"].param(params, "polarity")
    signs = {"positive": (False,), "negative": (True,), "either": (False, True)}[polarity]
    out = []
    for edge in ctx.kb.edges:
        existing = set() if edge.guard is None else {logic.to_text(c) for c in logic.conjuncts(edge.guard)}
        for t, template in enumerate(ctx.kb.predicates):
            for negate in signs:
                atom = spurious_atom(template.pred, template.params, edge.args, negate)
                if logic.to_text(atom) not in existing:
                    out.append((edge.index, t, negate))
    return out


def _add_precondition(data: dict, site: Site, kb: KnowledgeBase) -> tuple[dict, str]:
    index, t, negate = site
    edge, template = kb.edges[index], kb.predicates[t]
    atom = spurious_atom(template.pred, template.params, edge.args, negate)
    guard = atom if edge.guard is None else logic.And((edge.guard, atom))
    out = copy.deepcopy(data)
    out["edges"][index]["if"] = logic.to_text(guard)
    return out, f"{_edge_text(kb, index)}: added precondition {logic.to_text(atom)}"


def edge_literals(kb: KnowledgeBase, lifted: int) -> list[logic.Expr]:
    """Every literal of a tracked template over edge ``lifted``'s variables (both signs), not already a conjunct
    of its guard: what a guard could gain (the diagnostics' ``slack_guard``, the repair's added conditions).

    Each template position takes an edge variable whose categories it admits, or a fresh existentially
    quantified variable of the template's categories: ``(exists (?r - plywood) (nextto ?q ?r))`` as well as
    ``(nextto ?p ?q)``.
    """
    edge = kb.edges[lifted]
    existing = set() if edge.guard is None else {logic.to_text(c) for c in logic.conjuncts(edge.guard)}
    seen, out = set(existing), []
    for template in kb.predicates:
        choices = [
            [v for v, c in edge.args if set(c) <= set(cats)] + [f"?q{position}"]
            for position, (_, cats) in enumerate(template.params)
        ]
        for args in itertools.product(*choices):
            bound = [a for a in args if not a.startswith("?q")]
            if len(set(bound)) < len(bound):
                continue
            expr: logic.Expr = logic.Atom(template.pred, tuple(args))
            for position in reversed(range(len(args))):
                if args[position].startswith("?q"):
                    expr = logic.Exists(args[position], tuple(template.params[position][1]), expr)
            for literal in (expr, logic.Not(expr)):
                text = logic.to_text(literal)
                if text not in seen:
                    seen.add(text)
                    out.append(literal)
    return out


# ------------------------------------------------------------------------------------------- swap_edges
SWAPPED_KEYS = ("operator", "args", "if", "add", "del", "description")
"""What two consecutive edges exchange (their ``from`` and ``to`` stay: the step order is what changes)."""


def _swap_sites(ctx: Context, params: Mapping[str, Any]) -> list[Site]:
    among = OPERATIONS["swap_edges"].param(params, "among")
    edges, out = ctx.kb.edges, []
    for a in edges:
        for b in edges:
            if a.index == b.index or (a.operator, a.args) == (b.operator, b.args):
                continue
            if among in ("consecutive", "any") and b.source in a.targets and b.source != a.source:
                out.append(("consecutive", a.index, b.index))
            if among in ("same_source", "any") and a.source == b.source and a.index < b.index:
                out.append(("same_source", a.index, b.index))
    return sorted(out)


def _swap_edges(data: dict, site: Site, kb: KnowledgeBase) -> tuple[dict, str]:
    how, i, j = site
    out = copy.deepcopy(data)
    edges = out["edges"]
    if how == "same_source":
        edges[i], edges[j] = edges[j], edges[i]
        return out, f"swapped the priority of {_edge_text(kb, i)} and {_edge_text(kb, j)}"
    for key in SWAPPED_KEYS:
        first, second = edges[i].pop(key, None), edges[j].pop(key, None)
        if second is not None:
            edges[i][key] = second
        if first is not None:
            edges[j][key] = first
    return out, f"swapped the steps of {_edge_text(kb, i)} and {_edge_text(kb, j)}"


# -------------------------------------------------------------------------------------- retype_argument
def _retype_sites(ctx: Context, params: Mapping[str, Any]) -> list[Site]:
    out: list[Site] = []
    for edge in ctx.kb.edges:
        for position, (_, cats) in enumerate(edge.args):
            kinds = {ctx.categories.get(c) for c in cats}
            if len(kinds) != 1 or None in kinds:
                continue
            kind = kinds.pop()
            others = sorted(c for c, k in ctx.categories.items() if k == kind and c not in cats)
            out.extend((edge.index, position, other) for other in others)
    return out


def _retype(data: dict, site: Site, kb: KnowledgeBase) -> tuple[dict, str]:
    index, position, category = site
    args = list(kb.edges[index].args)
    var, before = args[position]
    args[position] = (var, (category,))
    out = copy.deepcopy(data)
    out["edges"][index]["args"] = format_params(tuple(args))
    return out, f"{_edge_text(kb, index)}: argument {var} retyped from {' '.join(before)} to {category}"


OPERATIONS: Mapping[str, Operation] = MappingProxyType(
    {
        "drop_edge": Operation(
            "drop_edge", {"select": ("optional_or_order_free", "any")}, _drop_edge_sites, _drop_edge
        ),
        "drop_condition_atom": Operation(
            "drop_condition_atom", {"conditions": ("any", "nodes", "guards")}, _drop_atom_sites, _drop_atom
        ),
        "add_precondition": Operation(
            "add_precondition",
            {"polarity": ("either", "positive", "negative")},
            _precondition_sites,
            _add_precondition,
        ),
        "swap_edges": Operation(
            "swap_edges", {"among": ("any", "consecutive", "same_source")}, _swap_sites, _swap_edges
        ),
        "retype_argument": Operation("retype_argument", {}, _retype_sites, _retype),
    }
)
"""Operation name -> operation; the kinds file names these."""
