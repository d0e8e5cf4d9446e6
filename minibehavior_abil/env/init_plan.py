"""What a layout must satisfy: a task's initial atoms grounded and grouped per object, and the goal's demands.

:mod:`minibehavior_abil.env.placement` places objects to satisfy an :class:`InitPlan`;
:mod:`minibehavior_abil.env.sampler` draws layouts until one is valid.
"""

from __future__ import annotations

from dataclasses import dataclass

from minibehavior_abil.env.reachability import Demand
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.task import TaskSpec

PLACEMENTS = ("onfloor", "ontop", "inside", "under")
Fact = tuple[str, ...]


class SamplingError(RuntimeError):
    """No valid layout was found (the task's placements are impossible or too crowded)."""


@dataclass(frozen=True)
class InitPlan:
    """The grounded initial atoms of a task, grouped per object."""

    placement: dict[str, tuple[str, str | None]]  # object -> (predicate, target instance/category or None)
    rooms: dict[str, int]
    states: tuple[tuple[str, str, bool], ...]  # (state, object, value)
    demands: tuple[
        Demand, ...
    ] = ()  # what the goal puts on top of / inside / next to each piece of furniture
    goal: logic.Expr | None = None  # the grounded goal: a layout where it already holds is resampled


def plan_init(spec: TaskSpec, catalog: Catalog) -> InitPlan:
    """Ground the init entries (``and`` and ``forall`` over instances, nested) and group the literals per object."""
    placement: dict[str, tuple[str, str | None]] = {}
    rooms: dict[str, int] = {}
    states: list[tuple[str, str, bool]] = []
    for expr in spec.init:
        for atom in logic.conjuncts(logic.ground(expr, spec.objects_by_category())):
            value = not isinstance(atom, logic.Not)
            fact = (atom.item if isinstance(atom, logic.Not) else atom).fact()  # type: ignore[union-attr]
            if fact[0] == "inroom":
                rooms[fact[1]] = int(fact[2])
            elif fact[0] in PLACEMENTS:
                where = (fact[0], fact[2] if len(fact) > 2 else None)
                if placement.get(fact[1], where) != where:  # a nested forall may repeat the same placement
                    raise SamplingError(f"{spec.path}: {fact[1]} has two placements in init")
                placement[fact[1]] = where
            else:
                states.append((fact[0], fact[1], value))
    return InitPlan(placement, rooms, tuple(states), goal_demands(spec, catalog), spec.grounded_goal())


def goal_demands(spec: TaskSpec, catalog: Catalog) -> tuple[Demand, ...]:
    """The goal atoms (top-level conjuncts) that put items on top of / inside / next to each piece of furniture.

    An item the goal puts next to an item of a ``nextto`` demand counts for that demand too: it may take a
    cell of the ring around the furniture.
    """
    counts: dict[tuple[str, str], dict[str, Fact]] = {}
    furniture = {name for name, cat in spec.instances() if catalog[cat].furniture}
    atoms = [_single(part) for part in logic.conjuncts(spec.grounded_goal())]
    relations = ("ontop", "inside", "nextto")
    for part in atoms:
        if isinstance(part, logic.Atom) and part.pred in relations and part.args[1] in furniture:
            counts.setdefault((part.pred, part.args[1]), {})[part.args[0]] = part.fact()
    for part in atoms:
        if isinstance(part, logic.Atom) and part.pred == "nextto" and part.args[1] not in furniture:
            for (relation, _), items in counts.items():
                if relation == "nextto" and part.args[1] in items:
                    items.setdefault(part.args[0], part.fact())
    demands = [Demand(rel, name, tuple(items.values())) for (rel, name), items in sorted(counts.items())]
    return tuple(demands) + _counted_demands(atoms, furniture)


def _counted_demands(parts: list[logic.Expr], furniture: set[str]) -> tuple[Demand, ...]:
    """``(exactly (n) (ontop x1 f) (ontop x2 f) ...)`` (a ground ``forn``) needs room for ``n`` items at ``f``."""
    out = []
    for part in parts:
        if not isinstance(part, logic.Exactly) or not part.count:
            continue
        facts = {item.fact() for item in part.items if isinstance(item, logic.Atom)}
        targets = {(fact[0], fact[2]) for fact in facts if len(fact) == 3}
        if len(facts) == len(part.items) and len(targets) == 1:
            relation, name = targets.pop()
            if relation in ("ontop", "inside") and name in furniture:
                out.append(Demand(relation, name, tuple(sorted(facts))[: part.count]))
    return tuple(out)


def _single(part: logic.Expr) -> logic.Expr:
    """A one-way disjunction (``exists`` over a single instance) is its only disjunct."""
    return part.items[0] if isinstance(part, logic.Or) and len(part.items) == 1 else part
