"""RGB frames of a :class:`World` (minigrid-style tiles, 3x supersampled, cached by content) and a pygame window.

Legend of a frame (``docs/images/*.png``):

* **walls** grey; **floor** black with grey grid lines; a **doorway** is floor with a brown threshold and grey
  jambs where it meets the wall.
* **furniture** fills its whole footprint with its catalog colour inside a dark border drawn around the footprint
  only, so a 3x2 table reads as one piece. A container that is open, or cannot be closed (shelf, sink, box,
  bucket, ashcan), is *hollow*: a darker interior in a frame of its colour, with the items inside visible. A
  closed one is solid with a dark seam down the middle and its contents are not drawn. Furniture something can
  lie under (table) has dark legs at its corners, walkable furniture (bed) a white pillow, a heat source (stove)
  burner rings.
* **items** are circles, squares, triangles or diamonds (picked by a stable hash of the category name) in the
  category colour with a dark outline, placed by level along the cell's rising diagonal: **level 0 bottom-left,
  level 1 centre, level 2 top-right** (low to high, like a staircase).
* **states** (small, the same everywhere): ``open`` a light top edge (furniture: along the footprint; items: the
  top of the shape); ``toggled_on`` a yellow dot; ``stained`` a red dot; ``soaked`` a blue drop; ``dusty``
  speckles; ``sliced`` a line across the item; ``cooked`` a dark core; ``frozen`` a light-blue rim (items) or
  corner (furniture). Furniture dots sit in the top-left corner of the footprint; item dots next to the item
  (drop above-left, red dot below-right, yellow dot on its centre).
* the **agent** is a red triangle pointing where it faces; what it carries is drawn small inside the triangle.
"""

from __future__ import annotations

import math
import os
import zlib
from functools import lru_cache
from types import MappingProxyType
from typing import Any

import numpy as np
from minigrid.core.constants import COLORS as MINIGRID_COLORS
from minigrid.utils.rendering import (
    downsample,
    fill_coords,
    point_in_circle,
    point_in_line,
    point_in_rect,
    point_in_triangle,
    rotate_fn,
)

from minibehavior_abil.env.world import Obj, World

RGB = tuple[int, int, int]
#: One distinct colour per category the five added tasks introduce (tasks/_objects.yaml, end of the file).
NEW_TASK_COLORS: dict[str, RGB] = {
    "beige": (225, 205, 160),
    "gold": (240, 190, 40),
    "khaki": (175, 165, 80),
    "lavender": (195, 165, 235),
    "maroon": (115, 25, 45),
    "olive": (110, 120, 30),
    "teal": (0, 135, 135),
    "cream": (255, 245, 200),
    "lime": (170, 240, 30),
    "crimson": (200, 15, 50),
    "magenta": (225, 40, 160),
    "navy": (25, 40, 125),
    "coral": (255, 115, 85),
    "indigo": (85, 45, 165),
    "cyan": (0, 220, 235),
    "plum": (130, 55, 110),
    "slate": (95, 115, 140),
}
#: Render colours: minigrid's six plus the catalog's extra household colours.
COLORS: MappingProxyType[str, RGB] = MappingProxyType(
    {name: (int(c[0]), int(c[1]), int(c[2])) for name, c in MINIGRID_COLORS.items()}
    | {"orange": (255, 140, 0), "white": (235, 235, 235), "brown": (140, 80, 35), "pink": (255, 150, 200),
       "tan": (210, 180, 140), "l_blue": (150, 205, 255), "l_green": (150, 230, 140), "black": (25, 25, 25)}
    | NEW_TASK_COLORS
)  # fmt: skip
SHAPES = ("circle", "square", "triangle", "diamond")
SUB = 3  # supersampling factor, as in minigrid
WALL, GRID, AGENT, OUTLINE = (100, 100, 100), (70, 70, 70), (255, 0, 0), (20, 20, 20)
YELLOW, RED_DOT, DROP, ICE = (255, 230, 0), (230, 0, 0), (30, 110, 255), (190, 235, 255)
#: Item slot centres per level (x, y as fractions of the cell) and the item radius.
SLOTS = ((0.32, 0.68), (0.5, 0.5), (0.68, 0.32))
ITEM_R, CARRIED_R, RIM = 0.22, 0.13, 0.04
SPECKS = ((0.1, 0.3), (0.3, 0.93), (0.55, 0.1), (0.62, 0.82), (0.9, 0.6), (0.42, 0.4), (0.83, 0.12), (0.08, 0.7))  # fmt: skip
Spec = tuple[Any, ...]
ItemKey = tuple[str, str, tuple[str, ...]]  # colour, shape, true states


# ------------------------------------------------------------------------------------------------ primitives
def _fn(spec: Spec):
    kind, *p = spec
    if kind == "rect":
        return point_in_rect(*p)
    if kind == "circle":
        return point_in_circle(*p)
    if kind == "ring":
        outer, inner = point_in_circle(p[0], p[1], p[3]), point_in_circle(p[0], p[1], p[2])
        return lambda x, y: outer(x, y) and not inner(x, y)
    if kind == "tri":
        return point_in_triangle(p[0:2], p[2:4], p[4:6])
    if kind == "line":
        return point_in_line(*p)
    if kind == "rot":
        return rotate_fn(_fn(p[0]), p[1], p[2], p[3])
    raise ValueError(f"unknown shape {kind!r}")


@lru_cache(maxsize=4096)
def _mask(size: int, spec: Spec) -> np.ndarray:
    """Boolean mask of a primitive on a ``size`` x ``size`` supersampled tile (computed once with fill_coords)."""
    img = np.zeros((size, size), dtype=np.uint8)
    fill_coords(img, _fn(spec), 1)
    return img.astype(bool)


def _paint(img: np.ndarray, color: RGB, *specs: Spec) -> None:
    """Paint the intersection of the primitives' masks."""
    mask = _mask(img.shape[0], specs[0])
    for spec in specs[1:]:
        mask = mask & _mask(img.shape[0], spec)
    img[mask] = color


def _luma(c: RGB) -> float:
    return 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]


def _mix(c: RGB, other: RGB, t: float) -> RGB:
    return tuple(int(a + (b - a) * t) for a, b in zip(c, other, strict=True))  # type: ignore[return-value]


def _speck_color(c: RGB) -> RGB:
    return (90, 50, 15) if _luma(c) > 110 else (225, 200, 150)


def _dot(img: np.ndarray, x: float, y: float, r: float, color: RGB) -> None:
    _paint(img, OUTLINE, ("circle", x, y, r + 0.02))
    _paint(img, color, ("circle", x, y, r))


def _drop(img: np.ndarray, x: float, y: float, r: float) -> None:
    for color, grow in ((ICE, 0.025), (DROP, 0.0)):  # a light rim: drops often sit on blue sinks
        _paint(img, color, ("circle", x, y + 0.01, r + grow))
        _paint(img, color, ("tri", x - r - grow, y, x, y - 2.2 * r - grow, x + r + grow, y))


# ------------------------------------------------------------------------------------------------ items
def _shape(shape: str, cx: float, cy: float, r: float) -> Spec:
    if shape == "circle":
        return ("circle", cx, cy, r)
    if shape == "square":
        return ("rect", cx - 0.85 * r, cx + 0.85 * r, cy - 0.85 * r, cy + 0.85 * r)
    if shape == "triangle":
        return ("tri", cx, cy - 1.1 * r, cx - 1.1 * r, cy + 0.85 * r, cx + 1.1 * r, cy + 0.85 * r)
    return ("rot", ("rect", cx - 0.8 * r, cx + 0.8 * r, cy - 0.8 * r, cy + 0.8 * r), cx, cy, math.pi / 4)


def _draw_item(img: np.ndarray, item: ItemKey, cx: float, cy: float, r: float) -> None:
    color_name, shape, marks = item
    color = COLORS[color_name]
    rim = ICE if "frozen" in marks else ((150, 150, 150) if _luma(color) < 50 else OUTLINE)
    _paint(img, rim, _shape(shape, cx, cy, r + RIM + (0.01 if "frozen" in marks else 0.0)))
    body = _shape(shape, cx, cy, r)
    _paint(img, color, body)
    if "open" in marks:
        _paint(img, _mix(color, (255, 255, 255), 0.7), body, ("rect", 0, 1, 0, cy - 0.45 * r))
    if "cooked" in marks:
        _paint(img, (85, 40, 10), ("circle", cx, cy, 0.45 * r))
    if "dusty" in marks:
        for dx, dy in ((-0.4, 0.1), (0.3, -0.35), (0.2, 0.45)):
            _paint(img, _speck_color(color), ("circle", cx + dx * r, cy + dy * r, 0.025), body)
    if "sliced" in marks:
        cut = (255, 255, 255) if _luma(color) < 110 else OUTLINE
        _paint(img, cut, ("line", cx - r, cy + r, cx + r, cy - r, 0.022), body)
    if "toggled_on" in marks:
        _dot(img, cx, cy, 0.3 * r, YELLOW)
    if "stained" in marks:
        _dot(img, cx + 1.05 * r, cy + 1.05 * r, 0.3 * r, RED_DOT)
    if "soaked" in marks:
        _drop(img, cx - 0.95 * r, cy - 0.7 * r, 0.4 * r)


# ------------------------------------------------------------------------------------------------ furniture
def _draw_furniture(img: np.ndarray, furn: tuple) -> None:
    color_name, style, col, row, w, h, marks = furn
    hollow, seam, legs, pillow, burners = style
    color = COLORS[color_name]
    top, bottom, left, right = row == 0, row == h - 1, col == 0, col == w - 1
    img[:] = color
    if hollow:
        b = 0.16
        _paint(img, _mix(color, (0, 0, 0), 0.55), ("rect", b * left, 1 - b * right, b * top, 1 - b * bottom))
    if seam:
        mid = w / 2 - col
        if 0 <= mid <= 1:
            _paint(img, _mix(color, (0, 0, 0), 0.6), ("rect", max(mid - 0.035, 0), min(mid + 0.035, 1), 0, 1))
    if burners:
        _paint(img, (40, 40, 40), ("ring", 0.5, 0.5, 0.2, 0.27))
    if pillow and left:
        _paint(img, (245, 245, 245), ("rect", 0.12, 0.42, 0.15 if top else 0, 0.85 if bottom else 1))
    if "dusty" in marks:
        for x, y in SPECKS:
            _paint(img, _speck_color(color), ("circle", x, y, 0.03))
    dark, t = _mix(color, (0, 0, 0), 0.6), 0.05
    for edge, rect in ((top, (0, 1, 0, t)), (bottom, (0, 1, 1 - t, 1)), (left, (0, t, 0, 1)), (right, (1 - t, 1, 0, 1))):  # fmt: skip
        if edge:
            _paint(img, dark, ("rect", *rect))
    if legs:
        for edge_x, edge_y, x0, y0 in ((left, top, 0.05, 0.05), (right, top, 0.77, 0.05),
                                       (left, bottom, 0.05, 0.77), (right, bottom, 0.77, 0.77)):  # fmt: skip
            if edge_x and edge_y:
                _paint(img, dark, ("rect", x0, x0 + 0.18, y0, y0 + 0.18))
    if "open" in marks and top:
        _paint(img, _mix(color, (255, 255, 255), 0.75), ("rect", 0, 1, 0, 0.08))
    if top and left:
        _draw_furniture_marks(img, marks)


def _draw_furniture_marks(img: np.ndarray, marks: tuple[str, ...]) -> None:
    """State dots in the top-left corner of a footprint."""
    if "toggled_on" in marks:
        _dot(img, 0.17, 0.17, 0.1, YELLOW)
    if "stained" in marks:
        _dot(img, 0.42, 0.17, 0.09, RED_DOT)
    if "soaked" in marks:
        _drop(img, 0.17, 0.5, 0.08)
    if "frozen" in marks:
        _paint(img, ICE, ("tri", 0.96, 0.74, 0.96, 0.96, 0.74, 0.96))


# ------------------------------------------------------------------------------------------------ tiles
def _draw_base(img: np.ndarray, base: Any, gridlines: bool) -> None:
    if base == "wall":
        img[:] = WALL
        return
    if gridlines:
        _paint(img, GRID, ("rect", 0, 0.031, 0, 1))
        _paint(img, GRID, ("rect", 0, 1, 0, 0.031))
    if base != "floor":  # ("door", wall_runs_vertically)
        vertical = base[1]
        jambs = (("rect", 0, 1, 0, 0.12), ("rect", 0, 1, 0.88, 1)) if vertical else (
            ("rect", 0, 0.12, 0, 1), ("rect", 0.88, 1, 0, 1))  # fmt: skip
        for jamb in jambs:
            _paint(img, WALL, jamb)
        sill = ("rect", 0.44, 0.56, 0.12, 0.88) if vertical else ("rect", 0.12, 0.88, 0.44, 0.56)
        _paint(img, COLORS["brown"], sill)


@lru_cache(maxsize=16384)
def _tile(key: tuple, tile_size: int) -> np.ndarray:
    """One cell's pixels, drawn at 3x and downsampled; cached by its content (read-only array)."""
    base, furn, items, agent, highlight = key
    img = np.zeros((tile_size * SUB, tile_size * SUB, 3), dtype=np.uint8)
    _draw_base(img, base, furn is None)
    if furn is not None:
        _draw_furniture(img, furn)
    for level, item in enumerate(items):
        if item is not None:
            _draw_item(img, item, *SLOTS[level], ITEM_R)
    if agent is not None:
        direction, carried = agent
        theta = 0.5 * math.pi * direction
        halo = ("tri", 0.07, 0.11, 0.95, 0.50, 0.07, 0.89)  # a white edge tells the agent from red items
        _paint(img, (255, 255, 255), ("rot", halo, 0.5, 0.5, theta))
        _paint(img, AGENT, ("rot", ("tri", 0.12, 0.19, 0.87, 0.50, 0.12, 0.81), 0.5, 0.5, theta))
        if carried is not None:
            cx, cy = 0.5 - 0.17 * math.cos(theta), 0.5 - 0.17 * math.sin(theta)
            _draw_item(img, carried, round(cx, 4), round(cy, 4), CARRIED_R)
    tile = downsample(img, SUB)
    if highlight:
        tile = tile + 0.3 * (255 - tile)
    out = tile.astype(np.uint8)
    out.flags.writeable = False
    return out


def _marks(obj: Obj) -> tuple[str, ...]:
    return tuple(name for name, value in obj.states.items() if value)


def _item_key(obj: Obj) -> ItemKey:
    shape = SHAPES[zlib.crc32(obj.category.name.encode()) % len(SHAPES)]
    return (obj.category.color, shape, _marks(obj))


def _furniture_key(obj: Obj, x: int, y: int) -> tuple:
    """Colour, style (hollow, seam, legs, pillow, burners), cell offset in the footprint, footprint, states."""
    cat, closed = obj.category, not obj.states.get("open", True)
    style = (bool(cat.contain_levels) and not closed, closed, cat.bottom_level > 0, cat.walkable,
             "heat_source" in cat.roles)  # fmt: skip
    return (cat.color, style, x - obj.pos[0], y - obj.pos[1], *cat.footprint, _marks(obj))


def view_cells(world: World, size: int = 7) -> set[tuple[int, int]]:
    """Grid cells of the agent's egocentric ``size`` x ``size`` view (it sits mid-bottom, looking ahead)."""
    (ax, ay), (fx, fy) = world.agent_pos, ((1, 0), (0, 1), (-1, 0), (0, -1))[world.agent_dir]
    rx, ry = -fy, fx
    half = size // 2
    return {(ax + f * fx + s * rx, ay + f * fy + s * ry) for f in range(size) for s in range(-half, half + 1)}


def _door_key(world: World, x: int, y: int) -> tuple[str, bool]:
    return ("door", (y > 0 and world.wall[x][y - 1]) or (y + 1 < world.height and world.wall[x][y + 1]))


def render_frame(world: World, tile_size: int = 32, highlight_view: bool = False) -> np.ndarray:
    """The whole grid as an ``(height * tile_size, width * tile_size, 3)`` uint8 RGB image.

    Args:
        world: the state to draw.
        tile_size: pixels per cell.
        highlight_view: lighten the cells of the agent's 7x7 egocentric view (as minigrid does).
    """
    ts = tile_size
    frame = np.zeros((world.height * ts, world.width * ts, 3), dtype=np.uint8)
    lit = view_cells(world) if highlight_view else ()
    items = {
        id(o): None if world.closed_container(o) else _item_key(o) for o in world.objects if not o.furniture
    }
    carried = _item_key(world.carrying) if world.carrying is not None else None
    for x in range(world.width):
        for y in range(world.height):
            base = "wall" if world.wall[x][y] else (_door_key(world, x, y) if world.door[x][y] else "floor")
            piece = world.furn[x][y]
            furn = None if piece is None else _furniture_key(piece, x, y)
            cell = tuple(None if o is None else items[id(o)] for o in world.items[x][y])
            agent = (world.agent_dir, carried) if (x, y) == world.agent_pos else None
            tile = _tile((base, furn, cell, agent, (x, y) in lit), ts)
            frame[y * ts : (y + 1) * ts, x * ts : (x + 1) * ts] = tile
    return frame


class HumanWindow:
    """A pygame window showing frames with a caption underneath (like minigrid's ``human`` render mode)."""

    def __init__(self, title: str = "minibehavior-abil") -> None:
        self.title = title
        self._screen = None
        self._font = None

    def show(self, frame: np.ndarray, caption: str = "") -> None:
        """Display ``frame`` (H, W, 3 uint8) with up to three lines of ``caption`` below it."""
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        height, width = frame.shape[:2]
        bar = 66
        if self._screen is None or self._screen.get_size() != (width, height + bar):
            pygame.display.init()
            pygame.font.init()
            self._screen = pygame.display.set_mode((width, height + bar))
            pygame.display.set_caption(self.title)
            self._font = pygame.font.Font(None, 20)
        self._screen.fill((255, 255, 255))
        surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.transpose(1, 0, 2)))
        self._screen.blit(surface, (0, 0))
        for i, line in enumerate(self._wrap(caption, width - 12)[:3]):
            self._screen.blit(self._font.render(line, True, (0, 0, 0)), (6, height + 4 + 20 * i))
        pygame.event.pump()
        pygame.display.flip()

    def _wrap(self, text: str, width: int) -> list[str]:
        lines, line = [], ""
        for word in text.split():
            trial = f"{line} {word}".strip()
            if line and self._font.size(trial)[0] > width:
                lines.append(line)
                trial = word
            line = trial
        return [*lines, line] if line else lines

    def wait_key(self) -> str:
        """Block until a key is pressed; return its pygame name (``"left"``, ``"0"``, ``"escape"``...).

        Closing the window returns ``"escape"``.
        """
        import pygame

        while True:
            event = pygame.event.wait()
            if event.type == pygame.QUIT:
                return "escape"
            if event.type == pygame.KEYDOWN:
                return pygame.key.name(event.key)

    def close(self) -> None:
        """Close the window."""
        if self._screen is not None:
            import pygame

            pygame.display.quit()
            self._screen = None
