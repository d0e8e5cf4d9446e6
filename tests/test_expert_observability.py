"""The expert's choices do not depend on what the agent cannot see.

The expert reads the true world, but where it walks must not depend on where an item lies inside a closed
container: no learner can see that, so demonstrations that depend on it teach nothing but noise (before the
fix, making_tea's expert opened the refrigerator from the cell of the lemon inside it, walking past cells from
which the refrigerator was in reach). Checked on every task and variant: move each hidden item to another
empty cell of its container, and the expert must act the same until the item can be seen.
"""

from __future__ import annotations

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.world import DIR_TO_VEC, World
from minibehavior_abil.experts.expert import KnowledgeExpert
from minibehavior_abil.spec.task import TaskSpec

SEEDS = range(6)


def _faceable(world: World, piece, cell: tuple[int, int]) -> bool:
    """Whether the agent could face ``cell`` of ``piece`` from an empty cell beside it."""
    x, y = cell
    beside = ((x + dx, y + dy) for dx, dy in DIR_TO_VEC)
    return any(c not in piece.cells and world.in_bounds(*c) and world.is_empty(*c) for c in beside)


def _free_cell(world: World, obj) -> tuple[int, int] | None:
    """An empty cell of the closed container hiding ``obj`` that the agent could face (the sampler's layouts
    keep every item reachable), or None."""
    piece = world.furniture_at(*obj.pos)
    for cell in piece.cells:
        empty = all(world.item_at(*cell, lv) is None for lv in piece.category.contain_levels)
        if empty and _faceable(world, piece, cell):
            return cell
    return None


def _movable_hidden_items(world: World) -> list[str]:
    """The items hidden in closed containers that have another faceable empty cell to go to."""
    return [o.name for o in world.objects if world.closed_container(o) and _free_cell(world, o) is not None]


def _move(world: World, name: str) -> None:
    obj = world.by_name[name]
    cell, piece = _free_cell(world, obj), world.furniture_at(*obj.pos)
    world.remove_item(obj)
    world.put_item(obj, *cell, min(piece.category.contain_levels))


def _actions_while_hidden(env: HouseholdEnv, seed: int, spec: TaskSpec, name: str, moved: bool) -> list[int]:
    """The expert's actions from reset until item ``name`` is no longer hidden (or the episode ends)."""
    env.reset(seed=seed)
    world = env.world
    if moved:
        _move(world, name)
    item = world.by_name[name]
    expert = KnowledgeExpert.for_spec(spec)
    expert.reset()
    actions, done = [], False
    while not done and world.closed_container(item):
        action = expert.act(world)
        actions.append(action)
        _, _, terminated, truncated, _ = env.step(action)
        world, done = env.world, terminated or truncated
    return actions


def test_the_expert_does_not_act_on_where_hidden_items_lie(spec: TaskSpec) -> None:
    env = HouseholdEnv(spec)
    for seed in SEEDS:
        env.reset(seed=seed)
        for name in _movable_hidden_items(env.world):
            original = _actions_while_hidden(env, seed, spec, name, moved=False)
            moved = _actions_while_hidden(env, seed, spec, name, moved=True)
            assert moved == original, f"seed {seed}: moving {name} inside its container changed the plan"
