"""Check that the spatial atoms of a task's init and goal are possible for the categories they name.

``(inside x f)`` needs a furniture with ``contain_levels``, ``(under x f)`` one that leaves a level free below
it, and only items are ever inside, on top of or under something (docs/architecture.md section 1). Without
this check such a goal only shows up as a sampler that finds no layout ("some object cannot be reached").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog, ObjectCategory

PLACEMENTS = ("ontop", "inside", "under")


def variable_types(expr: logic.Expr) -> dict[str, tuple[str, ...]]:
    """Quantified variable -> the categories it ranges over."""
    out: dict[str, tuple[str, ...]] = {}
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, logic.Exists | logic.Forall | logic.ForN):
            out[node.var] = node.types
            stack.append(node.body)
        elif isinstance(node, logic.Not):
            stack.append(node.item)
        elif isinstance(node, logic.And | logic.Or | logic.Exactly):
            stack.extend(node.items)
        elif isinstance(node, logic.Imply):
            stack.extend((node.premise, node.conclusion))
    return out


def _categories(arg: str, by_category: Mapping[str, Sequence[str]], variables: dict) -> tuple[str, ...]:
    """The categories an argument can stand for: a variable's types, a category, or an instance's category."""
    if arg.startswith("?"):
        return tuple(variables.get(arg, ()))
    if arg in by_category:
        return (arg,)
    return tuple(cat for cat, names in by_category.items() if arg in names)


def _target_problem(pred: str, category: ObjectCategory) -> str | None:
    if pred == "inside" and not category.contain_levels:
        return f"{category.name} cannot contain anything (its catalog entry has no contain_levels)"
    if pred == "under" and (not category.furniture or category.bottom_level == 0):
        return f"nothing fits under {category.name} (it leaves no level free below it)"
    return None


def relation_problem(
    expr: logic.Expr, by_category: Mapping[str, Sequence[str]], catalog: Catalog
) -> tuple[str, list[str] | None] | None:
    """The first impossible placement atom in ``expr`` as ``(message, valid choices)``, or ``None``.

    Args:
        expr: an init entry or a goal (lifted or ground); names are already known to resolve.
        by_category: the task's instances per category.
        catalog: the object catalog.
    """
    variables = variable_types(expr)
    for atom in logic.iter_atoms(expr):
        if atom.pred not in PLACEMENTS or len(atom.args) != 2:
            continue
        shown = f"({atom.pred} {' '.join(atom.args)})"
        for category in _categories(atom.args[0], by_category, variables):
            if category in catalog and catalog[category].furniture:
                return f"{shown}: {category} is furniture; only items are {atom.pred} something", None
        for category in _categories(atom.args[1], by_category, variables):
            problem = category in catalog and _target_problem(atom.pred, catalog[category])
            if problem:
                able = [c for c in by_category if c in catalog and not _target_problem(atom.pred, catalog[c])]
                return f"{shown}: {problem}", able
    return None
