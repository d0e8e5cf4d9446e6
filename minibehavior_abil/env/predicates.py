"""Ground-truth predicates: the one definition of ``ontop``, ``inside``, ``nextto``, ... used everywhere.

Goals, the sampler, ``goal_fraction``, ``info["facts"]``, the expert and the tests all call this module.
Semantics are documented in docs/architecture.md, section 1.
"""

from __future__ import annotations

from collections.abc import Callable

from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World
from minibehavior_abil.spec.vocabulary import ABILITIES, PREDICATE_ARITY

Fact = tuple[str, ...]


def ontop(world: World, a: Obj, b: Obj) -> bool:
    """``a`` is an item at or above ``b``'s top level in a cell ``b`` covers (items: above ``b``, through stacks).

    As in the original's cell order (item@2, furn@2, item@1, furn@1, ...), an item at the furniture's own top
    level counts: a book dropped into a shelf's level 1, an item inside a box or sink, at level 2 of a cabinet.
    """
    if a.furniture or a.pos is None or b.pos is None or a is b:
        return False
    if b.furniture:
        return world.furn[a.pos[0]][a.pos[1]] is b and a.level >= b.category.top_level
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
assert set(PREDICATE_ARITY) == IMPLEMENTED, "every declared predicate must be implemented and vice versa"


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


def furniture_facts(world: World) -> frozenset[Fact]:
    """Facts between pieces of furniture (``nextto``); furniture never moves, so these hold all episode."""
    facts: set[Fact] = set()
    pieces = [o for o in world.objects if o.furniture and o.pos is not None]
    for i, a in enumerate(pieces):
        for b in pieces[i + 1 :]:
            if nextto(world, a, b):
                facts.update((("nextto", a.name, b.name), ("nextto", b.name, a.name)))
    return frozenset(facts)


def all_facts(world: World, static: frozenset[Fact] | None = None) -> frozenset[Fact]:
    """Every true ground atom of the world (privileged information).

    Equivalent to asking :func:`holds` for every grounded atom (a test checks this), but linear in the
    number of items: relations are only possible between objects that share or touch a cell. ``static`` is
    :func:`furniture_facts` of the same episode, computed once by the caller.
    """
    facts: set[Fact] = set(furniture_facts(world) if static is None else static)
    carrying = world.carrying
    if carrying is None:
        facts.add(("handsfree",))
    else:
        facts.update((("inhand", carrying.name), ("inreach", carrying.name)))
    front = world.front_pos()
    faced = world.furn[front[0]][front[1]] if world.in_bounds(*front) else None
    if faced is not None:
        facts.add(("inreach", faced.name))
    for obj in world.objects:
        for state, value in obj.states.items():
            if value:
                facts.add((state, obj.name))
        if obj.pos is not None and not obj.furniture:
            _placed_item_facts(world, obj, front, facts)
    return frozenset(facts)


def _placed_item_facts(world: World, obj: Obj, front: tuple[int, int], facts: set[Fact]) -> None:
    """Add the relations of an item lying in the grid: to its cell's furniture and items, and its neighbours."""
    furn, items = world.furn, world.items
    assert obj.pos is not None, f"{obj.name} is carried, not placed"
    x, y = obj.pos
    name, level, cell = obj.name, obj.level, items[x][y]
    piece = furn[x][y]
    if piece is not None:
        _item_and_furniture(name, level, piece, facts)
    if level == 0 and (piece is None or 0 not in piece.category.levels):
        facts.add(("onfloor", name))
    if obj.pos == front and not world.closed_container(obj):
        facts.add(("inreach", name))
    for other in cell:
        if other is not None and other is not obj:
            facts.add(("atsamelocation", name, other.name))
            if level > other.level:
                facts.add(("ontop", name, other.name))
    for dx, dy in DIR_TO_VEC:
        nx, ny = x + dx, y + dy
        neighbour = furn[nx][ny]
        if neighbour is not None and neighbour is not piece:
            facts.update((("nextto", name, neighbour.name), ("nextto", neighbour.name, name)))
        for other in items[nx][ny]:
            if other is not None:
                facts.add(("nextto", name, other.name))


def _item_and_furniture(name: str, level: int, piece: Obj, facts: set[Fact]) -> None:
    category = piece.category
    facts.update((("atsamelocation", name, piece.name), ("atsamelocation", piece.name, name)))
    if level in category.contain_levels:
        facts.add(("inside", name, piece.name))
    if level >= category.top_level:  # inside at the top level is on top too (see ontop)
        facts.add(("ontop", name, piece.name))
    elif level < category.bottom_level:
        facts.add(("under", name, piece.name))
