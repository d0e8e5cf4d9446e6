"""Realising an operator: the cells to face and the effect primitive, read from the operator's ``execute``.

The vocabulary is small and generic (docs/knowledge.md): ``face: ?x`` targets the cells of object ``?x``;
``face_free_floor_next_to: ?q`` the empty floor cells edge-adjacent to ``?q``. ``then`` names the primitive:
``pickup`` (``pickup_k`` at the item's level), ``drop_on`` (``drop_k`` at the first free level above the
target), ``drop_under`` (below the furniture's lowest level), ``drop_in``, ``drop_0``, ``open``, ``close``,
``toggle``, ``slice`` or ``cook``. :func:`predict` simulates a primitive on a copy of the world, so the expert
only commits to a target whose outcome is exactly the edge's successor state.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from minibehavior_abil.env import actions, dynamics, predicates
from minibehavior_abil.env.actions import Action, drop_in_levels, drop_levels
from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World
from minibehavior_abil.spec.knowledge.kb import Edge

Fact = tuple[str, ...]
Target = tuple[tuple[int, int], int]
"""A cell to face and the effect primitive to emit there."""

_SIMPLE = {
    "open": Action.open,
    "close": Action.close,
    "toggle": Action.toggle,
    "slice": Action.slice,
    "cook": Action.cook,
    "drop_in": Action.drop_in,
}


def _drop_level(world: World, cell: tuple[int, int], target: Obj, then: str) -> int | None:
    levels = drop_levels(world, *cell)
    if then == "drop_on":
        top = target.category.top_level if target.furniture else target.level
        above = [lv for lv in levels if lv > top]
        return min(above) if above else None
    if then == "drop_under":
        below = [lv for lv in levels if lv < target.category.bottom_level] if target.furniture else []
        return min(below) if below else None
    return 0 if 0 in levels and world.furn[cell[0]][cell[1]] is None else None


def _face_cells(world: World, target: Obj, mode: str) -> list[tuple[int, int]]:
    if mode == "face":
        return list(target.cells)
    own = set(target.cells)
    out = []
    for x, y in target.cells:
        for dx, dy in DIR_TO_VEC:
            cell = (x + dx, y + dy)
            if cell not in own and cell not in out and world.in_bounds(*cell) and world.is_empty(*cell):
                out.append(cell)
    return out


def targets(world: World, edge: Edge, binding: dict[str, str]) -> list[Target]:
    """Every (cell, primitive) that could realise ``edge`` under ``binding`` in ``world`` (unverified)."""
    target = world.by_name[binding[edge.execute.var]]
    if target.pos is None:
        return []
    then = edge.execute.then
    out: list[Target] = []
    for cell in _face_cells(world, target, edge.execute.mode):
        if then == "pickup":
            action = Action.pickup_0 + target.level
        elif then in _SIMPLE:
            if then == "drop_in" and not drop_in_levels(world, *cell):
                continue
            action = _SIMPLE[then]
        else:
            level = _drop_level(world, cell, target, then)
            if level is None:
                continue
            action = Action.drop_0 + level
        if action in edge.effect_actions:
            out.append((cell, int(action)))
    return out


def project(world: World, atoms: Sequence[Fact]) -> frozenset[Fact]:
    """The tracked atoms that hold in ``world``."""
    holds = predicates.holds
    return frozenset(atom for atom in atoms if holds(world, atom))


def simulate(
    world: World, pose: tuple[tuple[int, int], int], action: int, rng: np.random.Generator
) -> World | None:
    """A copy of ``world`` after emitting ``action`` from ``pose`` (``None`` if the action would fail)."""
    twin = world.copy()
    twin.agent_pos, twin.agent_dir = pose
    if not actions.apply(twin, action, rng):
        return None
    dynamics.update(twin, dynamics.build_index(twin))
    return twin
