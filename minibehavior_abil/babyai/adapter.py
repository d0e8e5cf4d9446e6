"""The BabyAI suite's observation adapter: a minigrid level -> the object-row observation the learners read.

The learners read the Mini-BEHAVIOR observation format (architecture.md section 3.2): ``objects`` rows of 15
int columns, ``mask``, ``agent``, ``carrying``, ``surroundings``, ``doors``. This module fills it from a
:class:`~minibehavior_abil.babyai.level.DataLevel`, so no learner has per-suite code:

* one row per world object (interior objects, keys, doors; walls are not objects, ``surroundings`` shows them),
  then the **mission** as token rows (the paper feeds its goal predicates' names as tokens): one row per
  object the mission describes (the description ``red key`` has the category of a red key, ``key`` alone is
  ``any_key``; put describes the kind to move and the kind to reach), then the verb (``word_pickup``); token
  rows are at position -1 (not in the grid). The knowledge bases name the description rows ``m0``, ``m1``;
* ``category`` indexes :data:`CATEGORIES` (1-based; 0 stays free, "some other object" for ABIL's focus;
  defined in :mod:`~minibehavior_abil.babyai.vocabulary` with each category's colour): one category per
  (colour, kind) pair, as the paper embeds the (type, colour) encoding, then the words, then the kind-only
  descriptions;
* the 8 state columns keep their Mini-BEHAVIOR positions; BabyAI uses two of them: ``open`` (a door is open)
  and the first state column, named ``locked`` here (:data:`OBJECT_FEATURES`); the others are always 0;
* ``level`` is 0 for a placed object (one level per cell) and -1 for a carried one or a token row.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from minigrid.core.world_object import Door, WorldObj

from minibehavior_abil.babyai.level import DataLevel
from minibehavior_abil.babyai.task import BabyTaskSpec
from minibehavior_abil.babyai.vocabulary import CATEGORIES, CATEGORY_INDEX, num_descriptions
from minibehavior_abil.env.observations import row_observation_space
from minibehavior_abil.env.world import DIR_TO_VEC

OBJECT_FEATURES = (
    "category",
    "x",
    "y",
    "level",
    "width",
    "height",
    "carried",
    "locked",
    "unused_8",
    "unused_9",
    "open",
    "unused_11",
    "unused_12",
    "unused_13",
    "unused_14",
)
"""Column names of BabyAI rows; ``open`` is at the Mini-BEHAVIOR ``open`` column (10)."""
LOCKED, OPEN = 7, 10
NUM_FEATURES = len(OBJECT_FEATURES)


def descriptions(level: DataLevel) -> tuple[tuple[str, str | None], ...]:
    """What the mission describes, as ``(kind, colour or None)``: its object (open: a door of the colour);
    put: the kind to move, then the kind to reach."""
    mission = level.layout.mission
    if mission.verb == "put":
        assert mission.move is not None and mission.fixed is not None  # the schema requires both for put
        return ((mission.move, None), (mission.fixed, None))
    target = level.target
    assert target is not None  # every mission but put is drawn for one object
    return ((target.type, target.color if "color" in mission.describe else None),)


def description_category(kind: str, color: str | None) -> str:
    """The category of a description row: the described object's own category, or ``any_<kind>``."""
    return f"{color}_{kind}" if color else f"any_{kind}"


def mission_words(spec: BabyTaskSpec, level: DataLevel) -> tuple[str, ...]:
    """The mission's token rows by category: the descriptions, then the verb (``red_key word_pickup``)."""
    rows = [description_category(kind, color) for kind, color in descriptions(level)]
    return (*rows, f"word_{level.layout.mission.verb}")


def num_tokens(spec: BabyTaskSpec) -> int:
    """Mission rows of a task (fixed per task, so the observation shape is fixed; a mixture: the most)."""
    return num_descriptions(spec) + 1


def observation_space(spec: BabyTaskSpec) -> spaces.Dict:
    """The ``Dict`` space of :func:`observe` for ``spec``."""
    rows = spec.num_rows + num_tokens(spec)
    size = spec.room_size
    high = np.ones((rows, NUM_FEATURES), dtype=np.int16)
    high[:, 0] = len(CATEGORIES)
    high[:, 1:3] = size - 1
    low = np.zeros_like(high)
    low[:, 1:4] = -1
    return row_observation_space(low, high, size, size)


def cell_of(obj: WorldObj) -> tuple[int, int]:
    """The cell of a placed object (minigrid's ``cur_pos``, ``None`` only before the object is placed)."""
    if obj.cur_pos is None:
        raise ValueError(f"the {obj.color} {obj.type} is not placed")
    return int(obj.cur_pos[0]), int(obj.cur_pos[1])


def _thing_row(obj: WorldObj, carried: bool) -> list[int]:
    row = [0] * NUM_FEATURES
    row[0] = CATEGORY_INDEX[f"{obj.color}_{obj.type}"]
    row[4] = row[5] = 1
    if carried:
        row[1] = row[2] = row[3] = -1
        row[6] = 1
    else:
        row[1], row[2] = cell_of(obj)
    if isinstance(obj, Door):
        row[LOCKED], row[OPEN] = int(obj.is_locked), int(obj.is_open)
    return row


def passable(level: DataLevel, x: int, y: int) -> bool:
    """Whether forward may enter cell (x, y): inside the grid, empty or overlappable, and not a door."""
    if not (0 <= x < level.width and 0 <= y < level.height):
        return False
    cell = level.grid.get(x, y)
    return cell is None or (cell.can_overlap() and cell.type != "door")


def surroundings(level: DataLevel) -> np.ndarray:
    """Whether the agent could step into the cell in front, to its right, behind and to its left."""
    x, y = (int(v) for v in level.agent_pos)
    out = np.zeros(4, dtype=np.int8)
    for i in range(4):
        dx, dy = DIR_TO_VEC[(level.agent_dir + i) % 4]
        out[i] = passable(level, x + dx, y + dy)
    return out


def observe(spec: BabyTaskSpec, level: DataLevel) -> dict[str, np.ndarray]:
    """The observation dict of the level's current state (fresh arrays).

    A mixture's episodes may have fewer rows than its largest part: the missing rows are padding (all zeros,
    ``mask`` 0), after the object rows and before the mission rows.
    """
    rows = [_thing_row(obj, obj is level.carrying) for obj in level.things]
    rows += [[0] * NUM_FEATURES] * (spec.num_rows - len(rows))
    words = mission_words(spec, level)
    described = len(words) - 1
    mask = np.ones(spec.num_rows + num_tokens(spec), dtype=np.int8)
    mask[len(level.things) : spec.num_rows] = 0
    for i, word in enumerate(words):
        if i == described:  # the verb row comes after the (padded) description rows
            rows += [[0] * NUM_FEATURES] * (num_descriptions(spec) - described)
            mask[spec.num_rows + described : spec.num_rows + num_descriptions(spec)] = 0
        token = [0] * NUM_FEATURES
        token[0], token[4], token[5] = CATEGORY_INDEX[word], 1, 1
        token[1] = token[2] = token[3] = -1
        rows.append(token)
    carrying = next((i for i, obj in enumerate(level.things) if obj is level.carrying), -1)
    return {
        "surroundings": surroundings(level),
        "doors": np.full((1, 2), -1, dtype=np.int16),
        "objects": np.array(rows, dtype=np.int16).reshape(len(rows), NUM_FEATURES),
        "mask": mask,
        "agent": np.array((*(int(v) for v in level.agent_pos), level.agent_dir), dtype=np.int16),
        "carrying": np.array((carrying,), dtype=np.int16),
    }


def row_names(level: DataLevel) -> list[str]:
    """Stable names of the world-object rows (``o0``, ``o1``, ...), used in the privileged facts; the
    description rows are ``m0``, ``m1`` (:mod:`~minibehavior_abil.babyai.vocabulary`)."""
    return [f"o{i}" for i in range(len(level.things))]


def _mission_facts(
    name: str, obj: WorldObj, level: DataLevel, front: tuple[int, int]
) -> set[tuple[str, ...]]:
    """``(matches o m)``: o fits description m; ``(reached o m)``: and the agent faces it; ``(fits k m)``: k is
    a key of the colour of the door m describes (it opens that door)."""
    out: set[tuple[str, ...]] = set()
    for j, (kind, color) in enumerate(descriptions(level)):
        row = f"m{j}"
        if obj.type == kind and color in (None, obj.color):
            out.add(("matches", name, row))
            if obj is not level.carrying and cell_of(obj) == front:
                out.add(("reached", name, row))
        if kind == "door" and obj.type == "key" and obj.color == color:
            out.add(("fits", name, row))
    return out


def facts(spec: BabyTaskSpec, level: DataLevel) -> frozenset[tuple[str, ...]]:
    """The privileged true atoms: kind, colour, mission match, holding, facing, open, locked, next-to."""
    names = row_names(level)
    front_x, front_y = level.front_pos
    front = (int(front_x), int(front_y))
    out: set[tuple[str, ...]] = set()
    if level.carrying is None:
        out.add(("handsfree",))
    placed = []
    for name, obj in zip(names, level.things, strict=True):
        out |= {("kind", name, obj.type), ("color", name, obj.color)}
        out |= _mission_facts(name, obj, level, front)
        if obj is level.carrying:
            out.add(("inhand", name))
            continue
        pos = cell_of(obj)
        placed.append((name, pos))
        if pos == front:
            out.add(("facing", name))
        if isinstance(obj, Door):
            out |= {("open", name)} if obj.is_open else set()
            out |= {("locked", name)} if obj.is_locked else set()
    for a, pa in placed:
        out |= {("nextto", a, b) for b, pb in placed if abs(pa[0] - pb[0]) + abs(pa[1] - pb[1]) == 1}
    return frozenset(out)
