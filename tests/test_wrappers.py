"""Observation wrappers: the 32-channel grid (full and egocentric views) and RGB frames, over the registry."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from conftest import CATALOG, carry, face, make_world, place

from minibehavior_abil.env.wrappers import (
    AGENT,
    CATEGORY_OFFSET,
    EMPTY,
    NUM_CHANNELS,
    WALL,
    GridImageObservation,
    RGBObservation,
    egocentric_view,
    encode_grid,
    item_channel,
)

ITEM_TYPE_CHANNELS = [item_channel(level) for level in range(3)]


def _type(category: str) -> int:
    return CATALOG[category].index + CATEGORY_OFFSET


@pytest.mark.parametrize("view", ["full", "egocentric"])
def test_views_fit_their_space(env_id, view):
    env = GridImageObservation(gym.make(env_id), view=view)
    task = env.unwrapped.task
    shape = (task.width, task.height, NUM_CHANNELS) if view == "full" else (7, 7, NUM_CHANNELS)
    assert env.observation_space.shape == shape and env.observation_space.dtype == np.uint8
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(30):
        assert obs.shape == shape and env.observation_space.contains(obs)
        obs, _, terminated, truncated, _ = env.step(int(rng.integers(env.action_space.n)))
        if terminated or truncated:
            obs, _ = env.reset()


def test_rgb_observation():
    env = RGBObservation(gym.make("MiniBehavior/SortingBooks-v1"), tile_size=8)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (80, 80, 3) and env.observation_space.contains(obs)


def test_unknown_view_is_rejected():
    with pytest.raises(ValueError, match="egocentric"):
        GridImageObservation(gym.make("MiniBehavior/SortingBooks-v1"), view="side")


def test_item_in_a_closed_cabinet_is_not_encoded():
    world = make_world("cabinet", "book")
    cabinet = place(world, "cabinet_0", 2, 2)
    place(world, "book_0", 3, 3, level=1)
    book = _type("book")
    cabinet.states["open"] = False
    grid = encode_grid(world)
    assert not (grid[:, :, ITEM_TYPE_CHANNELS] == book).any()
    assert grid[3, 3, item_channel(1)] == EMPTY and grid[3, 3, 0] == _type("cabinet")
    cabinet.states["open"] = True
    grid = encode_grid(world)
    assert grid[3, 3, item_channel(1)] == book and grid[3, 3, 2] == 1  # channel 2: the cabinet is open


def test_reset_hides_what_starts_in_closed_furniture():
    env = GridImageObservation(gym.make("MiniBehavior/MakingTea-v1"), view="full")
    obs, _ = env.reset(seed=0)
    world = env.unwrapped.world
    hidden = [o for o in world.objects if not o.furniture and world.closed_container(o)]
    assert hidden, "making_tea starts with everything inside closed furniture"
    for obj in hidden:
        assert not (obs[:, :, ITEM_TYPE_CHANNELS] == _type(obj.category.name)).any(), obj.name


def test_carried_item_is_in_the_agent_cell():
    world = make_world("book")
    face(world, 4, 3, direction=1)  # agent at (4, 2) looking down
    carry(world, "book_0")
    full = encode_grid(world)
    ax, ay = world.agent_pos
    assert (full[ax, ay, 0], full[ax, ay, 1]) == (AGENT, 1)
    assert full[ax, ay, item_channel(0)] == _type("book")
    view = egocentric_view(encode_grid(world, mark_agent=False), world)
    assert view[3, 6, item_channel(0)] == _type("book") and view[3, 6, 0] == EMPTY


@pytest.mark.parametrize("direction", [0, 1, 2, 3])
def test_egocentric_geometry(direction):
    world = make_world("book", "printer", size=12)
    face(world, 5, 5, direction)  # the book is straight ahead
    place(world, "book_0", 5, 5)
    right = {0: (0, 1), 1: (-1, 0), 2: (0, -1), 3: (1, 0)}[direction]
    ax, ay = world.agent_pos
    place(world, "printer_0", ax + right[0], ay + right[1])  # at the agent's right hand
    view = egocentric_view(encode_grid(world, mark_agent=False), world)
    assert view[3, 5, item_channel(0)] == _type("book")
    assert view[4, 6, item_channel(0)] == _type("printer")
    assert (view[:, :, item_channel(0)] != EMPTY).sum() == 2


def test_off_grid_cells_read_as_walls():
    world = make_world("book")
    world.agent_pos, world.agent_dir = (1, 1), 3  # top-left corner, looking up at the wall
    view = egocentric_view(encode_grid(world, mark_agent=False), world)
    assert (view[:, :5, 0] == WALL).all()  # two cells ahead and beyond: wall row, then off the grid
    assert view[3, 6, 0] == EMPTY and view[2, 6, 0] == WALL  # the floor under the agent, the wall to its left
