"""Rendering: every id draws headless, every colour is drawable, closed containers hide their contents, every
category looks different from every other and from the agent, and the legend names them."""

from __future__ import annotations

import dataclasses
import time

import gymnasium as gym
import numpy as np
import pytest
from conftest import carry, face, make_world, place

from minibehavior_abil.env import render
from minibehavior_abil.env.render import (
    PAD,
    SHAPES,
    SLOTS,
    assign_glyphs,
    glyph_of,
    legend_entries,
    legend_icon,
    legend_strip,
    render_frame,
    view_cells,
    with_legend,
)
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.errors import SpecError

COLORS = load_catalog().colors
"""The catalog's colour table (``colors:`` in tasks/_objects.yaml): name -> RGB."""

TS = 32


@pytest.fixture(autouse=True)
def _headless(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setenv("PYGAME_HIDE_SUPPORT_PROMPT", "1")


def _cell(frame: np.ndarray, x: int, y: int, ts: int = TS) -> np.ndarray:
    return frame[y * ts : (y + 1) * ts, x * ts : (x + 1) * ts]


def _pixel(frame: np.ndarray, x: int, y: int, fx: float, fy: float, ts: int = TS) -> tuple[int, ...]:
    return tuple(int(v) for v in frame[int((y + fy) * ts), int((x + fx) * ts)])


def test_every_id_renders_rgb_array(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    task = env.unwrapped.task
    for _ in range(3):
        frame = env.render()
        assert frame.shape == (task.height * TS, task.width * TS, 3) and frame.dtype == np.uint8
        env.step(env.action_space.sample())
    env.close()


def test_human_mode_headless():
    env = gym.make("MiniBehavior/InstallingAPrinter-v0", render_mode="human")
    env.reset(seed=0)
    env.step(0)
    env.close()


def test_every_catalog_colour_is_drawable():
    for name in COLORS:
        world = make_world("book", "chair")
        book, chair = world.by_name["book_0"], world.by_name["chair_0"]
        book.category = dataclasses.replace(book.category, color=name)
        chair.category = dataclasses.replace(chair.category, color=name)
        place(world, "book_0", 3, 3)
        place(world, "chair_0", 5, 5)
        frame = render_frame(world, TS)
        assert _pixel(frame, 3, 3, *SLOTS[0]) == COLORS[name], name  # the item's body
        assert _pixel(frame, 5, 5, 0.7, 0.5) == COLORS[name], name  # the furniture's fill


def test_closed_container_hides_its_contents():
    frames = {}
    for with_book in (True, False):
        for is_open in (True, False):
            world = make_world("cabinet", "book")
            cabinet = place(world, "cabinet_0", 2, 2)
            if with_book:
                place(world, "book_0", 2, 2, level=1)
            cabinet.states["open"] = is_open
            frames[with_book, is_open] = render_frame(world, TS)
    assert np.array_equal(frames[True, False], frames[False, False])  # closed: no trace of the book
    assert not np.array_equal(_cell(frames[True, True], 2, 2), _cell(frames[False, True], 2, 2))
    assert not np.array_equal(frames[True, False], frames[True, True])  # open and closed look different
    assert _pixel(frames[True, True], 2, 2, *SLOTS[1]) == COLORS[world.by_name["book_0"].category.color]


def test_levels_and_carried_item_are_drawn_where_documented():
    world = make_world("table", "book", "hardback")
    place(world, "table_0", 2, 2)
    place(world, "book_0", 2, 2, level=0)  # under the table: bottom-left
    place(world, "hardback_0", 3, 2, level=2)  # on the table: top-right
    frame = render_frame(world, TS)
    assert _pixel(frame, 2, 2, *SLOTS[0]) == COLORS["white"]
    assert _pixel(frame, 3, 2, *SLOTS[2]) == COLORS["red"]
    empty = render_frame(make_world("book"), TS)
    world = make_world("book")
    carry(world, "book_0")
    held = render_frame(world, TS)
    assert not np.array_equal(_cell(held, 1, 1), _cell(empty, 1, 1))  # the agent cell shows what it holds
    assert np.array_equal(held[:, 2 * TS :], empty[:, 2 * TS :])


def test_states_change_the_picture():
    def frame_with(**states: bool) -> np.ndarray:
        world = make_world("printer")
        printer = place(world, "printer_0", 3, 3)
        printer.states.update(states)
        return _cell(render_frame(world, TS), 3, 3)

    plain = frame_with()
    assert not np.array_equal(plain, frame_with(toggled_on=True))
    assert not np.array_equal(plain, frame_with(dusty=True))
    assert not np.array_equal(frame_with(toggled_on=True), frame_with(dusty=True))


def test_highlight_lightens_the_view():
    world = make_world("book", size=10)
    face(world, 4, 4, direction=3)
    plain, lit = render_frame(world, TS), render_frame(world, TS, highlight_view=True)
    cells = view_cells(world)
    assert len(cells) == 49 and (3, 3) in cells and world.agent_pos in cells
    assert _cell(lit, 5, 1).mean() > _cell(plain, 5, 1).mean()
    assert np.array_equal(_cell(lit, 8, 8), _cell(plain, 8, 8))


def test_warm_frame_is_fast():
    env = gym.make("MiniBehavior/LayingWoodFloors-v0", render_mode="rgb_array")  # 16 x 16
    env.reset(seed=0)
    env.render()
    best = min(_timed(env.render) for _ in range(5))
    assert best < 0.010, f"warm 16x16 frame took {best * 1000:.1f} ms"
    assert render.tile.cache_info().hits > 0


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


# ----------------------------------------------------------------------------------------------- distinct looks
CATEGORIES = load_catalog().names()


def _look(category: str) -> np.ndarray:
    """The cell of one instance of ``category`` alone in a room (item on the floor, furniture top-left)."""
    world = make_world(category)
    place(world, f"{category}_0", 3, 3)
    frame = render_frame(world, TS)
    width, height = world.by_name[f"{category}_0"].category.footprint
    return frame[3 * TS : (3 + height) * TS, 3 * TS : (3 + width) * TS]


def test_every_category_has_its_own_glyph_and_colour():
    glyphs = {name: glyph_of(load_catalog()[name]) for name in CATEGORIES}
    assert all(
        g.shape in SHAPES and g.shape != "triangle" for g in glyphs.values()
    )  # triangles are the agent
    looks = {(g.color, g.shape, g.outlined, load_catalog()[n].furniture) for n, g in glyphs.items()}
    assert len(looks) == len(CATEGORIES)


def test_no_two_items_are_drawn_alike_nor_like_the_agent():
    items = [name for name in CATEGORIES if not load_catalog()[name].furniture]
    cells = {name: _look(name) for name in items}
    agent = _cell(render_frame(make_world("book"), TS), 1, 1)
    for i, a in enumerate(items):
        assert not np.array_equal(cells[a], agent)
        for b in items[i + 1 :]:
            assert not np.array_equal(cells[a], cells[b]), f"{a} and {b} look the same"


def test_furniture_of_one_colour_and_footprint_looks_different():
    furniture = [name for name in CATEGORIES if load_catalog()[name].furniture]
    for i, a in enumerate(furniture):
        for b in furniture[i + 1 :]:
            look_a, look_b = _look(a), _look(b)
            assert look_a.shape != look_b.shape or not np.array_equal(look_a, look_b), (
                f"{a} and {b} look alike"
            )


def test_a_new_category_changes_no_other_glyph():
    catalog = load_catalog()
    red = next(c for c in catalog.categories.values() if c.color == "red" and not c.furniture)
    newcomer = dataclasses.replace(
        red, name="zz_red_item", index=max(c.index for c in catalog.categories.values()) + 1
    )
    before = assign_glyphs(tuple(catalog.categories.values()), catalog.colors)
    after = assign_glyphs((*catalog.categories.values(), newcomer), catalog.colors)
    assert all(after[name] == glyph for name, glyph in before.items())
    assert (after["zz_red_item"].color, after["zz_red_item"].shape) not in {
        (g.color, g.shape) for n, g in before.items() if not catalog[n].furniture
    }


def test_legend_names_every_category_of_the_task():
    env = gym.make("MiniBehavior/SortingBooks-Gen-v1")
    env.reset(seed=0)
    world = env.unwrapped.world
    entries = legend_entries(world)
    assert [label for label, _ in entries] == [
        "agent",
        *dict.fromkeys(o.category.name for o in world.objects),
    ]
    frame = render_frame(world, TS)
    strip = legend_strip(world, frame.shape[1], icon_size=24)
    assert strip.shape[1] == frame.shape[1] and strip.shape[0] >= 24 + 2 * PAD
    assert with_legend(frame, world).shape == (frame.shape[0] + strip.shape[0], frame.shape[1], 3)
    one_row = legend_strip(world, 4000, icon_size=24)
    assert one_row.shape[0] == 24 + 2 * PAD
    band = one_row[PAD : PAD + 24]
    for label, obj in entries:  # each icon is drawn once, in order
        icon = legend_icon(obj, 24)
        hits = [x for x in range(4000 - 24) if np.array_equal(band[:, x : x + 24], icon)]
        assert len(hits) == 1 or label == "agent" and hits, label


# Frames of three tasks (seed 0, 16 px cells) as rendered on c064c03, when the colours were a Python table in
# env/render.py; moving them to the catalog's colors: table changed no pixel. (A change to the sampler or the
# renderer's marks changes these on purpose: recompute them then.)
FRAME_DIGESTS = {
    "sorting_books": "92d4f7e844c8d346182989bae09f4034b18787507c3c769a66912b3c846d4fff",
    "cleaning_up_the_kitchen_only": "05c8c41e7be9fa522e470e774badce1f822076bf6746ab33b6c5d6c9dc109052",
    "setting_up_candles": "3f50cd83244d1de91c832e00261c3d35c0403b61d5451e08ed9480de4da29936",
}


@pytest.mark.parametrize("key", sorted(FRAME_DIGESTS))
def test_frames_are_the_pixels_they_were_before_colours_became_catalog_data(key):
    import hashlib

    from minibehavior_abil.env.household import HouseholdEnv

    env = HouseholdEnv(key)
    env.reset(seed=0)
    frame = np.ascontiguousarray(render_frame(env.world, 16))
    assert hashlib.sha256(frame.tobytes()).hexdigest() == FRAME_DIGESTS[key]


def test_a_new_colour_is_one_line_of_the_catalog(data_copy):
    """A category coloured with a colour the catalog's table gains draws in it: no Python involved."""
    from minibehavior_abil.spec.catalog import parse_catalog

    path = data_copy / "tasks" / "_objects.yaml"
    text = path.read_text().replace("colors:\n", "colors:\n  aubergine: [97, 64, 81]\n", 1)
    catalog = parse_catalog(path, text=text.replace("    color: tan\n", "    color: aubergine\n", 1))
    changed = next(c for c in catalog.categories.values() if c.color == "aubergine")
    glyph = assign_glyphs((changed,), catalog.colors)[changed.name]
    assert glyph.rgb == (97, 64, 81)
    key = (glyph.rgb, glyph.shape, glyph.outlined, ())  # what render.item_key gives an item of it
    cell = render.tile(("floor", None, (None, key, None), None, False), 48)
    x, y = (int(v * 48) for v in SLOTS[1])
    assert tuple(int(c) for c in cell[y, x]) == (97, 64, 81)
    unknown = text.replace("    color: tan\n", "    color: mauve\n", 1)
    with pytest.raises(SpecError, match="unknown colour 'mauve': name one of the file's colors: table"):
        parse_catalog(path, text=unknown)
