"""Checks of the names inside knowledge-file formulas: categories, predicates, arities, variables.

Each check returns ``None`` when all is well, else ``(message, valid choices or None)``, so the caller can raise
a :class:`~minibehavior_abil.spec.errors.SpecError` pointing at the right key and line.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.vocabulary import ABILITIES, PREDICATE_ARITY

Problem = tuple[str, Iterable[str] | None] | None


def check_categories(
    categories: Iterable[str], slot: str, catalog: Catalog, task_categories: list[str], context: str
) -> Problem:
    """Categories of one variable: known to the catalog and the task, of the slot's kind, with the ability."""
    for cat in categories:
        if cat not in catalog:
            return f"unknown category {cat!r}", catalog.names()
        if cat not in task_categories:
            return f"the task has no instance of category {cat!r}", task_categories
        kind = "furniture" if catalog[cat].furniture else "item"
        if slot != "object" and kind != slot:
            return (
                f"category {cat!r} is {'furniture' if kind == 'furniture' else 'an item'}, but {context} "
                f"expects {'an item' if slot == 'item' else 'furniture'} there",
                None,
            )
        if context in ABILITIES and context not in catalog[cat].abilities:
            return f"category {cat!r} has no ability {context!r}", catalog[cat].abilities
    return None


def check_condition(
    expr: logic.Expr, free: set[str], tracked: set[str], catalog: Catalog, task_categories: list[str]
) -> Problem:
    """A node condition or edge guard: bound variables, known categories, tracked predicates, arities."""
    unbound = sorted(logic.free_variables(expr) - free)
    if unbound:
        return (
            f"variable {unbound[0]} is not bound by a quantifier{' or the edge args' if free else ''}",
            None,
        )
    for cat in sorted(logic.quantified_types(expr)):
        if cat not in catalog:
            return f"unknown category {cat!r}", catalog.names()
        if cat not in task_categories:
            return f"the task has no instance of category {cat!r}", task_categories
    for atom in logic.iter_atoms(expr):
        if atom.pred == logic.EQUALS:
            if len(atom.args) != 2:
                return f"(= a b) takes 2 arguments, got {len(atom.args)}", None
            continue
        if atom.pred not in PREDICATE_ARITY:
            return f"unknown predicate {atom.pred!r}", PREDICATE_ARITY
        if atom.pred not in tracked:
            return f"predicate {atom.pred!r} is not tracked: add a template for it to predicates", sorted(
                tracked
            )
        if len(atom.args) != PREDICATE_ARITY[atom.pred]:
            return (
                f"({atom.pred} ...) takes {PREDICATE_ARITY[atom.pred]} argument(s), got {len(atom.args)}",
                None,
            )
    return None


def rename(atom: logic.Atom, mapping: Mapping[str, str]) -> logic.Atom:
    """The atom with variables replaced by ``mapping`` (wildcards and unmapped names kept)."""
    return logic.Atom(atom.pred, tuple(mapping.get(a, a) for a in atom.args))
