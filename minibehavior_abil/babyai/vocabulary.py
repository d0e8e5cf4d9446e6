"""The vocabulary of BabyAI: colours, kinds and verbs, the categories of observation rows, and the symbolic view.

**Categories.** The adapter (:mod:`minibehavior_abil.babyai.adapter`) writes ``category`` as an index into
:data:`CATEGORIES` (1-based; 0 stays free): one category per (colour, kind) pair, as the paper embeds the
(type, colour) encoding, then the mission's words, then the kind-only descriptions (``any_key``). A category is
one embedding for the learners, with no shared colour; :func:`colour_factor` and :func:`kind_factor` give the
colour and the kind of each index, so that ABIL's perception can read "these two rows have the same colour"
(a key and the description of the door it opens) or "the same kind" (an object and ``any_<kind>``).

**Row slots.** A BabyAI level has no fixed objects: row ``i`` holds whatever the layout drew there. The knowledge bases
(``knowledge/babyai/``) therefore range over **row slots**: ``o0, o1, ...`` for the world-object rows (in the
adapter's order: interior objects, pair keys, doors, pair doors) and ``m0`` (``m1``) for the mission's
description rows. A slot's category is what the task file fixes about the row: its kind (``key``, ``ball``,
``box``, ``door``), ``thing`` (an interior object of any kind) or, in a mixture whose parts disagree, ``any``;
description rows are ``mission``. The goal is the mission's verb as a formula over those slots (:data:`GOALS`);
the initial states follow from the layout (what the agent holds; doors start closed; nothing is reached yet),
and the mission-relative atoms (``matches``, ``fits``) and ``nextto`` are left free, for the knowledge base's
``init`` conditions to narrow. Nothing here imports gymnasium or minigrid.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from types import MappingProxyType
from typing import Any

from minibehavior_abil.spec import logic

COLORS = ("red", "green", "blue", "purple", "yellow", "grey")
"""minigrid's six colours, in minigrid's colour-index order."""
KINDS = ("key", "ball", "box")
"""Interior object kinds (doors sit on the wall)."""
VERBS = ("goto", "pickup", "open", "put")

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


Fact = tuple[str, ...]
MAX_FREE = 12
INTERIOR = ("thing", "key", "ball", "box")
CATEGORY_TYPES = {
    "thing": "item",
    "key": "item",
    "ball": "item",
    "box": "item",
    "door": "door",
    "any": "object",
    "mission": "token",
}
"""Slot category -> argument type of the BabyAI knowledge domain."""
PREDICATE_ARITY = {
    "handsfree": 0,
    "inhand": 1,
    "open": 1,
    "nextto": 2,
    "matches": 2,
    "reached": 2,
    "fits": 2,
}
"""The BabyAI vocabulary (the adapter's privileged facts that knowledge bases may track)."""
FIXED_FALSE = ("inhand", "open", "reached")
"""Predicates false at reset unless the layout says otherwise (a held key is ``inhand``)."""
GOALS = {
    "goto": "(or {each_object: (reached {o} m0)})",
    "pickup": "(or {each_object: (and (inhand {o}) (matches {o} m0))})",
    "open": "(or {each_door: (and (open {o}) (matches {o} m0))})",
    "put": "(or {each_move_fixed: (nextto {a} {b})})",
}
"""The mission's success per verb over the slots (the verifiers' semantics; put: any pair, either moved)."""


def _plain_slots(spec: Any) -> list[str]:
    """Categories of the world-object rows of a spec without a mixture."""
    out = [
        group.kind if group.kind != "any" else "thing" for group in spec.objects for _ in range(group.count)
    ]
    pairs = spec.pairs
    if pairs is not None:
        out += ["key"] * (pairs.count if pairs.keys == "inside" else 1)
    out += ["door"] * spec.doors.count
    out += ["door"] * (pairs.count if pairs is not None else 0)
    return out


def _merge(categories: set[str]) -> str:
    if len(categories) == 1:
        return next(iter(categories))
    return "thing" if categories <= set(INTERIOR) else "any"


def slot_categories(spec: Any) -> list[str]:
    """The category of every world-object row (a mixture: merged over the parts that have the row)."""
    if not spec.parts:
        return _plain_slots(spec)
    per_part = [_plain_slots(part) for part in spec.parts]
    size = max(len(slots) for slots in per_part)
    return [_merge({slots[i] for slots in per_part if i < len(slots)}) for i in range(size)]


def num_descriptions(spec: Any) -> int:
    """Description rows of the mission: two for put (the kind to move, the kind to reach), else one."""
    if spec.parts:
        return max(num_descriptions(part) for part in spec.parts)
    return 2 if spec.mission.verb == "put" else 1


def instances(spec: Any) -> list[tuple[str, str]]:
    """``(slot name, category)`` in observation-row order: ``o0 ...`` then ``m0 ...``."""
    rows = [(f"o{i}", cat) for i, cat in enumerate(slot_categories(spec))]
    return rows + [(f"m{j}", "mission") for j in range(num_descriptions(spec))]


def objects_by_category(spec: Any) -> dict[str, list[str]]:
    """Category -> slot names."""
    out: dict[str, list[str]] = {}
    for name, cat in instances(spec):
        out.setdefault(cat, []).append(name)
    return out


def _goal_text(spec: Any) -> str:
    slots = _plain_slots(spec)
    objects = [f"o{i}" for i, cat in enumerate(slots) if cat != "door"]
    doors = [f"o{i}" for i, cat in enumerate(slots) if cat == "door"]
    mission = spec.mission
    template = GOALS[mission.verb]
    head, body = template[1:-1].split(" ", 1)
    kind, pattern = body[1:-1].split(": ", 1)
    if kind == "each_move_fixed":
        moving = [f"o{i}" for i, cat in enumerate(slots) if cat == mission.move]
        fixed = [f"o{i}" for i, cat in enumerate(slots) if cat == mission.fixed]
        parts = [pattern.format(a=a, b=b) for a in moving for b in fixed]
    else:
        parts = [pattern.format(o=o) for o in (doors if kind == "each_door" else objects)]
    return f"({head} {' '.join(parts)})"


def goal_text(spec: Any) -> str:
    """The grounded goal as text (a mixture: any part's goal)."""
    if spec.parts:
        return f"(or {' '.join(goal_text(part) for part in spec.parts)})"
    return _goal_text(spec)


def grounded_goal(spec: Any) -> logic.Expr:
    """The mission's success as a ground formula over the slots."""
    return logic.parse(goal_text(spec))


def _plain_initial(spec: Any, atoms: Sequence[Fact]) -> list[frozenset[Fact]]:
    held = spec.pairs is not None and spec.pairs.keys == "held_goal"
    held_row = f"o{spec.num_objects}" if held else None
    rows = {f"o{i}" for i in range(len(_plain_slots(spec)))} | {
        f"m{j}" for j in range(num_descriptions(spec))
    }
    fixed: set[Fact] = set()
    free: dict[Fact, list[Fact]] = {}
    for fact in atoms:
        if any(arg not in rows for arg in fact[1:]):
            continue  # a padding row of a mixture's smaller part: never in any fact
        if fact[0] == "handsfree":
            fixed |= set() if held else {fact}
        elif fact[0] == "inhand":
            fixed |= {fact} if fact[1] == held_row else set()
        elif fact[0] not in FIXED_FALSE:
            key = (fact[0], *sorted(fact[1:])) if fact[0] == "nextto" else fact
            free.setdefault(key, []).append(fact)
    if len(free) > MAX_FREE:
        raise ValueError(f"{len(free)} tracked atoms have a random truth at reset (at most {MAX_FREE})")
    out = []
    for choice in itertools.product((False, True), repeat=len(free)):
        state = set(fixed)
        for on, members in zip(choice, free.values(), strict=True):
            state |= set(members) if on else set()
        out.append(frozenset(state))
    return out


def initial_states(spec: Any, atoms: Sequence[Fact]) -> list[frozenset[Fact]]:
    """Every symbolic state the variant can start in (a mixture: those of each part), in a fixed order."""
    parts = spec.parts or (spec,)
    states = [state for part in parts for state in _plain_initial(part, atoms)]
    return list(dict.fromkeys(states))
