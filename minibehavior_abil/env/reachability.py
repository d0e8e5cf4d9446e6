"""Reachability of a sampled layout: which cells the agent can walk to, and whether every object can be faced.

The sampler keeps only layouts that pass :func:`solvable`.
"""

from __future__ import annotations

from collections import deque

from minibehavior_abil.env.world import DIR_TO_VEC, World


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


def solvable(world: World, demands: tuple[tuple[str, str, int], ...] = ()) -> bool:
    """Every object can be faced from a reachable cell, and the furniture the goal fills has room enough.

    Room is counted over the furniture's faceable cells only: a cell holds ``len(contain_levels)`` items
    inside it, and ``2 - top_level`` items stacked on top of it.
    """
    reach = reachable_cells(world)
    for obj in world.objects:
        if obj.pos is not None and not any(_faceable(cell, reach) for cell in obj.cells):
            return False
    for relation, name, needed in demands:
        piece = world.by_name[name]
        per_cell = (
            len(piece.category.contain_levels) if relation == "inside" else 2 - piece.category.top_level
        )
        if per_cell * sum(1 for cell in piece.cells if _faceable(cell, reach)) < needed:
            return False
    return True
