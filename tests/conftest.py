"""Shared test helpers: the registry of ids, hand-built worlds, a fuzzing explorer and the state invariants.

Tests that take an ``env_id``, ``task_key`` or ``spec`` argument are parameterised over the registry built from
``tasks/*.yaml`` (see :func:`pytest_generate_tests`), so a new task YAML gets its tests with no edits.
"""

from __future__ import annotations

import shutil
from collections import deque
from collections.abc import Iterable
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import minibehavior_abil  # noqa: F401  (registers every id)
from minibehavior_abil.env import actions, predicates
from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.world import DIR_TO_VEC, NUM_LEVELS, Obj, World
from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.task import all_specs, task_keys

CATALOG = load_catalog()
SPECS = all_specs()
ENV_IDS: list[str] = [spec.gym_id for spec in SPECS]
SPEC_BY_ID = {spec.gym_id: spec for spec in SPECS}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Parameterise ``env_id`` / ``spec`` / ``task_key`` arguments over the registry."""
    if "env_id" in metafunc.fixturenames:
        metafunc.parametrize("env_id", ENV_IDS)
    if "spec" in metafunc.fixturenames:
        metafunc.parametrize("spec", SPECS, ids=[s.gym_id for s in SPECS])
    if "task_key" in metafunc.fixturenames:
        metafunc.parametrize("task_key", task_keys())


@pytest.fixture(scope="module")
def one_torch_thread():
    """Run like a benchmark worker: one torch thread (restored afterwards); a module uses it with
    ``pytestmark = pytest.mark.usefixtures("one_torch_thread")``."""
    import torch  # here, so that the modules that do not train never import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


def make_env(env_id: str) -> HouseholdEnv:
    """The unwrapped environment of a registered id."""
    return gym.make(env_id).unwrapped  # type: ignore[return-value]


# ----------------------------------------------------------------------------------------------- data copies
LAMP_CATEGORY = (
    "  aardvark_lamp:\n    id: {id}\n    abilities: [toggled_on]\n    actions: [pickup, drop, toggle]\n"
)
"""A catalog entry of a new category (fill in ``id``); its name sorts before every existing category."""
LAMP_TASK = (
    "key: lighting_a_lamp\nversion: 0\ndescription: switch the lamp on\nroom: {size: 6}\nmax_steps: 40\n"
    "objects: {aardvark_lamp: 1}\ninit: [(onfloor aardvark_lamp_0)]\ngoal: (toggled_on aardvark_lamp_0)\n"
)
"""``tasks/lighting_a_lamp.yaml``: a task that uses the new category."""


@pytest.fixture
def data_copy(tmp_path: Path) -> Path:
    """A copy of ``tasks/`` and ``knowledge/`` under ``tmp_path / "data"``: set ``ABIL_BENCH_ROOT`` to it."""
    shutil.copytree(tasks_dir(), tmp_path / "data" / "tasks")
    shutil.copytree(knowledge_dir(), tmp_path / "data" / "knowledge")
    return tmp_path / "data"


def add_lamp_task(root: Path) -> None:
    """Add the category ``aardvark_lamp`` (the next free id) and the task ``lighting_a_lamp`` to a data copy."""
    catalog = root / "tasks" / "_objects.yaml"
    new_id = max(c.index for c in CATALOG.categories.values()) + 1
    entry = LAMP_CATEGORY.format(id=new_id)
    catalog.write_text(catalog.read_text().replace("categories:\n", "categories:\n" + entry, 1))
    (root / "tasks" / "lighting_a_lamp.yaml").write_text(LAMP_TASK)


# ----------------------------------------------------------------------------------------------- hand-built worlds
def make_world(*categories: str, size: int | tuple[int, int] = 8) -> World:
    """A walled single room with one instance per argument, named ``<category>_<i>`` in argument order.

    Nothing is placed; use :func:`place`, :func:`face` and :func:`carry`.
    """
    width, height = (size, size) if isinstance(size, int) else size
    counts: dict[str, int] = {}
    objects = []
    for category in categories:
        i = counts.get(category, 0)
        counts[category] = i + 1
        objects.append(Obj(f"{category}_{i}", CATALOG[category], len(objects)))
    world = World(width, height, max(width, height), objects)
    for x in range(width):
        for y in range(height):
            world.wall[x][y] = x in (0, width - 1) or y in (0, height - 1)
    world.agent_pos, world.agent_dir = (1, 1), 0
    return world


def place(world: World, name: str, x: int, y: int, level: int = 0) -> Obj:
    """Put furniture (top-left at ``(x, y)``) or an item (slot ``level``) into the world."""
    obj = world.by_name[name]
    if obj.furniture:
        world.put_furniture(obj, x, y)
    else:
        world.put_item(obj, x, y, level)
    return obj


def face(world: World, x: int, y: int, direction: int = 0) -> None:
    """Stand the agent next to ``(x, y)`` looking at it in ``direction`` (0 right, 1 down, 2 left, 3 up)."""
    dx, dy = DIR_TO_VEC[direction]
    world.agent_pos, world.agent_dir = (x - dx, y - dy), direction
    assert world.is_walkable(*world.agent_pos), f"the agent cannot stand at {world.agent_pos}"
    assert world.front_pos() == (x, y)


def carry(world: World, name: str) -> Obj:
    """Put an unplaced item into the agent's hand."""
    obj = world.by_name[name]
    assert obj.pos is None and not obj.furniture
    world.carrying = obj
    return obj


def act(world: World, action: Action | int, seed: int = 0) -> bool:
    """Apply one primitive action with a fresh seeded generator; True if it succeeded."""
    return actions.apply(world, int(action), np.random.default_rng(seed))


def holds(world: World, *fact: str) -> bool:
    """Whether the ground fact ``(predicate, *args)`` is true in ``world``."""
    return predicates.holds(world, fact)


def layout(world: World) -> tuple:
    """A hashable summary of where everything is (objects, agent, doors)."""
    objects = tuple((o.name, o.pos, o.level) for o in world.objects)
    doors = tuple((x, y) for x in range(world.width) for y in range(world.height) if world.door[x][y])
    return objects, world.agent_pos, world.agent_dir, doors


def grid_copy(grid: Iterable[Iterable[bool]]) -> list[list[bool]]:
    """A plain copy of a wall/door grid."""
    return [list(column) for column in grid]


# ----------------------------------------------------------------------------------------------- fuzzing
OBJECT_ACTIONS = [a for a in Action if a not in (Action.left, Action.right, Action.forward)]


def path_to_face(world: World, targets: set[tuple[int, int]]) -> list[int]:
    """Shortest left/right/forward sequence after which the agent faces one of ``targets`` ([] if none)."""
    start = (world.agent_pos, world.agent_dir)
    parents: dict = {start: None}
    queue = deque([start])
    while queue:
        state = queue.popleft()
        (x, y), d = state
        dx, dy = DIR_TO_VEC[d]
        if (x + dx, y + dy) in targets:
            plan = []
            while parents[state] is not None:
                state, action = parents[state]
                plan.append(action)
            return plan[::-1]
        moves = [(((x, y), (d - 1) % 4), Action.left), (((x, y), (d + 1) % 4), Action.right)]
        if world.in_bounds(x + dx, y + dy) and world.is_walkable(x + dx, y + dy):
            moves.append((((x + dx, y + dy), d), Action.forward))
        for nxt, action in moves:
            if nxt not in parents:
                parents[nxt] = (state, action)
                queue.append(nxt)
    return []


class Explorer:
    """Walk to a random object, try a few random actions on it, repeat; sometimes act uniformly at random."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.plan: list[int] = []
        self.tries = 0

    def act(self, world: World) -> int:
        rng = self.rng
        if rng.random() < 0.15:
            self.plan = []
            return int(rng.integers(len(Action)))
        if self.tries > 0:
            self.tries -= 1
            return int(rng.choice(OBJECT_ACTIONS))
        if not self.plan:
            placed = [o for o in world.objects if o.pos is not None]
            if not placed:
                return int(rng.integers(len(Action)))
            target = placed[int(rng.integers(len(placed)))]
            self.plan = path_to_face(world, set(target.cells))
            if not self.plan:  # already facing it, or unreachable from here
                self.tries = int(rng.integers(1, 6))
                return int(rng.choice(OBJECT_ACTIONS))
        action = self.plan.pop(0)
        if not self.plan:
            self.tries = int(rng.integers(1, 6))
        return action


# ----------------------------------------------------------------------------------------------- invariants
def assert_invariants(world: World, walls: list[list[bool]], doors: list[list[bool]]) -> None:
    """Every structural invariant of the simulator state (raises AssertionError naming the broken one)."""
    assert [list(c) for c in world.wall] == walls, "walls changed"
    assert [list(c) for c in world.door] == doors, "doors changed"
    assert world.by_name == {o.name: o for o in world.objects}
    _assert_agent(world)
    carried = _assert_carried(world)
    _assert_furniture(world)
    placed_items = _assert_items(world)
    assert placed_items + len(carried) == sum(not o.furniture for o in world.objects), "an item was lost"


def _assert_agent(world: World) -> None:
    """The agent stands on a walkable cell inside the grid, facing one of the four directions."""
    ax, ay = world.agent_pos
    assert world.in_bounds(ax, ay) and world.agent_dir in (0, 1, 2, 3)
    assert world.is_walkable(ax, ay), f"agent on a non-walkable cell {world.agent_pos}"


def _assert_carried(world: World) -> list:
    """At most one object is off the grid, and it is the carried item; returns the objects off the grid."""
    carried = [o for o in world.objects if o.pos is None]
    assert len(carried) <= 1, f"more than one object off the grid: {carried}"
    if world.carrying is None:
        assert not carried, f"{carried} off the grid but not carried"
    else:
        assert carried == [world.carrying] and world.carrying in world.objects
        assert not world.carrying.furniture and world.carrying.level == -1 and world.carrying.cells == ()
    return carried


def _assert_furniture(world: World) -> None:
    """Every object has its category's ability states; furniture covers exactly its footprint, without
    overlap, and the furniture grid agrees both ways."""
    furniture_cells = 0
    for obj in world.objects:
        assert set(obj.states) == set(obj.category.abilities), f"{obj.name} states {obj.states}"
        assert all(isinstance(v, bool) for v in obj.states.values())
        if not obj.furniture:
            continue
        assert obj.pos is not None, f"furniture {obj.name} lost"
        fw, fh = obj.category.footprint
        x0, y0 = obj.pos
        expected = {(x0 + i, y0 + j) for i in range(fw) for j in range(fh)}
        assert set(obj.cells) == expected and len(obj.cells) == fw * fh, f"{obj.name} cells {obj.cells}"
        for cx, cy in obj.cells:
            assert world.in_bounds(cx, cy) and not world.wall[cx][cy], f"{obj.name} on a wall at {(cx, cy)}"
            assert world.furn[cx][cy] is obj, f"{obj.name} missing from furniture grid at {(cx, cy)}"
        furniture_cells += fw * fh
    assert sum(p is not None for column in world.furn for p in column) == furniture_cells, "furniture overlap"


def _assert_items(world: World) -> int:
    """Each placed item is in exactly one supported slot and the item grid agrees both ways; returns their
    number."""
    placed_items = 0
    for obj in world.objects:
        if obj.furniture or obj.pos is None:
            continue
        placed_items += 1
        x, y = obj.pos
        assert 0 <= obj.level < NUM_LEVELS and obj.cells == ((x, y),), f"{obj.name} at {obj.pos}@{obj.level}"
        assert world.items[x][y][obj.level] is obj, f"{obj.name} not in its slot"
        assert world.supported(x, y, obj.level), f"{obj.name} floats at {obj.pos}@{obj.level}"
        piece = world.furn[x][y]
        if piece is not None and obj.level in piece.category.levels:
            assert obj.level in piece.category.contain_levels, f"{obj.name} inside solid {piece.name}"
        assert not world.wall[x][y] and not world.door[x][y], f"{obj.name} in a wall or doorway {obj.pos}"
    slots = [
        (x, y, lvl) for x in range(world.width) for y in range(world.height) for lvl in range(NUM_LEVELS)
    ]
    filled = [(x, y, lvl) for x, y, lvl in slots if world.items[x][y][lvl] is not None]
    assert len(filled) == placed_items, "an item slot holds a stray or duplicated item"
    for x, y, lvl in filled:
        obj = world.items[x][y][lvl]
        assert obj.pos == (x, y) and obj.level == lvl and not obj.furniture
    return placed_items
