"""Checks of the names inside knowledge-file formulas: categories, predicates, arities, variables.

Each check returns ``None`` when all is well, else ``(message, valid choices or None)``, so the caller can raise
a :class:`~minibehavior_abil.spec.errors.SpecError` pointing at the right key and line.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.knowledge.symbols import Symbols

Problem = tuple[str, Iterable[str] | None] | None


def _article(kind: str) -> str:
    """``an item``, ``furniture``, ``a door``: a type as the messages name it."""
    if kind == "furniture":
        return kind
    return f"{'an' if kind[:1] in 'aeiou' else 'a'} {kind}"


def check_categories(
    categories: Iterable[str], slot: str, symbols: Symbols, task_categories: list[str], context: str
) -> Problem:
    """Categories of one variable: known to the suite and the task, of the slot's type, allowed by ``context``."""
    for cat in categories:
        kind = symbols.category_type(cat)
        if kind is None:
            return f"unknown category {cat!r}", symbols.category_names()
        if cat not in task_categories:
            return f"the task has no instance of category {cat!r}", task_categories
        if slot != "object" and kind != slot:
            return f"category {cat!r} is {_article(kind)}, but {context} expects {_article(slot)} there", None
        problem = symbols.category_problem(cat, context)
        if problem:
            return problem
    return None


def check_condition(
    expr: logic.Expr, free: set[str], tracked: set[str], symbols: Symbols, task_categories: list[str]
) -> Problem:
    """A node condition or edge guard: bound variables, known categories, tracked predicates, arities."""
    unbound = sorted(logic.free_variables(expr) - free)
    if unbound:
        return (
            f"variable {unbound[0]} is not bound by a quantifier{' or the edge args' if free else ''}",
            None,
        )
    vocabulary = symbols.predicate_arity
    for cat in sorted(logic.quantified_types(expr)):
        if symbols.category_type(cat) is None:
            return f"unknown category {cat!r}", symbols.category_names()
        if cat not in task_categories:
            return f"the task has no instance of category {cat!r}", task_categories
    for atom in logic.iter_atoms(expr):
        if atom.pred == logic.EQUALS:
            if len(atom.args) != 2:
                return f"(= a b) takes 2 arguments, got {len(atom.args)}", None
            continue
        if atom.pred not in vocabulary:
            return f"unknown predicate {atom.pred!r}", vocabulary
        if atom.pred not in tracked:
            return f"predicate {atom.pred!r} is not tracked: add a template for it to predicates", sorted(
                tracked
            )
        if len(atom.args) != vocabulary[atom.pred]:
            return f"({atom.pred} ...) takes {vocabulary[atom.pred]} argument(s), got {len(atom.args)}", None
    return None


def rename(atom: logic.Atom, mapping: Mapping[str, str]) -> logic.Atom:
    """The atom with variables replaced by ``mapping`` (wildcards and unmapped names kept)."""
    return logic.Atom(atom.pred, tuple(mapping.get(a, a) for a in atom.args))
