"""The fifteen primitive actions (Mini-BEHAVIOR's indices), their preconditions and effects.

Failed actions are silent no-ops that still cost a step; :func:`apply` returns whether the action succeeded.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum

import numpy as np

from minibehavior_abil.env.world import NUM_LEVELS, Obj, World


class Action(IntEnum):
    """Primitive actions, with the original Mini-BEHAVIOR indices."""

    left = 0
    right = 1
    forward = 2
    toggle = 3
    open = 4
    close = 5
    slice = 6
    cook = 7
    drop_in = 8
    pickup_0 = 9
    pickup_1 = 10
    pickup_2 = 11
    drop_0 = 12
    drop_1 = 13
    drop_2 = 14


NAVIGATION = (Action.left, Action.right, Action.forward)
PICKUPS = (Action.pickup_0, Action.pickup_1, Action.pickup_2)
DROPS = (Action.drop_0, Action.drop_1, Action.drop_2)


def _reachable(world: World, obj: Obj) -> bool:
    return obj.furniture or not world.closed_container(obj)


def _first_front(world: World, allowed: Callable[[Obj], bool]) -> Obj | None:
    for obj in world.iter_front():
        if _reachable(world, obj) and allowed(obj):
            return obj
    return None


def drop_levels(world: World, x: int, y: int) -> list[int]:
    """Levels where ``drop_k`` may put an item: both slots empty and something directly below.

    Nothing can be dropped on a wall or in a doorway (the original's doors filled every level).
    """
    if world.wall[x][y] or world.door[x][y]:
        return []
    levels = []
    for level in range(NUM_LEVELS):
        if world.items[x][y][level] is not None or world.has_furniture_slot(x, y, level):
            continue
        below = (
            level == 0
            or world.items[x][y][level - 1] is not None
            or world.has_furniture_slot(x, y, level - 1)
        )
        if below:
            levels.append(level)
    return levels


def drop_in_levels(world: World, x: int, y: int) -> list[int]:
    """Levels where ``drop_in`` may put an item: an open container level, filled bottom-up."""
    piece = world.furn[x][y]
    if piece is None or not piece.category.contain_levels or not piece.states.get("open", True):
        return []
    cell = world.items[x][y]
    return [
        level
        for level in piece.category.contain_levels
        if cell[level] is None and (level == 0 or cell[level - 1] is not None)
    ]


def _turn(world: World, delta: int) -> bool:
    world.agent_dir = (world.agent_dir + delta) % 4
    return True


def _forward(world: World) -> bool:
    x, y = world.front_pos()
    if not world.in_bounds(x, y) or not world.is_walkable(x, y):
        return False
    world.agent_pos = (x, y)
    return True


def _set_state(world: World, action: str, state: str, value: bool | None) -> bool:
    target = _first_front(world, lambda o: action in o.category.actions and state in o.states)
    if target is None:
        return False
    target.states[state] = (not target.states[state]) if value is None else value
    return True


def _slice(world: World) -> bool:
    held = world.carrying
    if held is None or "slicer" not in held.category.roles:
        return False
    return _set_state(world, "slice", "sliced", True)


def _cook(world: World) -> bool:
    # Fixed: the original looked for a switched-on stove in the agent's own cell, so cooking never worked.
    held = world.carrying
    x, y = world.front_pos()
    piece = world.furn[x][y]
    if held is None or "cookware" not in held.category.roles or piece is None:
        return False
    if "heat_source" not in piece.category.roles or not piece.states.get("toggled_on", False):
        return False
    return _set_state(world, "cook", "cooked", True)


def _pickup(world: World, level: int) -> bool:
    if world.carrying is not None:
        return False
    x, y = world.front_pos()
    obj = world.items[x][y][level]
    if obj is None or not obj.category.pickable or world.closed_container(obj):
        return False
    world.remove_item(obj)
    world.carrying = obj
    return True


def _drop(world: World, level: int) -> bool:
    held = world.carrying
    if held is None or "drop" not in held.category.actions:
        return False
    x, y = world.front_pos()
    if level not in drop_levels(world, x, y):
        return False
    world.put_item(held, x, y, level)
    world.carrying = None
    return True


def _drop_in(world: World, rng: np.random.Generator) -> bool:
    held = world.carrying
    if held is None or "drop_in" not in held.category.actions:
        return False
    x, y = world.front_pos()
    levels = drop_in_levels(world, x, y)
    if not levels:
        return False
    # Fixed: the original drew this from NumPy's global RNG; with bottom-up filling there is one choice.
    level = levels[0] if len(levels) == 1 else int(rng.choice(levels))
    world.put_item(held, x, y, level)
    world.carrying = None
    return True


def apply(world: World, action: int, rng: np.random.Generator) -> bool:
    """Apply one primitive action to ``world``; return True if it succeeded."""
    match action:
        case Action.left:
            return _turn(world, -1)
        case Action.right:
            return _turn(world, 1)
        case Action.forward:
            return _forward(world)
        case Action.toggle:
            return _set_state(world, "toggle", "toggled_on", None)
        case Action.open:
            return _set_state(world, "open", "open", True)
        case Action.close:
            return _set_state(world, "close", "open", False)
        case Action.slice:
            return _slice(world)
        case Action.cook:
            return _cook(world)
        case Action.drop_in:
            return _drop_in(world, rng)
        case Action.pickup_0 | Action.pickup_1 | Action.pickup_2:
            return _pickup(world, action - Action.pickup_0)
        case Action.drop_0 | Action.drop_1 | Action.drop_2:
            return _drop(world, action - Action.drop_0)
    raise ValueError(
        f"unknown action {action!r}; valid: 0..{len(Action) - 1} ({', '.join(a.name for a in Action)})"
    )
