"""Toggle, open, close, slice and cook on hand-built worlds: what the agent faces first (scan order), each
action's preconditions and effects, and the action contract's odd cases.
"""

from __future__ import annotations

import pytest
from conftest import CATALOG, act, carry, face, make_world, place

from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.world import Obj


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
