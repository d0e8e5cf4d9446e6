"""The canonical names shared by the catalog, tasks, knowledge bases, the engine and the learners.

The engine implements exactly these names; ``tests/test_vocabulary.py`` checks both directions.
"""

from __future__ import annotations

from typing import Literal, get_args

#: Ability states, in observation column order.
Ability = Literal[
    "dusty",
    "stained",
    "soaked",
    "open",
    "toggled_on",
    "sliced",
    "cooked",
    "frozen",
]
ABILITIES: tuple[str, ...] = get_args(Ability)

#: What a category allows the agent to do with it.
ObjectAction = Literal["pickup", "drop", "drop_in", "toggle", "open", "close", "slice", "cook"]
OBJECT_ACTIONS: tuple[str, ...] = get_args(ObjectAction)

#: Roles that drive the generic dynamics (see docs/architecture.md, section 2.1).
Role = Literal[
    "cleaner",
    "scrubber",
    "water_source",
    "slicer",
    "heat_source",
    "cold_source",
    "cookware",
]
ROLES: tuple[str, ...] = get_args(Role)

#: Predicate name -> arity. Ability states are unary predicates too.
PREDICATE_ARITY: dict[str, int] = {
    **{name: 1 for name in ABILITIES},
    "inhand": 1,
    "inreach": 1,
    "onfloor": 1,
    "handsfree": 0,
    "ontop": 2,
    "inside": 2,
    "under": 2,
    "nextto": 2,
    "atsamelocation": 2,
}

#: Predicates an initial-state atom may use (``inroom`` is sampler-only: ``(inroom x room_index)``).
INIT_PREDICATES: tuple[str, ...] = ("onfloor", "ontop", "inside", "under", "inroom", *ABILITIES)

#: Level names, bottom to top.
Level = Literal[0, 1, 2]
LEVELS: tuple[int, ...] = get_args(Level)

#: The primitive actions by index (``minibehavior_abil.env.actions.Action``; a test checks they agree).
ACTION_NAMES: tuple[str, ...] = (
    "left",
    "right",
    "forward",
    "toggle",
    "open",
    "close",
    "slice",
    "cook",
    "drop_in",
    "pickup_0",
    "pickup_1",
    "pickup_2",
    "drop_0",
    "drop_1",
    "drop_2",
)
#: Action name -> index.
ACTION_INDEX: dict[str, int] = {name: i for i, name in enumerate(ACTION_NAMES)}
#: The navigation actions: every operator of a domain must list them (an operator may always navigate).
NAVIGATION: tuple[str, ...] = ("left", "right", "forward")
