"""One cell's pixels: floor, wall or doorway, a piece of furniture, up to three items and the agent.

A tile is drawn at 3x (``SUB``) and downsampled, as minigrid does, and cached by its content key, so a warm
frame is mostly array copies. What each mark means is listed in :mod:`minibehavior_abil.env.render`.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np
from minigrid.utils.rendering import downsample

from minibehavior_abil.env.drawing import (
    ICE,
    OUTLINE,
    RED_DOT,
    RGB,
    YELLOW,
    dot,
    drop,
    luma,
    mix,
    paint,
    speck_color,
)
from minibehavior_abil.env.drawing import shape as glyph_shape

SUB = 3  # supersampling factor, as in minigrid
WALL, GRID, AGENT = (100, 100, 100), (70, 70, 70), (255, 0, 0)
SILL = (140, 80, 35)  # a doorway's sill: the catalog's brown, fixed here because doors are no category
#: Item slot centres per level (x, y as fractions of the cell) and the item radius.
SLOTS = ((0.32, 0.68), (0.5, 0.5), (0.68, 0.32))
ITEM_R, CARRIED_R, RIM, STAMP = 0.22, 0.13, 0.04, (0.79, 0.79, 0.12)
SPECKS = (
    (0.1, 0.3),
    (0.3, 0.93),
    (0.55, 0.1),
    (0.62, 0.82),
    (0.9, 0.6),
    (0.42, 0.4),
    (0.83, 0.12),
    (0.08, 0.7),
)
ItemKey = tuple[RGB, str, bool, tuple[str, ...]]  # colour, glyph, light outline, true states
FurnitureKey = tuple[Any, ...]  # colour, glyph, light outline, style, cell in footprint, footprint, states


def draw_item(img: np.ndarray, item: ItemKey, cx: float, cy: float, r: float) -> None:
    """An item glyph in its colour with its state marks."""
    color, glyph, outlined, marks = item
    rim = ICE if "frozen" in marks else ((150, 150, 150) if luma(color) < 50 or outlined else OUTLINE)
    paint(img, rim, glyph_shape(glyph, cx, cy, r + RIM + (0.01 if "frozen" in marks else 0.0)))
    body = glyph_shape(glyph, cx, cy, r)
    paint(img, color, body)
    if "open" in marks:
        paint(img, mix(color, (255, 255, 255), 0.7), body, ("rect", 0, 1, 0, cy - 0.45 * r))
    if "cooked" in marks:
        paint(img, (85, 40, 10), ("circle", cx, cy, 0.45 * r))
    if "dusty" in marks:
        for dx, dy in ((-0.4, 0.1), (0.3, -0.35), (0.2, 0.45)):
            paint(img, speck_color(color), ("circle", cx + dx * r, cy + dy * r, 0.025), body)
    if "sliced" in marks:
        cut = (255, 255, 255) if luma(color) < 110 else OUTLINE
        paint(img, cut, ("line", cx - r, cy + r, cx + r, cy - r, 0.022), body)
    if "toggled_on" in marks:
        dot(img, cx, cy, 0.3 * r, YELLOW)
    if "stained" in marks:
        dot(img, cx + 1.05 * r, cy + 1.05 * r, 0.3 * r, RED_DOT)
    if "soaked" in marks:
        drop(img, cx - 0.95 * r, cy - 0.7 * r, 0.4 * r)


def draw_furniture(img: np.ndarray, furn: FurnitureKey) -> None:
    """One cell of a piece of furniture: fill, style, border of the footprint, glyph stamp and state marks."""
    color, glyph, outlined, style, col, row, w, h, marks = furn
    hollow, seam, legs, pillow, burners = style
    top, bottom, left, right = row == 0, row == h - 1, col == 0, col == w - 1
    img[:] = color
    if hollow:
        b = 0.16
        paint(img, mix(color, (0, 0, 0), 0.55), ("rect", b * left, 1 - b * right, b * top, 1 - b * bottom))
    if seam:
        mid = w / 2 - col
        if 0 <= mid <= 1:
            paint(img, mix(color, (0, 0, 0), 0.6), ("rect", max(mid - 0.035, 0), min(mid + 0.035, 1), 0, 1))
    if burners:
        paint(img, (40, 40, 40), ("ring", 0.5, 0.5, 0.2, 0.27))
    if pillow and left:
        paint(img, (245, 245, 245), ("rect", 0.12, 0.42, 0.15 if top else 0, 0.85 if bottom else 1))
    if "dusty" in marks:
        for x, y in SPECKS:
            paint(img, speck_color(color), ("circle", x, y, 0.03))
    _draw_border(img, mix(color, (0, 0, 0), 0.6), top, bottom, left, right, legs)
    if bottom and right:  # the category's glyph, so two pieces of one colour never look alike
        stamp = (255, 255, 255) if luma(color) < 110 or outlined else (30, 30, 30)
        paint(img, stamp, glyph_shape(glyph, *STAMP))
    if "open" in marks and top:
        paint(img, mix(color, (255, 255, 255), 0.75), ("rect", 0, 1, 0, 0.08))
    if top and left:
        _draw_furniture_marks(img, marks)


def _draw_border(
    img: np.ndarray, dark: tuple, top: bool, bottom: bool, left: bool, right: bool, legs: bool
) -> None:
    t = 0.05
    for edge, rect in (
        (top, (0, 1, 0, t)),
        (bottom, (0, 1, 1 - t, 1)),
        (left, (0, t, 0, 1)),
        (right, (1 - t, 1, 0, 1)),
    ):
        if edge:
            paint(img, dark, ("rect", *rect))
    if legs:
        corners = ((left, top, 0.05, 0.05), (right, top, 0.77, 0.05), (left, bottom, 0.05, 0.77))
        for edge_x, edge_y, x0, y0 in corners:  # no leg bottom-right: the glyph stamp sits there
            if edge_x and edge_y:
                paint(img, dark, ("rect", x0, x0 + 0.18, y0, y0 + 0.18))


def _draw_furniture_marks(img: np.ndarray, marks: tuple[str, ...]) -> None:
    """State dots in the top-left corner of a footprint."""
    if "toggled_on" in marks:
        dot(img, 0.17, 0.17, 0.1, YELLOW)
    if "stained" in marks:
        dot(img, 0.42, 0.17, 0.09, RED_DOT)
    if "soaked" in marks:
        drop(img, 0.17, 0.5, 0.08)
    if "frozen" in marks:
        paint(img, ICE, ("tri", 0.96, 0.74, 0.96, 0.96, 0.74, 0.96))


def _draw_base(img: np.ndarray, base: Any, gridlines: bool) -> None:
    if base == "wall":
        img[:] = WALL
        return
    if gridlines:
        paint(img, GRID, ("rect", 0, 0.031, 0, 1))
        paint(img, GRID, ("rect", 0, 1, 0, 0.031))
    if base != "floor":  # ("door", wall_runs_vertically)
        vertical = base[1]
        if vertical:
            jambs = (("rect", 0, 1, 0, 0.12), ("rect", 0, 1, 0.88, 1))
        else:
            jambs = (("rect", 0, 0.12, 0, 1), ("rect", 0.88, 1, 0, 1))
        for jamb in jambs:
            paint(img, WALL, jamb)
        sill = ("rect", 0.44, 0.56, 0.12, 0.88) if vertical else ("rect", 0.12, 0.88, 0.44, 0.56)
        paint(img, SILL, sill)


def _draw_agent(img: np.ndarray, direction: int, carried: ItemKey | None) -> None:
    theta = 0.5 * math.pi * direction
    halo = ("tri", 0.07, 0.11, 0.95, 0.50, 0.07, 0.89)  # a white edge sets the agent apart from the floor
    paint(img, (255, 255, 255), ("rot", halo, 0.5, 0.5, theta))
    paint(img, AGENT, ("rot", ("tri", 0.12, 0.19, 0.87, 0.50, 0.12, 0.81), 0.5, 0.5, theta))
    if carried is not None:
        cx, cy = 0.5 - 0.17 * math.cos(theta), 0.5 - 0.17 * math.sin(theta)
        draw_item(img, carried, round(cx, 4), round(cy, 4), CARRIED_R)


@lru_cache(maxsize=16384)
def tile(key: tuple, tile_size: int) -> np.ndarray:
    """One cell's pixels, drawn at 3x and downsampled; cached by its content (read-only array).

    ``key`` is ``(base, furniture key or None, item keys per level, (direction, carried) or None, lit)``.
    """
    base, furn, items, agent, highlight = key
    img = np.zeros((tile_size * SUB, tile_size * SUB, 3), dtype=np.uint8)
    _draw_base(img, base, furn is None)
    if furn is not None:
        draw_furniture(img, furn)
    for level, item in enumerate(items):
        if item is not None:
            draw_item(img, item, *SLOTS[level], ITEM_R)
    if agent is not None:
        _draw_agent(img, *agent)
    out = downsample(img, SUB)
    if highlight:
        out = out + 0.3 * (255 - out)
    out = out.astype(np.uint8)
    out.flags.writeable = False
    return out
