"""Which glyph each category is drawn with, so that no two categories look alike.

A category's look is its catalog colour plus a glyph from :data:`~minibehavior_abil.env.drawing.SHAPES`.
Within one colour (items and furniture counted separately), categories take the glyphs in the order of their
append-only ids, so a new category gets the next free glyph of its colour and no existing category changes
its look. A colour shared by more categories than there are glyphs repeats the glyphs with a light outline
(``outlined``), which still tells them apart.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from minibehavior_abil.env.drawing import SHAPES
from minibehavior_abil.spec.catalog import ObjectCategory, load_catalog


@dataclass(frozen=True)
class Glyph:
    """How a category is drawn: ``color`` (a render colour name), ``shape`` and whether its outline is light."""

    color: str
    shape: str
    outlined: bool = False


def assign_glyphs(categories: tuple[ObjectCategory, ...]) -> dict[str, Glyph]:
    """Name -> :class:`Glyph` for ``categories``; unique as long as a colour holds at most ``2 * len(SHAPES)``."""
    taken: dict[tuple[str, bool], int] = {}
    out = {}
    for category in sorted(categories, key=lambda c: (c.index, c.name)):
        group = (category.color, category.furniture)
        rank = taken.get(group, 0)
        taken[group] = rank + 1
        out[category.name] = Glyph(category.color, SHAPES[rank % len(SHAPES)], rank >= len(SHAPES))
    return out


@lru_cache(maxsize=1)
def _catalog_glyphs() -> dict[str, Glyph]:
    return assign_glyphs(tuple(load_catalog().categories.values()))


def glyph_of(category: ObjectCategory) -> Glyph:
    """The glyph of a category of the package's catalog (any other category: ranked on its own)."""
    catalog = load_catalog()
    if category.name in catalog and catalog[category.name] == category:
        return _catalog_glyphs()[category.name]
    return assign_glyphs((category,))[category.name]
