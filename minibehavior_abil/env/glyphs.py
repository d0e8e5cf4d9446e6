"""Which glyph each category is drawn with, so that no two categories look alike.

A category's look is its catalog colour (a name of the catalog's ``colors:`` table, with its RGB) plus a glyph
from :data:`~minibehavior_abil.env.drawing.SHAPES`.
Within one colour (items and furniture counted separately), categories take the glyphs in the order of their
append-only ids, so a new category gets the next free glyph of its colour and no existing category changes
its look. A colour shared by more categories than there are glyphs repeats the glyphs with a light outline
(``outlined``), which still tells them apart.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache

from minibehavior_abil.env.drawing import RGB, SHAPES
from minibehavior_abil.spec.catalog import ObjectCategory, load_catalog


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
        out[category.name] = Glyph(category.color, tuple(colors[category.color]), shape, rank >= len(SHAPES))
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
