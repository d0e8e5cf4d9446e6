"""Navigation actions on hand-built worlds: turning, and moving forward past walls, items, furniture and doors."""

from __future__ import annotations

import pytest
from conftest import act, face, make_world, place

from minibehavior_abil.env.actions import Action


def test_turning():
    world = make_world()
    world.agent_dir = 0
    assert act(world, Action.left) and world.agent_dir == 3
    assert act(world, Action.left) and world.agent_dir == 2
    assert act(world, Action.right) and world.agent_dir == 3
    assert act(world, Action.right) and world.agent_dir == 0
    for _ in range(4):
        assert act(world, Action.right)
    assert world.agent_dir == 0 and world.agent_pos == (1, 1)


def test_forward_moves_in_facing_direction():
    world = make_world()
    world.agent_pos = (3, 3)
    for direction, expected in ((0, (4, 3)), (1, (4, 4)), (2, (3, 4)), (3, (3, 3))):
        world.agent_dir = direction
        assert act(world, Action.forward)
        assert world.agent_pos == expected


def test_forward_blocked_by_wall():
    world = make_world()
    world.agent_pos, world.agent_dir = (1, 1), 2
    assert not act(world, Action.forward)
    assert world.agent_pos == (1, 1)


@pytest.mark.parametrize("stack", [[0], [1], [1, 2]])
def test_forward_blocked_by_items(stack):
    """An item on the floor, on a bed (walkable furniture) or a stack on the bed blocks the cell."""
    world = make_world("bed", "book", "book", size=10)
    place(world, "bed_0", 4, 3)
    x = 2 if stack == [0] else 4
    for i, level in enumerate(stack):
        place(world, f"book_{i}", x, 3, level)
    face(world, x, 3)
    start = world.agent_pos
    assert not act(world, Action.forward)
    assert world.agent_pos == start


@pytest.mark.parametrize("category", ["table", "countertop", "cabinet", "shelf", "sink", "sofa", "car"])
def test_forward_blocked_by_furniture(category):
    world = make_world(category, size=10)
    place(world, f"{category}_0", 4, 4)
    face(world, 4, 4, direction=0)
    assert not act(world, Action.forward)
    assert world.agent_pos == (3, 4)


def test_forward_onto_bed_but_not_onto_an_item_on_it():
    world = make_world("bed", "shoe", size=10)
    place(world, "bed_0", 4, 4)
    place(world, "shoe_0", 5, 4, 1)
    face(world, 4, 4, direction=0)
    assert act(world, Action.forward) and world.agent_pos == (4, 4)
    assert not act(world, Action.forward) and world.agent_pos == (4, 4)  # the shoe on the bed blocks
    world.agent_dir = 1
    assert act(world, Action.forward) and world.agent_pos == (4, 5)  # still on the bed
    assert act(world, Action.forward) and world.agent_pos == (4, 6)  # off the bed


def test_forward_through_a_door():
    world = make_world(size=(9, 5))
    for y in range(5):
        world.wall[4][y] = True
    world.wall[4][2], world.door[4][2] = False, True
    world.agent_pos, world.agent_dir = (3, 2), 0
    assert act(world, Action.forward) and world.agent_pos == (4, 2)
    assert act(world, Action.forward) and world.agent_pos == (5, 2)
    world.agent_pos = (3, 1)
    assert not act(world, Action.forward) and world.agent_pos == (3, 1)
