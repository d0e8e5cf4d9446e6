"""A legend strip naming what a frame shows: the agent and every category of the task, with its look.

``abil-bench render --legend`` appends it below each frame. Icons are drawn with the same tiles as the frame;
names are written with pygame's default font (pygame-ce is a dependency; no display is needed for fonts).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from minibehavior_abil.env.render import furniture_key, item_key
from minibehavior_abil.env.tiles import tile
from minibehavior_abil.env.world import Obj, World

BACKGROUND, TEXT = (30, 30, 30), (235, 235, 235)
PAD = 4


def legend_icon(obj: Obj | None, size: int) -> np.ndarray:
    """The look of ``obj``'s category in a plain state (``None``: the agent), as one ``size`` x ``size`` tile."""
    if obj is None:
        return tile(("floor", None, (None, None, None), (0, None), False), size)
    plain = Obj(obj.name, obj.category, obj.index)  # default states, at the origin of a 1x1 view
    plain.pos = (0, 0)
    if obj.furniture:
        one_cell = (*furniture_key(plain, 0, 0)[:6], 1, 1, ())
        return tile(("floor", one_cell, (None, None, None), None, False), size)
    return tile(("floor", None, (None, item_key(plain), None), None, False), size)


def _text(label: str, height: int) -> np.ndarray:
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    pygame.font.init()
    surface = pygame.font.Font(None, max(12, int(height * 0.9))).render(label, True, TEXT, BACKGROUND)
    return pygame.surfarray.array3d(surface).transpose(1, 0, 2)


def legend_entries(world: World) -> list[tuple[str, Obj | None]]:
    """``(label, representative object)`` for the agent and each category, in observation row order."""
    seen: dict[str, Obj] = {}
    for obj in world.objects:
        seen.setdefault(obj.category.name, obj)
    return [("agent", None), *seen.items()]


def legend_strip(world: World, width: int, icon_size: int = 24) -> np.ndarray:
    """An RGB strip ``(H, width, 3)`` with one icon and name per category of ``world`` (wrapped into rows)."""
    pieces = [(legend_icon(obj, icon_size), _text(label, icon_size)) for label, obj in legend_entries(world)]
    return _lay_out(pieces, width, icon_size)


def _lay_out(pieces: Sequence[tuple[np.ndarray, np.ndarray]], width: int, icon_size: int) -> np.ndarray:
    rows: list[list[tuple[int, np.ndarray, np.ndarray]]] = [[]]
    x = PAD
    for icon, text in pieces:
        needed = icon_size + PAD + text.shape[1] + 3 * PAD
        if rows[-1] and x + needed > width:
            rows.append([])
            x = PAD
        rows[-1].append((x, icon, text))
        x += needed
    line = icon_size + PAD
    strip = np.empty((PAD + line * len(rows), width, 3), dtype=np.uint8)
    strip[:] = BACKGROUND
    for r, row in enumerate(rows):
        top = PAD + r * line
        for x0, icon, text in row:
            strip[top : top + icon_size, x0 : x0 + icon_size] = icon
            text = text[:icon_size, : max(0, width - (x0 + icon_size + PAD))]
            y0, x1 = top + (icon_size - text.shape[0]) // 2, x0 + icon_size + PAD
            strip[y0 : y0 + text.shape[0], x1 : x1 + text.shape[1]] = text
    return strip


def with_legend(frame: np.ndarray, world: World, icon_size: int = 24) -> np.ndarray:
    """``frame`` with the legend strip of ``world`` appended below it."""
    return np.concatenate([frame, legend_strip(world, frame.shape[1], icon_size)], axis=0)
