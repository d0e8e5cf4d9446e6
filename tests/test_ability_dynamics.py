"""The ability dynamics after every step: cleaning, scrubbing, soaking, freezing and thawing, driven by roles."""

from __future__ import annotations

from conftest import carry, face, make_world, place

from minibehavior_abil.env import dynamics


def _update(world) -> None:
    dynamics.update(world, dynamics.build_index(world))


def test_cleaner_removes_dust_and_it_stays_clean():
    world = make_world("book", "rag", "car", size=10)
    book = place(world, "book_0", 2, 2)
    book.states["dusty"] = True
    car = place(world, "car_0", 4, 4)
    car.states["dusty"] = True
    _update(world)
    assert book.states["dusty"] and car.states["dusty"]
    place(world, "rag_0", 2, 2, 1)  # the rag (a cleaner, not soaked) on the book
    _update(world)
    assert not book.states["dusty"] and car.states["dusty"]
    world.remove_item(world.by_name["rag_0"])
    place(world, "rag_0", 5, 5, 2)  # on the car roof
    _update(world)
    assert not car.states["dusty"] and not book.states["dusty"]  # sticky


def test_carried_cleaner_does_not_clean():
    world = make_world("book", "rag")
    book = place(world, "book_0", 2, 2)
    book.states["dusty"] = True
    carry(world, "rag_0")
    face(world, 2, 2)
    _update(world)
    assert book.states["dusty"]


def test_soaked_scrubber_removes_stain():
    world = make_world("shoe", "rag")
    shoe = place(world, "shoe_0", 2, 2)
    shoe.states["stained"] = True
    rag = place(world, "rag_0", 2, 2, 1)
    _update(world)
    assert shoe.states["stained"]  # a dry rag does not remove a stain
    rag.states["soaked"] = True
    _update(world)
    assert not shoe.states["stained"]


def test_running_water_source_soaks():
    world = make_world("sink", "pot_plant", "rag", size=10)
    sink = place(world, "sink_0", 4, 3)
    plant = place(world, "pot_plant_0", 4, 3, 0)
    rag = place(world, "rag_0", 5, 4, 1)  # on top of another sink cell
    _update(world)
    assert not plant.states["soaked"] and not rag.states["soaked"]
    sink.states["toggled_on"] = True
    _update(world)
    assert plant.states["soaked"] and rag.states["soaked"]
    sink.states["toggled_on"] = False
    _update(world)
    assert plant.states["soaked"]  # sticky


def test_soaking_then_scrubbing_in_the_same_step():
    world = make_world("sink", "rag", "shoe", size=10)
    place(world, "sink_0", 4, 3).states["toggled_on"] = True
    shoe = place(world, "shoe_0", 4, 3, 0)
    shoe.states["stained"] = True
    place(world, "rag_0", 4, 3, 1)
    _update(world)
    assert world.by_name["rag_0"].states["soaked"] and not shoe.states["stained"]


def test_frozen_inside_cold_source_and_thaws_outside():
    world = make_world("electric_refrigerator", "lemon", "apple", size=10)
    place(world, "electric_refrigerator_0", 4, 3)
    lemon = place(world, "lemon_0", 4, 3, 0)
    apple = place(world, "apple_0", 2, 2, 0)
    _update(world)
    assert lemon.states["frozen"] and not apple.states["frozen"]
    world.remove_item(lemon)
    place(world, "lemon_0", 2, 5, 0)
    _update(world)
    assert not lemon.states["frozen"]


def test_object_never_cleans_itself():
    world = make_world("scrub_brush", "rag")
    brush = place(world, "scrub_brush_0", 2, 2)
    brush.states.update(dusty=True, stained=True, soaked=True)
    rag = place(world, "rag_0", 5, 5)
    rag.states.update(stained=True, soaked=True)
    _update(world)
    assert brush.states["dusty"] and brush.states["stained"] and rag.states["stained"]
    world.remove_item(rag)
    place(world, "rag_0", 2, 2, 1)  # now they clean each other
    _update(world)
    assert not brush.states["dusty"] and not brush.states["stained"] and not rag.states["stained"]
