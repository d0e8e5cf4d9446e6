"""RGB frames of a :class:`World` (minigrid-style tiles, 3x supersampled, cached by content), a legend strip and a
pygame window.

Drawing primitives: a shape is a small tuple spec (``("circle", cx, cy, r)``, ``("rect", x0, x1, y0, y1)``, ...)
in cell fractions; its mask on a supersampled tile is computed once with minigrid's ``fill_coords`` and cached.
The categories' colours are catalog data (``colors:`` in ``tasks/_objects.yaml``); only the marks' fixed colours
are here. A category's look is its catalog colour plus a glyph from :data:`SHAPES`: within one colour (items and
furniture counted separately), categories take the glyphs in the order of their append-only ids, so a new
category gets the next free glyph of its colour and no existing category changes its look; a colour shared by
more categories than there are glyphs repeats the glyphs with a light outline (``outlined``). A tile (one cell:
floor, wall or doorway, a piece of furniture, up to three items and the agent) is drawn at 3x (``SUB``) and
downsampled, as minigrid does, and cached by its content key, so a warm frame is mostly array copies. The legend
strip (``abil-bench render --legend``, appended below each frame) names the agent and every category of the
task with its look, drawn with the same tiles; names use pygame's default font (no display is needed).

Legend of a frame (``docs/images/*.png``):

* **walls** grey; **floor** black with grey grid lines; a **doorway** is floor with a brown threshold and grey
  jambs where it meets the wall.
* **furniture** fills its whole footprint with its catalog colour inside a dark border drawn around the footprint
  only, so a 3x2 table reads as one piece. A container that is open, or cannot be closed (shelf, sink, box,
  bucket, ashcan), is *hollow*: a darker interior in a frame of its colour, with the items inside visible. A
  closed one is solid with a dark seam down the middle and its contents are not drawn. Furniture something can
  lie under (table) has dark legs at its corners, walkable furniture (bed) a white pillow, a heat source (stove)
  burner rings.
* **every category looks different**: its catalog colour plus a glyph (circle, square, diamond, ring, plus,
  bar; :mod:`~minibehavior_abil.env.render` gives each category of a colour its own, in id order). **Items** are
  their glyph in their colour with a dark outline, placed by level along the cell's rising diagonal: **level 0
  bottom-left, level 1 centre, level 2 top-right** (low to high, like a staircase). **Furniture** carries its
  glyph as a small stamp in the bottom-right cell of its footprint.
* **states** (small, the same everywhere): ``open`` a light top edge (furniture: along the footprint; items: the
  top of the shape); ``toggled_on`` a yellow dot; ``stained`` a red dot; ``soaked`` a blue drop; ``dusty``
  speckles; ``sliced`` a line across the item; ``cooked`` a dark core; ``frozen`` a light-blue rim (items) or
  corner (furniture). Furniture dots sit in the top-left corner of the footprint; item dots next to the item
  (drop above-left, red dot below-right, yellow dot on its centre).
* the **agent** is a red triangle with a white edge pointing where it faces (no category uses a triangle); what
  it carries is drawn small inside the triangle.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
from minigrid.utils.rendering import (
    downsample,
    fill_coords,
    point_in_circle,
    point_in_line,
    point_in_rect,
    point_in_triangle,
    rotate_fn,
)

from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World
from minibehavior_abil.spec.catalog import ObjectCategory, load_catalog

if TYPE_CHECKING:
    import pygame

__all__ = ["HumanWindow", "SLOTS", "furniture_key", "item_key", "render_frame", "view_cells"]


RGB = tuple[int, int, int]
Spec = tuple[Any, ...]

#: Glyphs of the categories (items draw them, furniture stamps them in a corner). No triangle: that is the agent.
SHAPES = ("circle", "square", "diamond", "ring", "plus", "bar")
OUTLINE, YELLOW, RED_DOT, DROP, ICE = (
    (20, 20, 20),
    (255, 230, 0),
    (230, 0, 0),
    (30, 110, 255),
    (190, 235, 255),
)


def _fn(spec: Spec) -> Callable[[float, float], bool]:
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
    if kind == "union":
        parts = [_fn(part) for part in p]
        return lambda x, y: any(part(x, y) for part in parts)
    raise ValueError(f"unknown shape {kind!r}")


@lru_cache(maxsize=4096)
def _mask(size: int, spec: Spec) -> np.ndarray:
    """Boolean mask of a primitive on a ``size`` x ``size`` supersampled tile (computed once with fill_coords)."""
    img = np.zeros((size, size), dtype=np.uint8)
    fill_coords(img, _fn(spec), 1)
    return img.astype(bool)


def paint(img: np.ndarray, color: RGB, *specs: Spec) -> None:
    """Paint the intersection of the primitives' masks."""
    mask = _mask(img.shape[0], specs[0])
    for spec in specs[1:]:
        mask = mask & _mask(img.shape[0], spec)
    img[mask] = color


def luma(c: RGB) -> float:
    """Perceived brightness (0..255)."""
    return 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]


def mix(c: RGB, other: RGB, t: float) -> RGB:
    """``c`` moved a fraction ``t`` towards ``other``."""
    return tuple(int(a + (b - a) * t) for a, b in zip(c, other, strict=True))  # type: ignore[return-value]


def speck_color(c: RGB) -> RGB:
    """Dust specks that show on ``c``."""
    return (90, 50, 15) if luma(c) > 110 else (225, 200, 150)


def dot(img: np.ndarray, x: float, y: float, r: float, color: RGB) -> None:
    """A state dot with a dark outline."""
    paint(img, OUTLINE, ("circle", x, y, r + 0.02))
    paint(img, color, ("circle", x, y, r))


def drop(img: np.ndarray, x: float, y: float, r: float) -> None:
    """The ``soaked`` water drop (with a light rim: drops often sit on blue sinks)."""
    for color, grow in ((ICE, 0.025), (DROP, 0.0)):
        paint(img, color, ("circle", x, y + 0.01, r + grow))
        paint(img, color, ("tri", x - r - grow, y, x, y - 2.2 * r - grow, x + r + grow, y))


def glyph_shape(name: str, cx: float, cy: float, r: float) -> Spec:
    """The spec of glyph ``name`` (one of :data:`SHAPES`) centred at ``(cx, cy)`` with radius ``r``."""
    if name == "circle":
        return ("circle", cx, cy, r)
    if name == "square":
        return ("rect", cx - 0.85 * r, cx + 0.85 * r, cy - 0.85 * r, cy + 0.85 * r)
    if name == "diamond":
        return ("rot", ("rect", cx - 0.8 * r, cx + 0.8 * r, cy - 0.8 * r, cy + 0.8 * r), cx, cy, math.pi / 4)
    if name == "ring":
        return ("ring", cx, cy, 0.5 * r, r)
    if name == "plus":
        arm = 0.38 * r
        return (
            "union",
            ("rect", cx - r, cx + r, cy - arm, cy + arm),
            ("rect", cx - arm, cx + arm, cy - r, cy + r),
        )
    if name == "bar":
        return ("rect", cx - 1.05 * r, cx + 1.05 * r, cy - 0.5 * r, cy + 0.5 * r)
    raise ValueError(f"unknown glyph {name!r} (valid choices: {', '.join(SHAPES)})")


@dataclass(frozen=True)
class Glyph:
    """How a category is drawn: ``color`` (a catalog colour name) and its ``rgb``, ``shape``, and whether its
    outline is light."""

    color: str
    rgb: RGB
    shape: str
    outlined: bool = False


def assign_glyphs(categories: tuple[ObjectCategory, ...], colors: Mapping[str, RGB]) -> dict[str, Glyph]:
    """Name -> :class:`Glyph` for ``categories``; unique as long as a colour holds at most ``2 * len(SHAPES)``.

    ``colors``: the catalog's colour table (name -> RGB).
    """
    taken: dict[tuple[str, bool], int] = {}
    out = {}
    for category in sorted(categories, key=lambda c: (c.index, c.name)):
        group = (category.color, category.furniture)
        rank = taken.get(group, 0)
        taken[group] = rank + 1
        shape = SHAPES[rank % len(SHAPES)]
        r, g, b = colors[category.color]
        out[category.name] = Glyph(category.color, (r, g, b), shape, rank >= len(SHAPES))
    return out


@lru_cache(maxsize=1)
def _catalog_glyphs() -> dict[str, Glyph]:
    catalog = load_catalog()
    return assign_glyphs(tuple(catalog.categories.values()), catalog.colors)


def glyph_of(category: ObjectCategory) -> Glyph:
    """The glyph of a category of the package's catalog (any other category: ranked on its own, its colour
    from the package's colour table)."""
    catalog = load_catalog()
    if category.name in catalog and catalog[category.name] == category:
        return _catalog_glyphs()[category.name]
    return assign_glyphs((category,), catalog.colors)[category.name]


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
        jambs: tuple[Spec, Spec]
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


def _marks(obj: Obj) -> tuple[str, ...]:
    return tuple(name for name, value in obj.states.items() if value)


def item_key(obj: Obj) -> ItemKey:
    """What an item's drawing depends on: colour, glyph, outline and true states."""
    glyph = glyph_of(obj.category)
    return (glyph.rgb, glyph.shape, glyph.outlined, _marks(obj))


def furniture_key(obj: Obj, x: int, y: int) -> FurnitureKey:
    """Colour, glyph, style (hollow, seam, legs, pillow, burners), cell offset in the footprint, footprint, states."""
    assert obj.pos is not None, f"{obj.name} is furniture, never carried"
    (left, top), cat, closed = obj.pos, obj.category, not obj.states.get("open", True)
    style = (
        bool(cat.contain_levels) and not closed,
        closed,
        cat.bottom_level > 0,
        cat.walkable,
        "heat_source" in cat.roles,
    )
    glyph = glyph_of(cat)
    return (
        glyph.rgb,
        glyph.shape,
        glyph.outlined,
        style,
        x - left,
        y - top,
        *cat.footprint,
        _marks(obj),
    )


def view_cells(world: World, size: int = 7) -> set[tuple[int, int]]:
    """Grid cells of the agent's egocentric ``size`` x ``size`` view (it sits mid-bottom, looking ahead)."""
    (ax, ay), (fx, fy) = world.agent_pos, DIR_TO_VEC[world.agent_dir]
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
        id(o): None if world.closed_container(o) else item_key(o) for o in world.objects if not o.furniture
    }
    carried = item_key(world.carrying) if world.carrying is not None else None
    for x in range(world.width):
        for y in range(world.height):
            base = "wall" if world.wall[x][y] else (_door_key(world, x, y) if world.door[x][y] else "floor")
            piece = world.furn[x][y]
            furn = None if piece is None else furniture_key(piece, x, y)
            cell = tuple(None if o is None else items[id(o)] for o in world.items[x][y])
            agent = (world.agent_dir, carried) if (x, y) == world.agent_pos else None
            pixels = tile((base, furn, cell, agent, (x, y) in lit), ts)
            frame[y * ts : (y + 1) * ts, x * ts : (x + 1) * ts] = pixels
    return frame


def _wrap(font: pygame.font.Font, text: str, width: int) -> list[str]:
    """``text`` cut into lines no wider than ``width`` pixels in ``font``."""
    lines, line = [], ""
    for word in text.split():
        trial = f"{line} {word}".strip()
        if line and font.size(trial)[0] > width:
            lines.append(line)
            trial = word
        line = trial
    return [*lines, line] if line else lines


class HumanWindow:
    """A pygame window showing frames with a caption underneath (like minigrid's ``human`` render mode)."""

    def __init__(self, title: str = "minibehavior-abil") -> None:
        self.title = title
        self._screen: pygame.Surface | None = None
        self._font: pygame.font.Font | None = None

    def show(self, frame: np.ndarray, caption: str = "") -> None:
        """Display ``frame`` (H, W, 3 uint8) with up to three lines of ``caption`` below it."""
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        height, width = frame.shape[:2]
        bar = 66
        screen, font = self._screen, self._font
        if screen is None or font is None or screen.get_size() != (width, height + bar):
            pygame.display.init()
            pygame.font.init()
            screen = self._screen = pygame.display.set_mode((width, height + bar))
            pygame.display.set_caption(self.title)
            font = self._font = pygame.font.Font(None, 20)
        screen.fill((255, 255, 255))
        surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.transpose(1, 0, 2)))
        screen.blit(surface, (0, 0))
        for i, line in enumerate(_wrap(font, caption, width - 12)[:3]):
            screen.blit(font.render(line, True, (0, 0, 0)), (6, height + 4 + 20 * i))
        pygame.event.pump()
        pygame.display.flip()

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


def labelled_strip(icons: Sequence[tuple[str, np.ndarray]], width: int, icon_size: int = 24) -> np.ndarray:
    """A legend strip like :func:`legend_strip` from ``(label, icon)`` pairs drawn elsewhere (another domain's
    tiles, e.g. minigrid's for BabyAI), each icon ``icon_size`` x ``icon_size``."""
    return _lay_out([(icon, _text(label, icon_size)) for label, icon in icons], width, icon_size)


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
