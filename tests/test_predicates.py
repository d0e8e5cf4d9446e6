"""Ground-truth predicates on hand-built states: placement (ontop, inside, under, onfloor), nextto,
atsamelocation, the agent's (inhand, handsfree, inreach) and the ability states.
"""

from __future__ import annotations

import itertools

import pytest
from conftest import carry, face, holds, make_world, place

from minibehavior_abil.env import predicates
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY


def true_facts(world, pred: str) -> set[tuple[str, ...]]:
    """Every fact of one predicate that holds, by brute force over all objects."""
    names = [o.name for o in world.objects]
    arity = PREDICATE_ARITY[pred]
    return {
        (pred, *args)
        for args in itertools.product(names, repeat=arity)
        if predicates.holds(world, (pred, *args))
    }


# ----------------------------------------------------------------------------------------------- ontop
def test_ontop_is_transitive_through_stacks():
    world = make_world("countertop", "plate", "hamburger", size=10)
    place(world, "countertop_0", 4, 3)
    place(world, "plate_0", 4, 3, 1)
    place(world, "hamburger_0", 4, 3, 2)
    assert true_facts(world, "ontop") == {
        ("ontop", "plate_0", "countertop_0"),
        ("ontop", "hamburger_0", "plate_0"),
        ("ontop", "hamburger_0", "countertop_0"),
    }


def test_ontop_stack_on_floor():
    world = make_world("book", "book", "book")
    for i in range(3):
        place(world, f"book_{i}", 3, 3, i)
    assert true_facts(world, "ontop") == {
        ("ontop", "book_1", "book_0"),
        ("ontop", "book_2", "book_0"),
        ("ontop", "book_2", "book_1"),
    }
    assert true_facts(world, "onfloor") == {("onfloor", "book_0")}


def test_ontop_shelf_from_its_top_level_as_in_the_original():
    world = make_world("shelf", "book", "book", "book", size=10)
    place(world, "shelf_0", 4, 3)
    for i in range(3):
        place(world, f"book_{i}", 4, 3, i)
    assert true_facts(world, "inside") == {("inside", "book_0", "shelf_0"), ("inside", "book_1", "shelf_0")}
    # the original reads a cell item@2, furn@2, item@1, furn@1, ...: an item at the shelf's own level 1 is on it
    assert {("ontop", "book_1", "shelf_0"), ("ontop", "book_2", "shelf_0")} <= true_facts(world, "ontop")
    assert not holds(world, "ontop", "book_0", "shelf_0")
    assert not holds(world, "inside", "book_2", "shelf_0")


@pytest.mark.parametrize("container", ["sink", "box", "bucket"])
def test_inside_vs_ontop_single_level_containers(container):
    world = make_world(container, "book", "book", size=10)
    place(world, f"{container}_0", 4, 3)
    place(world, "book_0", 4, 3, 0)
    place(world, "book_1", 4, 4, 1)  # another cell of the same container, on top of it
    furniture = f"{container}_0"
    assert holds(world, "inside", "book_0", furniture) and holds(world, "ontop", "book_0", furniture)
    assert holds(world, "ontop", "book_1", furniture) and not holds(world, "inside", "book_1", furniture)
    assert not holds(world, "onfloor", "book_0") and not holds(world, "onfloor", "book_1")


def test_inside_cabinet_ontop_only_at_its_top_level():
    world = make_world("cabinet", "plate", "plate", "plate", size=10)
    place(world, "cabinet_0", 4, 3).states["open"] = True
    for i in range(3):
        place(world, f"plate_{i}", 4, 5, i)
    assert true_facts(world, "inside") == {("inside", f"plate_{i}", "cabinet_0") for i in range(3)}
    assert {f for f in true_facts(world, "ontop") if f[2] == "cabinet_0"} == {
        ("ontop", "plate_2", "cabinet_0")
    }
    world.by_name["cabinet_0"].states["open"] = False
    assert len(true_facts(world, "inside")) == 3  # closing does not change what is inside


def test_ontop_chair_stove_car_at_level_2():
    world = make_world("chair", "stove", "car", "marker", "pan", "rag", size=12)
    place(world, "chair_0", 1, 1)
    place(world, "stove_0", 3, 1)
    place(world, "car_0", 3, 5)
    place(world, "marker_0", 1, 1, 2)
    place(world, "pan_0", 5, 2, 2)
    place(world, "rag_0", 4, 6, 2)
    assert true_facts(world, "ontop") == {
        ("ontop", "marker_0", "chair_0"),
        ("ontop", "pan_0", "stove_0"),
        ("ontop", "rag_0", "car_0"),
    }


def test_under_table():
    world = make_world("table", "notebook", "printer", size=10)
    place(world, "table_0", 3, 3)
    place(world, "notebook_0", 4, 4, 0)
    place(world, "printer_0", 4, 4, 2)
    assert true_facts(world, "under") == {("under", "notebook_0", "table_0")}
    assert holds(world, "ontop", "printer_0", "table_0")
    assert not holds(world, "ontop", "notebook_0", "table_0") and not holds(
        world, "under", "printer_0", "table_0"
    )
    assert holds(world, "onfloor", "notebook_0") and not holds(world, "onfloor", "printer_0")
    assert not true_facts(world, "inside")


def test_under_only_below_the_lowest_level():
    world = make_world("countertop", "shelf", "book", "book", size=12)
    place(world, "countertop_0", 1, 1)
    place(world, "shelf_0", 6, 1)
    place(world, "book_0", 1, 1, 1)
    place(world, "book_1", 6, 1, 0)
    assert not true_facts(world, "under")


# ----------------------------------------------------------------------------------------------- nextto
def test_nextto_items_edge_adjacent_only():
    world = make_world("book", "book", "book", "book", "book", size=10)
    place(world, "book_0", 3, 3)
    place(world, "book_1", 4, 3)  # right of book_0
    place(world, "book_2", 4, 4)  # diagonal to book_0, below book_1
    place(world, "book_3", 3, 3, 1)  # same cell as book_0
    place(world, "book_4", 6, 3)  # two cells away
    facts = true_facts(world, "nextto")
    expected = {("book_0", "book_1"), ("book_1", "book_2"), ("book_3", "book_1")}
    assert facts == {("nextto", a, b) for a, b in expected} | {("nextto", b, a) for a, b in expected}


def test_nextto_with_furniture_footprints():
    world = make_world("table", "sofa", "book", "book", "book", "book", "book", size=12)
    place(world, "table_0", 2, 2)  # covers x 2..4, y 2..3
    place(world, "sofa_0", 5, 3)  # covers x 5..7, y 3..4: shares the edge x=5 for y=3 with the table
    place(world, "book_0", 1, 3)  # left of the table
    place(world, "book_1", 3, 4)  # below the table
    place(world, "book_2", 1, 4)  # diagonal to the table's corner
    place(world, "book_3", 3, 3, 0)  # under the table: overlaps it
    place(world, "book_4", 5, 2)  # above the sofa, right of the table
    facts = true_facts(world, "nextto")
    pairs = {
        ("table_0", "sofa_0"),
        ("table_0", "book_0"),
        ("table_0", "book_1"),
        ("table_0", "book_4"),
        ("sofa_0", "book_4"),
        ("book_0", "book_2"),
        ("book_1", "book_3"),
    }
    assert facts == {("nextto", a, b) for a, b in pairs} | {("nextto", b, a) for a, b in pairs}
    assert not holds(world, "nextto", "book_3", "table_0")
    assert not holds(world, "nextto", "book_2", "table_0")


def test_nextto_false_when_carried():
    world = make_world("book", "book")
    place(world, "book_0", 3, 3)
    place(world, "book_1", 4, 3)
    assert holds(world, "nextto", "book_0", "book_1")
    world.remove_item(world.by_name["book_1"])
    carry(world, "book_1")
    assert not holds(world, "nextto", "book_0", "book_1") and not holds(world, "nextto", "book_1", "book_0")
    assert not holds(world, "nextto", "book_0", "book_0")


# ----------------------------------------------------------------------------------------------- atsamelocation
def test_atsamelocation_ignores_levels():
    world = make_world("table", "notebook", "printer", "book", size=10)
    place(world, "table_0", 3, 3)
    place(world, "notebook_0", 5, 4, 0)
    place(world, "printer_0", 5, 4, 2)
    place(world, "book_0", 2, 2)
    facts = true_facts(world, "atsamelocation")
    pairs = {("notebook_0", "printer_0"), ("notebook_0", "table_0"), ("printer_0", "table_0")}
    assert facts == {("atsamelocation", a, b) for a, b in pairs} | {
        ("atsamelocation", b, a) for a, b in pairs
    }
    world.remove_item(world.by_name["printer_0"])
    carry(world, "printer_0")
    assert not holds(world, "atsamelocation", "printer_0", "table_0")
    assert not holds(world, "atsamelocation", "table_0", "table_0")


# ----------------------------------------------------------------------------------------------- onfloor
def test_onfloor_cases():
    world = make_world("table", "sink", "bed", "book", "book", "book", "book", "book", size=14)
    place(world, "table_0", 1, 1)
    place(world, "sink_0", 5, 1)
    place(world, "bed_0", 8, 1)
    place(world, "book_0", 2, 2, 0)  # under the table: on the floor
    place(world, "book_1", 2, 1, 2)  # on the table top
    place(world, "book_2", 5, 1, 0)  # inside the sink
    place(world, "book_3", 8, 1, 1)  # on the bed
    carry(world, "book_4")
    assert true_facts(world, "onfloor") == {("onfloor", "book_0")}
    world.carrying = None
    place(world, "book_4", 1, 5)
    assert true_facts(world, "onfloor") == {("onfloor", "book_0"), ("onfloor", "book_4")}


def test_furniture_is_never_onfloor_ontop_inside():
    world = make_world("table", "sofa", size=10)
    place(world, "table_0", 1, 1)
    place(world, "sofa_0", 1, 4)
    for pred in ("onfloor", "ontop", "inside", "under"):
        assert not true_facts(world, pred)


# ----------------------------------------------------------------------------------------------- agent
def test_inhand_handsfree():
    world = make_world("book", "book")
    place(world, "book_0", 3, 3)
    assert holds(world, "handsfree") and not true_facts(world, "inhand")
    carry(world, "book_1")
    assert not holds(world, "handsfree")
    assert true_facts(world, "inhand") == {("inhand", "book_1")}


def test_inreach():
    world = make_world("cabinet", "table", "plate", "notebook", "printer", "book", size=12)
    cabinet = place(world, "cabinet_0", 1, 1)  # covers x 1..2, y 1..3
    place(world, "table_0", 6, 1)
    place(world, "plate_0", 2, 3, 0)  # inside the cabinet
    place(world, "notebook_0", 7, 2, 0)  # under the table
    place(world, "printer_0", 7, 2, 2)  # on the table
    carry(world, "book_0")
    face(world, 2, 3, direction=2)
    assert true_facts(world, "inreach") == {("inreach", "cabinet_0"), ("inreach", "book_0")}
    cabinet.states["open"] = True
    assert true_facts(world, "inreach") == {("inreach", n) for n in ("cabinet_0", "plate_0", "book_0")}
    face(world, 7, 2, direction=3)
    expected = {("inreach", n) for n in ("table_0", "notebook_0", "printer_0", "book_0")}
    assert true_facts(world, "inreach") == expected
    face(world, 4, 4)
    assert true_facts(world, "inreach") == {("inreach", "book_0")}


def test_ability_predicates_read_states():
    world = make_world("printer", "sink")
    place(world, "printer_0", 3, 3)
    world.by_name["printer_0"].states["toggled_on"] = True
    assert holds(world, "toggled_on", "printer_0") and not holds(world, "dusty", "printer_0")
    assert not holds(world, "open", "printer_0")  # an ability it does not have is false
    assert not holds(world, "toggled_on", "sink_0")
