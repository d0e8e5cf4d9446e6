"""Observation wrappers: Mini-BEHAVIOR's 32-channel grid encoding (full or egocentric) and RGB frames.

Grid encoding (Mini-BEHAVIOR ``BehaviorGrid.encode``, reference section 1.10), per cell, indexed ``[x, y]``:

======== ==================================================================================================
channel  content
======== ==================================================================================================
0        type of the cell's furniture: :data:`EMPTY` if none, :data:`WALL`, :data:`DOOR` (an open doorway),
         or the category's catalog index + :data:`CATEGORY_OFFSET`; full view: :data:`AGENT` in the agent cell
1-4      furniture states ``dusty, open, stained, toggled_on`` (0/1; 0 when the category lacks the state);
         full view: channel 1 of the agent cell is its direction (0..3)
5        type of the level-0 item (:data:`EMPTY` if none, else catalog index + :data:`CATEGORY_OFFSET`)
6-13     its states ``cooked, dusty, frozen, open, sliced, soaked, stained, toggled_on`` (the original order)
14, 15-22  the same for level 1
23, 24-31  the same for level 2
======== ==================================================================================================

Type indices: ``0`` unseen (reserved; nothing is occluded), ``1`` empty, ``2`` wall, ``3`` door, ``4`` agent,
then ``catalog index + 4`` (catalog indices start at 1, so the first category is 5). The item the agent carries
is written into the level-0 item channels of the agent's cell (the agent never stands on an item). Unlike the
original, items inside a *closed* container are not encoded: their slot reads as empty.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.render import render_frame
from minibehavior_abil.env.world import DIR_TO_VEC, NUM_LEVELS, Obj, World
from minibehavior_abil.spec.catalog import MAX_CATEGORY_ID

UNSEEN, EMPTY, WALL, DOOR, AGENT = 0, 1, 2, 3, 4
CATEGORY_OFFSET = 4
FURNITURE_STATES: tuple[str, ...] = ("dusty", "open", "stained", "toggled_on")
ITEM_STATES: tuple[str, ...] = (
    "cooked",
    "dusty",
    "frozen",
    "open",
    "sliced",
    "soaked",
    "stained",
    "toggled_on",
)
ITEM_STRIDE = 1 + len(ITEM_STATES)  # 9
NUM_CHANNELS = 1 + len(FURNITURE_STATES) + NUM_LEVELS * ITEM_STRIDE  # 32
VIEW_SIZE = 7


def item_channel(level: int) -> int:
    """First channel (the type) of the item slot at ``level``.

    >>> [item_channel(level) for level in range(3)]
    [5, 14, 23]
    """
    return 1 + len(FURNITURE_STATES) + level * ITEM_STRIDE


def _write_item(cell: np.ndarray, level: int, obj: Obj) -> None:
    base = item_channel(level)
    cell[base] = obj.category.index + CATEGORY_OFFSET
    for i, name in enumerate(ITEM_STATES):
        cell[base + 1 + i] = obj.states.get(name, False)


def encode_grid(world: World, mark_agent: bool = True) -> np.ndarray:
    """The whole grid as a ``(width, height, 32)`` uint8 array (see the module docstring).

    Args:
        world: the state to encode.
        mark_agent: write :data:`AGENT` and the direction into channels 0-1 of the agent's cell (full view).
    """
    grid = np.zeros((world.width, world.height, NUM_CHANNELS), dtype=np.uint8)
    grid[:, :, 0] = EMPTY
    for level in range(NUM_LEVELS):
        grid[:, :, item_channel(level)] = EMPTY
    grid[np.asarray(world.wall, dtype=bool), 0] = WALL
    grid[np.asarray(world.door, dtype=bool), 0] = DOOR
    for obj in world.objects:
        if obj.pos is None:
            continue
        if obj.furniture:
            states = [obj.states.get(name, False) for name in FURNITURE_STATES]
            for x, y in obj.cells:
                grid[x, y, 0] = obj.category.index + CATEGORY_OFFSET
                grid[x, y, 1:5] = states
        elif not world.closed_container(obj):
            _write_item(grid[obj.pos[0], obj.pos[1]], obj.level, obj)
    ax, ay = world.agent_pos
    if world.carrying is not None:
        _write_item(grid[ax, ay], 0, world.carrying)
    if mark_agent:
        grid[ax, ay, 0] = AGENT
        grid[ax, ay, 1] = world.agent_dir
    return grid


def egocentric_view(grid: np.ndarray, world: World, size: int = VIEW_SIZE) -> np.ndarray:
    """The ``size`` x ``size`` view ahead of the agent, rotated so that it looks up (-y).

    The agent sits at view cell ``(size // 2, size - 1)``; cells off the grid read as walls.
    """
    (ax, ay), (fx, fy) = world.agent_pos, DIR_TO_VEC[world.agent_dir]
    rx, ry = -fy, fx  # the agent's right-hand side
    vx, vy = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    forward, side = size - 1 - vy, vx - size // 2
    wx, wy = ax + forward * fx + side * rx, ay + forward * fy + side * ry
    inside = (wx >= 0) & (wx < world.width) & (wy >= 0) & (wy < world.height)
    view = np.zeros((size, size, grid.shape[2]), dtype=np.uint8)
    view[:, :, 0] = WALL
    for level in range(NUM_LEVELS):
        view[:, :, item_channel(level)] = EMPTY
    view[inside] = grid[wx[inside], wy[inside]]
    return view


def grid_space(width: int, height: int, max_category_id: int, full: bool) -> spaces.Box:
    """The ``Box`` of a ``(width, height, 32)`` encoding with per-channel bounds (type ids up to ``max_category_id``)."""
    high = np.ones(NUM_CHANNELS, dtype=np.uint8)
    types = [0] + [item_channel(level) for level in range(NUM_LEVELS)]
    high[types] = max_category_id + CATEGORY_OFFSET
    if full:
        high[1] = 3  # the agent cell's direction
    return spaces.Box(0, np.broadcast_to(high, (width, height, NUM_CHANNELS)).copy(), dtype=np.uint8)


class GridImageObservation(gym.ObservationWrapper):
    """Replace the observation with Mini-BEHAVIOR's 32-channel grid encoding.

    Args:
        env: a ``HouseholdEnv`` (possibly wrapped).
        view: ``"full"`` for the ``(width, height, 32)`` grid with the agent cell marked, or ``"egocentric"``
            for the 7 x 7 x 32 view ahead of the agent (agent at view cell (3, 6), looking up).

    >>> import gymnasium as gym, minibehavior_abil
    >>> env = GridImageObservation(gym.make("MiniBehavior/InstallingAPrinter-v0"), view="egocentric")
    >>> env.reset(seed=0)[0].shape
    (7, 7, 32)
    """

    def __init__(self, env: gym.Env, view: str = "full") -> None:
        super().__init__(env)
        if view not in ("full", "egocentric"):
            raise ValueError(f"view must be 'full' or 'egocentric', got {view!r}")
        self.view = view
        base = _household(env)
        if view == "full":
            self.observation_space = grid_space(base.task.width, base.task.height, MAX_CATEGORY_ID, True)
        else:
            self.observation_space = grid_space(VIEW_SIZE, VIEW_SIZE, MAX_CATEGORY_ID, False)

    def observation(self, observation: Any) -> np.ndarray:
        """The encoding of the current state (the wrapped observation is ignored)."""
        world = _world(self.env)
        if self.view == "full":
            return encode_grid(world, mark_agent=True)
        return egocentric_view(encode_grid(world, mark_agent=False), world)


class RGBObservation(gym.ObservationWrapper):
    """Replace the observation with the rendered RGB frame ``(height * tile_size, width * tile_size, 3)``.

    Args:
        env: a ``HouseholdEnv`` (possibly wrapped).
        tile_size: pixels per cell.
        highlight_view: lighten the agent's 7 x 7 view.
    """

    def __init__(self, env: gym.Env, tile_size: int = 8, highlight_view: bool = False) -> None:
        super().__init__(env)
        self.tile_size = tile_size
        self.highlight_view = highlight_view
        task = _household(env).task
        shape = (task.height * tile_size, task.width * tile_size, 3)
        self.observation_space = spaces.Box(0, 255, shape=shape, dtype=np.uint8)

    def observation(self, observation: Any) -> np.ndarray:
        """The frame of the current state."""
        return render_frame(_world(self.env), self.tile_size, self.highlight_view)


def _household(env: gym.Env) -> HouseholdEnv:
    """The :class:`HouseholdEnv` under ``env``'s wrappers: these wrappers read its task and world."""
    base = env.unwrapped
    if not isinstance(base, HouseholdEnv):
        raise TypeError(f"these wrappers wrap a HouseholdEnv, not a {type(base).__name__}")
    return base


def _world(env: gym.Env) -> World:
    """The current world of the :class:`HouseholdEnv` under ``env`` (after ``reset``)."""
    world = _household(env).world
    if world is None:
        raise RuntimeError("call reset() before reading an observation")
    return world
