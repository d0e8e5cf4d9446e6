"""Ground-truth predicates: the one definition of ``ontop``, ``inside``, ``nextto``, ... used everywhere.

Goals, the sampler, ``goal_fraction``, ``info["facts"]``, the expert and the tests all call this module.
Semantics are documented in docs/architecture.md, section 1.
"""

from __future__ import annotations

from collections.abc import Callable

from minibehavior_abil.env.world import Obj, World
from minibehavior_abil.spec.vocabulary import ABILITIES, PREDICATE_ARITY

Fact = tuple[str, ...]


def _top(obj: Obj) -> int:
    return obj.category.top_level if obj.furniture else obj.level


def ontop(world: World, a: Obj, b: Obj) -> bool:
    """``a`` is an item above ``b``'s top in a cell ``b`` covers (through stacks)."""
    if a.furniture or a.pos is None or b.pos is None or a is b:
        return False
    if b.furniture:
        return world.furn[a.pos[0]][a.pos[1]] is b and a.level > b.category.top_level
    return a.pos == b.pos and a.level > b.level


def inside(world: World, a: Obj, b: Obj) -> bool:
    """``a`` is an item at one of furniture ``b``'s contain levels, in one of its cells."""
    if a.furniture or not b.furniture or a.pos is None:
        return False
    return world.furn[a.pos[0]][a.pos[1]] is b and a.level in b.category.contain_levels


def under(world: World, a: Obj, b: Obj) -> bool:
    """``a`` is an item below furniture ``b``'s lowest level, in one of its cells (under a table)."""
    if a.furniture or not b.furniture or a.pos is None:
        return False
    return world.furn[a.pos[0]][a.pos[1]] is b and a.level < b.category.bottom_level


def _rect(obj: Obj) -> tuple[int, int, int, int]:
    assert obj.pos is not None
    w, h = obj.category.footprint
    return obj.pos[0], obj.pos[1], obj.pos[0] + w, obj.pos[1] + h


def nextto(world: World, a: Obj, b: Obj) -> bool:
    """Bounding rectangles are edge-adjacent (4-neighbourhood, no overlap); neither carried."""
    if a is b or a.pos is None or b.pos is None:
        return False
    ax0, ay0, ax1, ay1 = _rect(a)
    bx0, by0, bx1, by1 = _rect(b)
    x_overlap = ax0 < bx1 and bx0 < ax1
    y_overlap = ay0 < by1 and by0 < ay1
    if x_overlap and y_overlap:
        return False
    x_touch = ax1 == bx0 or bx1 == ax0
    y_touch = ay1 == by0 or by1 == ay0
    return (x_touch and y_overlap) or (y_touch and x_overlap)


def atsamelocation(world: World, a: Obj, b: Obj) -> bool:
    """They share a cell (levels ignored); neither carried."""
    if a is b or a.pos is None or b.pos is None:
        return False
    if not a.furniture and not b.furniture:
        return a.pos == b.pos
    return bool(set(a.cells) & set(b.cells))


def onfloor(world: World, a: Obj) -> bool:
    """An item at level 0 of a cell whose level 0 holds no furniture (really on the floor)."""
    if a.furniture or a.pos is None or a.level != 0:
        return False
    return not world.has_furniture_slot(a.pos[0], a.pos[1], 0)


def inhand(world: World, a: Obj) -> bool:
    """The agent carries ``a``."""
    return world.carrying is a


def inreach(world: World, a: Obj) -> bool:
    """``a`` is carried, or is in the faced cell and not inside a closed container."""
    if world.carrying is a:
        return True
    if a.pos is None:
        return False
    front = world.front_pos()
    if a.furniture:
        return world.in_bounds(*front) and world.furn[front[0]][front[1]] is a
    return a.pos == front and not world.closed_container(a)


def handsfree(world: World) -> bool:
    """The agent carries nothing."""
    return world.carrying is None


BINARY: dict[str, Callable[[World, Obj, Obj], bool]] = {
    "ontop": ontop,
    "inside": inside,
    "under": under,
    "nextto": nextto,
    "atsamelocation": atsamelocation,
}
UNARY: dict[str, Callable[[World, Obj], bool]] = {"onfloor": onfloor, "inhand": inhand, "inreach": inreach}
NULLARY: dict[str, Callable[[World], bool]] = {"handsfree": handsfree}

IMPLEMENTED = set(BINARY) | set(UNARY) | set(NULLARY) | set(ABILITIES)
assert IMPLEMENTED == set(PREDICATE_ARITY), "every declared predicate must be implemented and vice versa"


def holds(world: World, fact: Fact) -> bool:
    """Truth of one ground atom, e.g. ``holds(world, ("ontop", "book_0", "shelf_0"))``."""
    pred = fact[0]
    if pred in BINARY:
        return BINARY[pred](world, world.by_name[fact[1]], world.by_name[fact[2]])
    if pred in UNARY:
        return UNARY[pred](world, world.by_name[fact[1]])
    if pred in NULLARY:
        return NULLARY[pred](world)
    return world.by_name[fact[1]].states.get(pred, False)


def all_facts(world: World) -> frozenset[Fact]:
    """Every true ground atom of the world (privileged information)."""
    facts: set[Fact] = set()
    if world.carrying is None:
        facts.add(("handsfree",))
    by_cell: dict[tuple[int, int], list[Obj]] = {}
    for obj in world.objects:
        for state, value in obj.states.items():
            if value:
                facts.add((state, obj.name))
        for name, fn in UNARY.items():
            if fn(world, obj):
                facts.add((name, obj.name))
        for cell in obj.cells:
            by_cell.setdefault(cell, []).append(obj)
    for group in by_cell.values():
        for a in group:
            for b in group:
                if a is b:
                    continue
                facts.add(("atsamelocation", a.name, b.name))
                for name in ("ontop", "inside", "under"):
                    if BINARY[name](world, a, b):
                        facts.add((name, a.name, b.name))
    placed = [o for o in world.objects if o.pos is not None]
    for i, a in enumerate(placed):
        for b in placed[i + 1 :]:
            if nextto(world, a, b):
                facts.add(("nextto", a.name, b.name))
                facts.add(("nextto", b.name, a.name))
    return frozenset(facts)
