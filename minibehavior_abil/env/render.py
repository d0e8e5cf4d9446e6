"""RGB frames of a :class:`World` (minigrid-style tiles, 3x supersampled, cached by content) and a pygame window.

Primitives live in :mod:`~minibehavior_abil.env.drawing`, one cell's drawing in :mod:`~minibehavior_abil.env.tiles`,
the category glyphs in :mod:`~minibehavior_abil.env.glyphs` and the legend strip (``render --legend``) in
:mod:`~minibehavior_abil.env.legend`.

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
  bar; :mod:`~minibehavior_abil.env.glyphs` gives each category of a colour its own, in id order). **Items** are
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

import os

import numpy as np

from minibehavior_abil.env.glyphs import glyph_of
from minibehavior_abil.env.tiles import SLOTS, FurnitureKey, ItemKey, tile
from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World

__all__ = ["SLOTS", "HumanWindow", "furniture_key", "item_key", "render_frame", "view_cells"]


def _marks(obj: Obj) -> tuple[str, ...]:
    return tuple(name for name, value in obj.states.items() if value)


def item_key(obj: Obj) -> ItemKey:
    """What an item's drawing depends on: colour, glyph, outline and true states."""
    glyph = glyph_of(obj.category)
    return (glyph.rgb, glyph.shape, glyph.outlined, _marks(obj))


def furniture_key(obj: Obj, x: int, y: int) -> FurnitureKey:
    """Colour, glyph, style (hollow, seam, legs, pillow, burners), cell offset in the footprint, footprint, states."""
    cat, closed = obj.category, not obj.states.get("open", True)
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
        x - obj.pos[0],
        y - obj.pos[1],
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
