"""Reachability of a sampled layout: which cells the agent can walk to, and whether every object can be faced.

The sampler keeps only layouts that pass :func:`solvable`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Collection, Sequence
from dataclasses import dataclass

from minibehavior_abil.env.predicates import holds
from minibehavior_abil.env.world import DIR_TO_VEC, World

NEXTTO_SPARE = 1
"""Free ring cells a ``nextto`` demand keeps in reserve, so the last drops around a piece still leave a way out."""


@dataclass(frozen=True)
class Demand:
    """Goal atoms that need room at one piece of furniture: ``relation`` is ontop, inside or nextto.

    For ontop and inside only their number counts (a ground ``forn`` keeps ``n`` of its atoms).
    """

    relation: str
    furniture: str
    atoms: tuple[tuple[str, ...], ...]


def reachable_cells(world: World) -> set[tuple[int, int]]:
    """Cells the agent can walk to from where it stands (items and furniture block; beds do not)."""
    start = world.agent_pos
    seen = {start}
    queue = deque([start])
    while queue:
        x, y = queue.popleft()
        for dx, dy in DIR_TO_VEC:
            nxt = (x + dx, y + dy)
            if nxt not in seen and world.in_bounds(*nxt) and world.is_walkable(*nxt):
                seen.add(nxt)
                queue.append(nxt)
    return seen


def _faceable(cell: tuple[int, int], reach: set[tuple[int, int]]) -> bool:
    return any((cell[0] + dx, cell[1] + dy) in reach for dx, dy in DIR_TO_VEC)


def solvable(world: World, demands: tuple[Demand, ...] = (), exempt: Collection[str] = ()) -> bool:
    """Every object can be faced from a reachable cell, and the furniture the goal fills has room enough.

    Room is counted over the furniture's faceable cells only: a cell holds ``len(contain_levels)`` items
    inside it, and ``2 - top_level`` items stacked on top of it. Items the goal puts *next to* a piece of
    furniture and that do not lie on the floor there yet need free floor cells around it that can be faced from outside that
    ring: items dropped on the ring block it, so a ring cell reachable only through other ring cells would be
    walled in, and one ring cell is kept spare while any is still needed. The expert checks this after each step it considers, so it never walls itself out; objects in
    ``exempt`` (the goal needs nothing more of them) may be walled in.
    """
    reach = reachable_cells(world)
    for obj in world.objects:
        if obj.pos is None or obj.name in exempt:
            continue
        if not any(_faceable(cell, reach) for cell in obj.cells):
            return False
    for demand in demands:
        piece = world.by_name[demand.furniture]
        relation, needed = demand.relation, len(demand.atoms)
        if relation == "nextto":
            needed = sum(1 for atom in demand.atoms if not _laid(world, atom))
            room = len(_ring_faceable_from_outside(world, piece.cells, reach))
        else:
            per_cell = (
                len(piece.category.contain_levels) if relation == "inside" else 2 - piece.category.top_level
            )
            room = per_cell * sum(1 for cell in piece.cells if _faceable(cell, reach))
        if room < needed + (NEXTTO_SPARE if relation == "nextto" and needed else 0):
            return False
    return True


def _laid(world: World, atom: tuple[str, ...]) -> bool:
    """The ``nextto`` atom holds with its item on the floor (not, say, by chance inside a refrigerator cell)."""
    return holds(world, atom) and holds(world, ("onfloor", atom[1]))


def _ring_faceable_from_outside(
    world: World, cells: Sequence[tuple[int, int]], reach: set[tuple[int, int]]
) -> list[tuple[int, int]]:
    """Empty floor cells edge-adjacent to ``cells`` that a reachable cell off that ring faces."""
    own = set(cells)
    ring = {
        (x + dx, y + dy)
        for x, y in cells
        for dx, dy in DIR_TO_VEC
        if (x + dx, y + dy) not in own and world.in_bounds(x + dx, y + dy)
    }
    free = [cell for cell in sorted(ring) if world.is_empty(*cell)]
    return [
        (x, y)
        for x, y in free
        if any((x + dx, y + dy) in reach and (x + dx, y + dy) not in ring for dx, dy in DIR_TO_VEC)
    ]


def cuts_off_floor(world: World, twin: World, cell: tuple[int, int], open_floor: int) -> bool:
    """Whether the step from ``world`` to ``twin`` blocked ``cell`` and cut other free floor off from the agent
    too (``open_floor``: how many cells the agent reached in ``world``)."""
    if not world.is_walkable(*cell) or twin.is_walkable(*cell):
        return False
    return len(reachable_cells(twin)) < open_floor - 1
