"""Drop-in on hand-built worlds: which containers take an item at which level, and that only the env's RNG
chooses (never NumPy's global one).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import Explorer, act, carry, face, make_env, make_world, place

from minibehavior_abil.env import actions, predicates
from minibehavior_abil.env.actions import Action, drop_in_levels


def _fill(world, container: str, x: int, y: int, items: list[str]) -> list[int | None]:
    """drop_in each item in turn; the level it landed at (None when drop_in failed)."""
    landed = []
    face(world, x, y)
    for name in items:
        carry(world, name)
        if act(world, Action.drop_in):
            landed.append(world.by_name[name].level)
            assert predicates.holds(world, ("inside", name, container))
        else:
            landed.append(None)
            world.carrying = None
    return landed


def test_drop_in_open_cabinet_fills_bottom_up_three_per_cell():
    world = make_world("cabinet", *["plate"] * 4, size=10)
    place(world, "cabinet_0", 4, 3).states["open"] = True
    assert _fill(world, "cabinet_0", 4, 3, [f"plate_{i}" for i in range(4)]) == [0, 1, 2, None]
    assert world.items[4][4] == [None, None, None]


def test_drop_in_closed_cabinet_fails():
    world = make_world("cabinet", "plate", size=10)
    place(world, "cabinet_0", 4, 3)
    assert _fill(world, "cabinet_0", 4, 3, ["plate_0"]) == [None]


@pytest.mark.parametrize("container", ["sink", "bucket", "box"])
def test_drop_in_single_level_containers_hold_one_item_at_level_0(container):
    world = make_world(container, "book", "book", size=10)
    place(world, f"{container}_0", 4, 3)
    assert _fill(world, f"{container}_0", 4, 3, ["book_0", "book_1"]) == [0, None]


@pytest.mark.parametrize("container", ["car", "stove"])
def test_drop_in_openable_level_0_containers(container):
    world = make_world(container, "book", "book", size=10)
    piece = place(world, f"{container}_0", 4, 3)
    assert _fill(world, f"{container}_0", 4, 3, ["book_0"]) == [None]  # closed
    piece.states["open"] = True
    assert _fill(world, f"{container}_0", 4, 3, ["book_0", "book_1"]) == [0, None]


def test_drop_in_ashcan_holds_three():
    world = make_world("ashcan", *["hamburger"] * 4, size=10)
    place(world, "ashcan_0", 4, 3)
    assert _fill(world, "ashcan_0", 4, 3, [f"hamburger_{i}" for i in range(4)]) == [0, 1, 2, None]


def test_drop_in_shelf_fills_level_0_then_1():
    world = make_world("shelf", *["book"] * 3, size=10)
    place(world, "shelf_0", 4, 3)
    assert _fill(world, "shelf_0", 4, 3, ["book_0", "book_1", "book_2"]) == [0, 1, None]
    # at the shelf's own top level: on top of it too, as in the original; the bottom one is only inside
    assert predicates.holds(world, ("ontop", "book_1", "shelf_0"))
    assert not predicates.holds(world, ("ontop", "book_0", "shelf_0"))


@pytest.mark.parametrize("furniture", ["table", "countertop", "sofa", "bed", "chair"])
def test_drop_in_not_into_non_containers(furniture):
    world = make_world(furniture, "book", size=10)
    place(world, f"{furniture}_0", 4, 3)
    assert drop_in_levels(world, 4, 3) == []
    assert _fill(world, f"{furniture}_0", 4, 3, ["book_0"]) == [None]


def test_drop_in_needs_a_carried_item_and_a_container():
    world = make_world("sink", "book", size=10)
    place(world, "sink_0", 4, 3)
    face(world, 4, 3)
    assert not act(world, Action.drop_in)  # empty hands
    carry(world, "book_0")
    face(world, 2, 2)
    assert not act(world, Action.drop_in)  # empty floor
    assert world.carrying.name == "book_0"


def _unsettled_cabinet():
    """A cabinet cell with an item at level 1 only: drop_in may go to level 0 or 2 (an impossible state that
    forces a random choice)."""
    world = make_world("cabinet", "plate", "plate", size=10)
    place(world, "cabinet_0", 4, 3).states["open"] = True
    place(world, "plate_0", 4, 3, 1)
    carry(world, "plate_1")
    face(world, 4, 3)
    assert drop_in_levels(world, 4, 3) == [0, 2]
    return world


def test_drop_in_uses_the_env_rng_only(monkeypatch):
    """Fixed original bug: the level was drawn from NumPy's global RNG."""

    def forbidden(*args, **kwargs):
        raise AssertionError("drop_in used NumPy's global RNG")

    for name in ("choice", "randint", "random", "rand", "permutation", "shuffle"):
        monkeypatch.setattr(np.random, name, forbidden)
    np.random.seed(0)
    before = np.random.get_state()[1].copy()
    seen = set()
    for seed in range(40):
        world = _unsettled_cabinet()
        assert actions.apply(world, Action.drop_in, np.random.default_rng(seed))
        level = world.by_name["plate_1"].level
        seen.add(level)
        again = _unsettled_cabinet()
        actions.apply(again, Action.drop_in, np.random.default_rng(seed))
        assert again.by_name["plate_1"].level == level  # same generator state, same choice
    assert seen == {0, 2}
    assert np.array_equal(np.random.get_state()[1], before)


def test_env_never_touches_global_rng(env_id):
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    env = make_env(env_id)
    env.reset(seed=0)
    explorer = Explorer(np.random.default_rng(0))
    for _ in range(300):
        _, _, terminated, truncated, _ = env.step(explorer.act(env.world))
        if terminated or truncated:
            env.reset()
    assert np.array_equal(np.random.get_state()[1], before)
