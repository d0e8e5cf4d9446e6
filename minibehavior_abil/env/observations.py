"""Object-centric, fully observed observations (one row per object) and their gymnasium space.

Besides the object rows, the observation gives the agent's pose, what it carries, which of the four cells around
it it could step into (walls are not objects) and where the doorways between rooms are.
What the agent cannot see is not in the observation: an item inside a closed container has ``mask`` 0 and
all-zero features apart from its category (its identity is known from the task, its whereabouts are not).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from minibehavior_abil.env.world import DIR_TO_VEC, World
from minibehavior_abil.spec.catalog import MAX_CATEGORY_ID
from minibehavior_abil.spec.vocabulary import ABILITIES

OBJECT_FEATURES: tuple[str, ...] = ("category", "x", "y", "level", "width", "height", "carried", *ABILITIES)
COLUMN = {name: i for i, name in enumerate(OBJECT_FEATURES)}
NUM_FEATURES = len(OBJECT_FEATURES)


def observation_space(
    num_objects: int, width: int, height: int, max_category_id: int = MAX_CATEGORY_ID, num_doors: int = 0
) -> spaces.Dict:
    """The ``Dict`` space of :func:`observe` for a task with ``num_objects`` rows and ``num_doors`` doorways.

    The ``category`` column holds the catalog's append-only ids, bounded by the fixed ``MAX_CATEGORY_ID`` rather
    than by the catalog's size, so adding a category changes no task's space.
    """
    high = np.full((num_objects, NUM_FEATURES), 1, dtype=np.int16)
    high[:, COLUMN["category"]] = max_category_id
    high[:, COLUMN["x"]] = width - 1
    high[:, COLUMN["y"]] = height - 1
    high[:, COLUMN["level"]] = 2
    high[:, COLUMN["width"]] = 5
    high[:, COLUMN["height"]] = 5
    low = np.zeros_like(high)
    low[:, [COLUMN["x"], COLUMN["y"], COLUMN["level"]]] = -1
    return row_observation_space(low, high, width, height, num_doors)


def row_observation_space(
    low: np.ndarray, high: np.ndarray, width: int, height: int, num_doors: int = 0
) -> spaces.Dict:
    """The object-row ``Dict`` space every suite's observation shares, given the bounds of its ``objects`` rows.

    Suites differ only in what their rows hold (``low`` and ``high``, shape (rows, features)); the agent pose,
    carried row, surroundings and doorways keys are the same for all, so the learners read every suite alike.
    """
    rows = high.shape[0]
    return spaces.Dict(
        {
            "objects": spaces.Box(low=low, high=high, dtype=np.int16),
            "mask": spaces.Box(0, 1, shape=(rows,), dtype=np.int8),
            "agent": spaces.Box(
                low=np.zeros(3, dtype=np.int16),
                high=np.array([width - 1, height - 1, 3], dtype=np.int16),
                dtype=np.int16,
            ),
            "carrying": spaces.Box(-1, rows - 1, shape=(1,), dtype=np.int16),
            "surroundings": spaces.Box(0, 1, shape=(4,), dtype=np.int8),
            "doors": spaces.Box(-1, max(width, height) - 1, shape=(max(1, num_doors), 2), dtype=np.int16),
        }
    )


def surroundings(world: World) -> np.ndarray:
    """Whether the agent could step into the cell in front, to its right, behind and to its left (int8 (4,))."""
    x, y = world.agent_pos
    out = np.zeros(4, dtype=np.int8)
    for i in range(4):
        dx, dy = DIR_TO_VEC[(world.agent_dir + i) % 4]
        out[i] = world.in_bounds(x + dx, y + dy) and world.is_walkable(x + dx, y + dy)
    return out


def doors(world: World) -> np.ndarray:
    """Doorway cells (int16 (max(1, D), 2)); a task with one room has a single row of -1."""
    return np.array(world.door_list or [(-1, -1)], dtype=np.int16).reshape(-1, 2)


def observe(world: World) -> dict[str, np.ndarray]:
    """The observation dict of the current state (fresh arrays)."""
    rows = []
    mask = []
    for obj in world.objects:
        category = obj.category
        if obj.pos is None:
            row = [category.index, -1, -1, -1, 1, 1, 1]
            visible = True
        elif world.closed_container(obj):
            rows.append([category.index] + [0] * (NUM_FEATURES - 1))
            mask.append(0)
            continue
        else:
            level = -1 if obj.furniture else obj.level
            row = [category.index, obj.pos[0], obj.pos[1], level, *category.footprint, 0]
            visible = True
        states = obj.states
        row.extend([1 if states.get(name) else 0 for name in ABILITIES])
        rows.append(row)
        mask.append(1 if visible else 0)
    carrying = -1 if world.carrying is None else world.carrying.index
    return {
        "surroundings": surroundings(world),
        "doors": doors(world),
        "objects": np.array(rows, dtype=np.int16),
        "mask": np.array(mask, dtype=np.int8),
        "agent": np.array((world.agent_pos[0], world.agent_pos[1], world.agent_dir), dtype=np.int16),
        "carrying": np.array((carrying,), dtype=np.int16),
    }
