"""The edges of a knowledge base: each checked against the file's nodes, the domain's operator and the tracked
atoms, and resolved into an :class:`Edge` (operator effects renamed onto the edge's arguments).

:class:`ParseContext` is what a knowledge file is checked against; ``parse.py`` builds it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.domain import Domain
from minibehavior_abil.spec.knowledge.model import Edge, EdgeModel
from minibehavior_abil.spec.knowledge.operators import Execute, OperatorSchema
from minibehavior_abil.spec.knowledge.syntax import (
    Param,
    SyntaxProblem,
    is_wildcard,
    parse_atoms,
    parse_formula,
    parse_params,
)
from minibehavior_abil.spec.knowledge.terms import check_categories, check_condition, rename
from minibehavior_abil.spec.vocabulary import ACTION_INDEX
from minibehavior_abil.spec.yamlio import LineMap


class ParseContext:
    """What a KB file is checked against: the domain and its suite's symbols, the task's categories (over
    every variant), the file's lines."""

    def __init__(self, path: Path, lines: LineMap, domain: Domain, specs: list[Any]):
        self.path, self.lines, self.domain, self.specs = path, lines, domain, specs
        self.symbols = domain.symbols
        self.task_categories = sorted({cat for spec in specs for cat in spec.objects_by_category()})
        self.tracked: set[str] = set()

    def fail(self, where: tuple, message: str, choices=None) -> SpecError:
        return SpecError(
            self.path,
            message,
            key=".".join(str(p) for p in where) or None,
            line=self.lines.line(where),
            choices=choices,
        )


def build_edge(i: int, em: EdgeModel, names: list[str], restrict: dict, ctx: ParseContext) -> Edge:
    """Check edge ``i`` of the file against its nodes, the domain operator and the tracked atoms; resolve it."""
    where = ("edges", i)
    targets = _check_endpoints(em, names, ctx, where)
    op = _edge_operator(em, ctx, where)
    try:
        args = parse_params(em.args)
        guard, add, delete = parse_formula(em.if_), parse_atoms(em.add), parse_atoms(em.del_)
    except SyntaxProblem as exc:
        raise ctx.fail(where, str(exc)) from None
    _check_args(args, op, ctx, where)
    _check_guard_and_effects(guard, add, delete, {var for var, _ in args}, ctx, where)
    mapping = {p: a for (p, _), (a, _) in zip(op.parameters, args, strict=False)}
    actions = restrict.get(em.operator, op.actions)
    effects = tuple(ACTION_INDEX[a] for a in op.effect_actions if a in actions)
    if not effects:
        raise ctx.fail((*where, "operator"), f"the task's actions for {em.operator!r} leave no effect action")
    return Edge(
        i,
        em.from_,
        targets,
        em.operator,
        args,
        len(op.parameters),
        guard,
        None if op.pre is None else logic.substitute(op.pre, mapping),
        tuple(rename(a, mapping) for a in op.add) + add,
        tuple(rename(a, mapping) for a in op.delete) + delete,
        Execute(op.execute.mode, mapping[op.execute.var], op.execute.then),
        tuple(ACTION_INDEX[a] for a in actions),
        effects,
        em.description,
    )


def _check_endpoints(em: EdgeModel, names: list[str], ctx: ParseContext, where: tuple) -> tuple[str, ...]:
    """The edge's ``to`` nodes; ``from`` and every ``to`` must be declared nodes."""
    if em.from_ not in names:
        raise ctx.fail((*where, "from"), f"unknown node {em.from_!r}", names)
    targets = (em.to,) if isinstance(em.to, str) else tuple(em.to)
    for target in targets:
        if target not in names:
            raise ctx.fail((*where, "to"), f"unknown node {target!r}", names)
    return targets


def _edge_operator(em: EdgeModel, ctx: ParseContext, where: tuple) -> OperatorSchema:
    """The domain operator the edge runs; its precondition may only use predicates this KB tracks."""
    if em.operator not in ctx.domain.operators:
        raise ctx.fail((*where, "operator"), f"unknown operator {em.operator!r}", ctx.domain.operators)
    op = ctx.domain.operators[em.operator]
    for atom in () if op.pre is None else logic.iter_atoms(op.pre):
        if atom.pred not in ctx.tracked:
            raise ctx.fail(
                (*where, "operator"),
                f"the precondition of operator {em.operator!r} uses "
                f"{atom.pred!r}, which this knowledge base does not track",
                sorted(ctx.tracked),
            )
    return op


def _check_args(args: tuple[Param, ...], op: OperatorSchema, ctx: ParseContext, where: tuple) -> None:
    if len(args) < len(op.parameters):
        wanted = " ".join(f"{v} - {t[0]}" for v, t in op.parameters)
        raise ctx.fail(
            (*where, "args"),
            f"operator {op.name!r} takes {len(op.parameters)} argument(s) ({wanted}), got {len(args)}",
        )
    for position, (var, cats) in enumerate(args):
        if is_wildcard(var):
            raise ctx.fail((*where, "args"), f"{var}: names starting with ?_ are reserved for del wildcards")
        slot = op.parameters[position][1][0] if position < len(op.parameters) else "object"
        problem = check_categories(cats, slot, ctx.symbols, ctx.task_categories, op.name)
        if problem:
            raise ctx.fail((*where, "args"), f"{var}: {problem[0]}", problem[1])


def _check_guard_and_effects(
    guard: logic.Expr | None,
    add: tuple[logic.Atom, ...],
    delete: tuple[logic.Atom, ...],
    variables: set[str],
    ctx: ParseContext,
    where: tuple,
) -> None:
    if guard is not None:
        problem = check_condition(guard, variables, ctx.tracked, ctx.symbols, ctx.task_categories)
        if problem:
            raise ctx.fail((*where, "if"), problem[0], problem[1])
    for field, atoms in (("add", add), ("del", delete)):
        for atom in atoms:
            problem = _effect_problem(atom, variables, ctx.tracked, field == "del")
            if problem:
                raise ctx.fail((*where, field), problem)


def _effect_problem(atom: logic.Atom, variables: set[str], tracked: set[str], wildcards: bool) -> str | None:
    if atom.pred not in tracked:
        return f"effect on {atom.pred!r}, which this knowledge base does not track"
    for arg in atom.args:
        if arg.startswith("?") and arg not in variables and not (wildcards and is_wildcard(arg)):
            return f"variable {arg} is not an argument of the edge"
    return None
