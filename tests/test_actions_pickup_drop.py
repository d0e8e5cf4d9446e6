"""Pickup and drop on hand-built worlds: preconditions, the levels they reach, and how stacks settle."""

from __future__ import annotations

import pytest
from conftest import act, carry, face, make_world, place

from minibehavior_abil.env import predicates
from minibehavior_abil.env.actions import Action, drop_levels

DROPS = (Action.drop_0, Action.drop_1, Action.drop_2)
PICKUPS = (Action.pickup_0, Action.pickup_1, Action.pickup_2)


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
