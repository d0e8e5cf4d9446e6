"""Preconditions and effects of every primitive action, on hand-built worlds (reference sections 1.3-1.9)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import CATALOG, Explorer, act, carry, face, make_env, make_world, place

from minibehavior_abil.env import actions, predicates
from minibehavior_abil.env.actions import Action, drop_in_levels, drop_levels
from minibehavior_abil.env.world import Obj

DROPS = (Action.drop_0, Action.drop_1, Action.drop_2)
PICKUPS = (Action.pickup_0, Action.pickup_1, Action.pickup_2)


# ----------------------------------------------------------------------------------------------- navigation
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


# ----------------------------------------------------------------------------------------------- pickup
def test_pickup_takes_the_item():
    world = make_world("book")
    place(world, "book_0", 3, 3)
    face(world, 3, 3)
    assert act(world, Action.pickup_0)
    book = world.by_name["book_0"]
    assert world.carrying is book and book.pos is None and book.level == -1 and book.cells == ()
    assert world.items[3][3] == [None, None, None]
    assert predicates.holds(world, ("inhand", "book_0")) and not predicates.holds(world, ("handsfree",))


def test_pickup_wrong_level_fails():
    world = make_world("book")
    place(world, "book_0", 3, 3)
    face(world, 3, 3)
    assert not act(world, Action.pickup_1)
    assert not act(world, Action.pickup_2)
    assert world.carrying is None and world.by_name["book_0"].pos == (3, 3)


def test_pickup_with_full_hands_fails():
    world = make_world("book", "book")
    place(world, "book_0", 3, 3)
    carry(world, "book_1")
    face(world, 3, 3)
    assert not act(world, Action.pickup_0)
    assert world.carrying.name == "book_1" and world.by_name["book_0"].pos == (3, 3)


def test_pickup_nothing_fails():
    world = make_world()
    face(world, 3, 3)
    assert not any(act(world, a) for a in PICKUPS)


def test_pickup_unpickable_basket_fails():
    world = make_world("basket")
    place(world, "basket_0", 3, 3)
    face(world, 3, 3)
    assert not act(world, Action.pickup_0)


def test_pickup_inside_closed_cabinet_fails_until_opened():
    world = make_world("cabinet", "plate", size=10)
    place(world, "cabinet_0", 4, 3)
    place(world, "plate_0", 4, 3, 0)
    face(world, 4, 3)
    assert not act(world, Action.pickup_0)
    assert act(world, Action.open) and world.by_name["cabinet_0"].states["open"]
    assert act(world, Action.pickup_0)
    assert world.carrying.name == "plate_0"


def test_pickup_plate_under_hamburger_settles_it_on_the_countertop():
    world = make_world("countertop", "plate", "hamburger", size=10)
    place(world, "countertop_0", 4, 3)
    place(world, "plate_0", 4, 3, 1)
    place(world, "hamburger_0", 4, 3, 2)
    face(world, 4, 3)
    assert act(world, Action.pickup_1)
    burger = world.by_name["hamburger_0"]
    assert burger.level == 1 and world.items[4][3] == [None, burger, None]
    assert predicates.holds(world, ("ontop", "hamburger_0", "countertop_0"))


def test_pickup_under_table_does_not_drop_the_item_on_top():
    world = make_world("table", "notebook", "printer", size=10)
    place(world, "table_0", 4, 3)
    place(world, "notebook_0", 4, 3, 0)
    place(world, "printer_0", 4, 3, 2)
    face(world, 4, 3)
    assert act(world, Action.pickup_0)
    printer = world.by_name["printer_0"]
    assert printer.level == 2 and world.items[4][3] == [None, None, printer]
    assert predicates.holds(world, ("ontop", "printer_0", "table_0"))


def test_pickup_from_stack_on_floor_settles_the_stack():
    world = make_world("book", "book", "book")
    for level in range(3):
        place(world, f"book_{level}", 3, 3, level)
    face(world, 3, 3)
    assert act(world, Action.pickup_0)
    assert [o.name if o else None for o in world.items[3][3]] == ["book_1", "book_2", None]


@pytest.mark.parametrize("container", ["cabinet", "shelf", "ashcan"])
def test_pickup_inside_container_lets_contents_settle_bottom_up(container):
    world = make_world(container, "book", "book", "book", size=10)
    piece = place(world, f"{container}_0", 4, 3)
    if "open" in piece.states:
        piece.states["open"] = True
    for i, level in enumerate(piece.category.contain_levels):
        place(world, f"book_{i}", 4, 3, level)
    on_top = None
    if piece.category.top_level < 2:  # the shelf: a book on top stays on top
        on_top = place(world, "book_2", 4, 3, 2)
    face(world, 4, 3)
    assert act(world, Action.pickup_0)
    names = [o.name if o else None for o in world.items[4][3]]
    if on_top is None:
        assert names == ["book_1", "book_2", None]
    else:
        assert names == ["book_1", None, "book_2"]
        assert predicates.holds(world, ("ontop", "book_2", f"{container}_0"))


# ----------------------------------------------------------------------------------------------- drop
def _dropped_levels(world, x: int, y: int) -> set[int]:
    """Levels at which drop_k actually succeeds (each tried on a fresh copy)."""
    ok = set()
    for k, action in enumerate(DROPS):
        trial = world.copy()
        if act(trial, action):
            held = trial.by_name[world.carrying.name]
            assert held.pos == (x, y) and held.level == k and trial.carrying is None
            ok.add(k)
    return ok


DROP_TABLE = [
    # (furniture in the front cell or None, items already in the cell by level, eligible drop levels)
    (None, {}, {0}),
    (None, {0: "book"}, {1}),
    (None, {0: "book", 1: "book"}, {2}),
    (None, {0: "book", 1: "book", 2: "book"}, set()),
    ("table", {}, {0, 2}),
    ("table", {0: "book"}, {2}),
    ("table", {2: "book"}, {0}),
    ("countertop", {}, {1}),
    ("countertop", {1: "book"}, {2}),
    ("sofa", {}, {1}),
    ("bed", {}, {1}),
    ("sink", {}, {1}),
    ("sink", {0: "book"}, {1}),
    ("box", {}, {1}),
    ("bucket", {}, {1}),
    ("shelf", {}, {2}),
    ("shelf", {0: "book"}, {2}),
    ("car", {}, {2}),
    ("stove", {}, {2}),
    ("chair", {}, {2}),
    ("cabinet", {}, set()),
    ("electric_refrigerator", {}, set()),
    ("ashcan", {}, set()),
]


@pytest.mark.parametrize(("furniture", "below", "expected"), DROP_TABLE)
def test_drop_eligibility_table(furniture, below, expected):
    """Reference 1.8: where ``drop_k`` may put the carried item."""
    categories = [*([furniture] if furniture else []), *below.values(), "plate"]
    world = make_world(*categories, size=10)
    if furniture:
        piece = place(world, f"{furniture}_0", 4, 3)
        if "open" in piece.states:
            piece.states["open"] = True  # an open container still takes no plain drop
    for i, (level, _) in enumerate(sorted(below.items())):
        place(world, f"book_{i}", 4, 3, level)
    carry(world, "plate_0")
    face(world, 4, 3)
    assert set(drop_levels(world, 4, 3)) == expected
    assert _dropped_levels(world, 4, 3) == expected


def test_drop_into_wall_or_doorway_fails():
    world = make_world("plate", size=(9, 5))
    for y in range(5):
        world.wall[4][y] = True
    world.wall[4][2], world.door[4][2] = False, True
    carry(world, "plate_0")
    world.agent_pos, world.agent_dir = (3, 1), 0  # facing a wall
    assert not any(act(world, a) for a in DROPS)
    world.agent_pos = (3, 2)  # facing the doorway
    assert not any(act(world, a) for a in DROPS)
    assert world.carrying.name == "plate_0"


def test_drop_with_empty_hands_fails():
    world = make_world()
    face(world, 3, 3)
    assert not any(act(world, a) for a in DROPS)


def test_dropped_item_is_placed_and_hand_emptied():
    world = make_world("table", "printer", size=10)
    place(world, "table_0", 4, 3)
    carry(world, "printer_0")
    face(world, 4, 3)
    assert act(world, Action.drop_2)
    assert world.carrying is None
    assert predicates.holds(world, ("ontop", "printer_0", "table_0"))
    assert not predicates.holds(world, ("inside", "printer_0", "table_0"))


# ----------------------------------------------------------------------------------------------- drop_in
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


# ----------------------------------------------------------------------------------------------- scan order
def test_iter_front_scan_order():
    world = make_world("table", "notebook", "printer", "cabinet", "book", "book", "book", size=12)
    place(world, "table_0", 1, 1)
    place(world, "notebook_0", 1, 2, 0)
    place(world, "printer_0", 1, 2, 2)
    face(world, 1, 2, direction=3)
    assert [o.name for o in world.iter_front()] == ["notebook_0", "table_0", "printer_0"]  # o0, f1, o2
    place(world, "cabinet_0", 6, 3)
    for i in range(3):
        place(world, f"book_{i}", 6, 3, i)
    face(world, 6, 3)
    assert [o.name for o in world.iter_front()] == [
        "cabinet_0",
        "book_0",
        "book_1",
        "book_2",
    ]  # f0, o0, o1, o2


def test_toggle_printer_on_table():
    world = make_world("table", "printer", size=10)
    place(world, "table_0", 4, 3)
    place(world, "printer_0", 4, 3, 2)
    face(world, 4, 3)
    assert act(world, Action.toggle) and world.by_name["printer_0"].states["toggled_on"]
    assert act(world, Action.toggle) and not world.by_name["printer_0"].states["toggled_on"]


def test_toggle_sink_with_plant_in_it():
    world = make_world("sink", "pot_plant", size=10)
    place(world, "sink_0", 4, 3)
    place(world, "pot_plant_0", 4, 3, 0)
    face(world, 4, 3)
    assert act(world, Action.toggle) and world.by_name["sink_0"].states["toggled_on"]


def test_toggle_hits_furniture_before_item_inside():
    world = make_world("sink", "printer", size=10)
    place(world, "sink_0", 4, 3)
    place(world, "printer_0", 4, 3, 0)
    face(world, 4, 3)
    assert act(world, Action.toggle)
    assert (
        world.by_name["sink_0"].states["toggled_on"] and not world.by_name["printer_0"].states["toggled_on"]
    )


def test_toggle_hits_lower_item_first():
    world = make_world("table", "printer", "printer", size=10)
    place(world, "table_0", 4, 3)
    place(world, "printer_0", 4, 3, 0)  # under the table: o0 comes before f1 and o2
    place(world, "printer_1", 4, 3, 2)
    face(world, 4, 3)
    assert act(world, Action.toggle)
    assert (
        world.by_name["printer_0"].states["toggled_on"]
        and not world.by_name["printer_1"].states["toggled_on"]
    )


def test_open_close_hit_the_stove_before_the_package_on_it():
    world = make_world("stove", "package", size=10)
    place(world, "stove_0", 4, 3)
    place(world, "package_0", 4, 3, 2)
    face(world, 4, 3)
    stove, package = world.by_name["stove_0"], world.by_name["package_0"]
    assert act(world, Action.open) and stove.states["open"] and not package.states["open"]
    assert act(world, Action.open) and stove.states["open"]  # opening an open thing succeeds
    assert act(world, Action.close) and not stove.states["open"] and not package.states["open"]


def test_open_close_package_on_floor():
    world = make_world("package")
    place(world, "package_0", 3, 3)
    face(world, 3, 3)
    package = world.by_name["package_0"]
    assert act(world, Action.open) and package.states["open"]
    assert act(world, Action.close) and not package.states["open"]
    assert not act(world, Action.toggle)


def test_toggle_item_in_closed_container_unreachable():
    world = make_world("cabinet", "printer", size=10)
    cabinet = place(world, "cabinet_0", 4, 3)
    place(world, "printer_0", 4, 3, 0)
    face(world, 4, 3)
    assert not act(world, Action.toggle)
    cabinet.states["open"] = True
    assert act(world, Action.toggle) and world.by_name["printer_0"].states["toggled_on"]


def test_nothing_to_toggle_open_close():
    world = make_world("book", "table", size=10)
    place(world, "table_0", 4, 3)
    place(world, "book_0", 4, 3, 2)
    face(world, 4, 3)
    for action in (Action.toggle, Action.open, Action.close, Action.slice, Action.cook):
        assert not act(world, action)
    face(world, 2, 6)
    for action in (Action.toggle, Action.open, Action.close):
        assert not act(world, action)


def test_carried_object_cannot_be_toggled():
    world = make_world("printer")
    carry(world, "printer_0")
    face(world, 3, 3)
    assert not act(world, Action.toggle)


# ----------------------------------------------------------------------------------------------- slice, cook
def test_slice_needs_a_carried_knife():
    world = make_world("lemon", "knife", "book")
    place(world, "lemon_0", 3, 3)
    face(world, 3, 3)
    lemon = world.by_name["lemon_0"]
    assert not act(world, Action.slice) and not lemon.states["sliced"]
    carry(world, "book_0")
    assert not act(world, Action.slice) and not lemon.states["sliced"]
    world.carrying = None
    carry(world, "knife_0")
    assert act(world, Action.slice) and lemon.states["sliced"]


def test_slice_lemon_in_closed_fridge_fails():
    world = make_world("electric_refrigerator", "lemon", "knife", size=10)
    fridge = place(world, "electric_refrigerator_0", 4, 3)
    place(world, "lemon_0", 4, 3, 0)
    carry(world, "knife_0")
    face(world, 4, 3)
    assert not act(world, Action.slice)
    fridge.states["open"] = True
    assert act(world, Action.slice) and world.by_name["lemon_0"].states["sliced"]


def test_slice_non_sliceable_fails():
    world = make_world("hamburger", "knife")
    place(world, "hamburger_0", 3, 3)
    carry(world, "knife_0")
    face(world, 3, 3)
    assert not act(world, Action.slice)


def _stove_world(on: bool, held: str | None, food_level: int = 2):
    world = make_world("stove", "hamburger", "pan", "knife", size=10)
    stove = place(world, "stove_0", 4, 3)
    stove.states["toggled_on"] = on
    stove.states["open"] = food_level == 0
    place(world, "hamburger_0", 4, 3, food_level)
    if held:
        carry(world, held)
    face(world, 4, 3)
    return world


def test_cook_on_switched_on_stove_with_pan():
    """Fixed original bug: cook looked for the stove in the agent's own cell and never worked."""
    world = _stove_world(on=True, held="pan_0")
    assert act(world, Action.cook) and world.by_name["hamburger_0"].states["cooked"]


def test_cook_inside_open_stove():
    world = _stove_world(on=True, held="pan_0", food_level=0)
    assert act(world, Action.cook) and world.by_name["hamburger_0"].states["cooked"]


@pytest.mark.parametrize(("on", "held"), [(False, "pan_0"), (True, None), (True, "knife_0")])
def test_cook_preconditions(on, held):
    world = _stove_world(on=on, held=held)
    assert not act(world, Action.cook) and not world.by_name["hamburger_0"].states["cooked"]


def test_cook_needs_a_heat_source_in_front():
    world = make_world("countertop", "hamburger", "pan", size=10)
    place(world, "countertop_0", 4, 3)
    place(world, "hamburger_0", 4, 3, 1)
    carry(world, "pan_0")
    face(world, 4, 3)
    assert not act(world, Action.cook)


def test_new_objects_start_with_every_ability_false():
    """Fixed original bug: sliceable objects started sliced."""
    for name, category in CATALOG.categories.items():
        obj = Obj(f"{name}_0", category, 0)
        assert obj.states == dict.fromkeys(category.abilities, False)


def test_unknown_action_raises():
    world = make_world()
    with pytest.raises(ValueError, match="unknown action"):
        act(world, 15)


def test_world_cells_method_from_contract():
    world = make_world("table", size=10)
    table = place(world, "table_0", 4, 3)
    assert set(world.cells(table)) == set(table.cells)
