"""The category vocabulary of BabyAI observation rows, and the colour factor of every category.

The adapter (:mod:`minibehavior_abil.env.babyai.adapter`) writes ``category`` as an index into
:data:`CATEGORIES` (1-based; 0 stays free): one category per (colour, kind) pair, as the paper embeds the
(type, colour) encoding, then the mission's words, then the kind-only descriptions (``any_key``). A category is
one embedding for the learners, with no shared colour; :func:`colour_factor` and :func:`kind_factor` give the
colour and the kind of each index, so that ABIL's perception can read "these two rows have the same colour"
(a key and the description of the door it opens) or "the same kind" (an object and ``any_<kind>``). Nothing
here imports gymnasium or minigrid.
"""

from __future__ import annotations

from types import MappingProxyType

from minibehavior_abil.spec.babyai_schema import COLORS, KINDS, VERBS

THING_KINDS = (*KINDS, "door")
WORDS = (*VERBS, *THING_KINDS, *COLORS)
CATEGORIES: tuple[str, ...] = (
    *(f"{color}_{kind}" for kind in THING_KINDS for color in COLORS),
    *(f"word_{word}" for word in WORDS),
    *(f"any_{kind}" for kind in THING_KINDS),
)
"""Category names in index order (index = position + 1)."""
CATEGORY_INDEX = MappingProxyType({name: i + 1 for i, name in enumerate(CATEGORIES)})
"""Category name -> the index the adapter writes."""


def kind_factor() -> tuple[int, ...]:
    """Per category index, its kind as ``1 + THING_KINDS.index`` (0: none): a kind-only description
    (``any_key``) shares the kind with every object of that kind; words have none.

    >>> table = kind_factor()
    >>> table[CATEGORY_INDEX["red_key"]] == table[CATEGORY_INDEX["any_key"]] != table[CATEGORY_INDEX["red_ball"]]
    True
    >>> table[0], table[CATEGORY_INDEX["word_key"]]
    (0, 0)
    """
    kind = {f"{c}_{k}": 1 + i for i, k in enumerate(THING_KINDS) for c in COLORS}
    kind |= {f"any_{k}": 1 + i for i, k in enumerate(THING_KINDS)}
    return (0, *(kind.get(name, 0) for name in CATEGORIES))


def colour_factor() -> tuple[int, ...]:
    """Per category index (0 = free, then :data:`CATEGORIES`), its colour as ``1 + COLORS.index`` (0: none).

    Words and kind-only descriptions have no colour, so they share it with nothing.

    >>> table = colour_factor()
    >>> table[CATEGORY_INDEX["red_key"]] == table[CATEGORY_INDEX["red_door"]] != table[CATEGORY_INDEX["blue_door"]]
    True
    >>> table[0], table[CATEGORY_INDEX["word_open"]], table[CATEGORY_INDEX["any_key"]]
    (0, 0, 0)
    """
    colour = {f"{c}_{kind}": 1 + i for i, c in enumerate(COLORS) for kind in THING_KINDS}
    return (0, *(colour.get(name, 0) for name in CATEGORIES))
