"""Rendering: every registered id draws headless, every colour is drawable, closed containers hide their contents."""

from __future__ import annotations

import dataclasses
import time

import gymnasium as gym
import numpy as np
import pytest
from conftest import carry, face, make_world, place

from minibehavior_abil.env import render
from minibehavior_abil.env.render import COLORS, SLOTS, render_frame, view_cells
from minibehavior_abil.spec.vocabulary import COLORS as VOCABULARY_COLORS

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
    assert set(VOCABULARY_COLORS) <= set(COLORS)
    for name in VOCABULARY_COLORS:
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
    assert render._tile.cache_info().hits > 0


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start
