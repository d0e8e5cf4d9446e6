"""Random-action fuzz of every registered id: no exception, and the state invariants hold after every step.

Uniformly random actions rarely face an object, so the fuzzer mixes uniform actions with an explorer
(:class:`conftest.Explorer`) that walks to a random object and then tries random object actions on it.
"""

from __future__ import annotations

import zlib

import numpy as np
from conftest import Explorer, assert_invariants, grid_copy, make_env

from minibehavior_abil.env import actions, dynamics
from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.world import World

STEPS = 2500


def test_random_fuzz_keeps_invariants(env_id):
    env = make_env(env_id)
    rng = np.random.default_rng(zlib.crc32(env_id.encode()))
    explorer = Explorer(rng)
    done_per_action = np.zeros(len(Action), dtype=int)
    episodes, steps = 0, 0
    while steps < STEPS:
        # alternate seeded resets and resets that continue the env's own generator
        env.reset(seed=int(rng.integers(2**31)) if episodes % 2 == 0 else None)
        episodes += 1
        explorer.plan, explorer.tries = [], 0
        walls, doors = grid_copy(env.world.wall), grid_copy(env.world.door)
        assert_invariants(env.world, walls, doors)
        for _ in range(env.max_steps):
            action = explorer.act(env.world)
            _, _, terminated, truncated, info = env.step(action)
            steps += 1
            if not info["action_done"]:
                explorer.plan = []
            done_per_action[action] += info["action_done"]
            assert_invariants(env.world, walls, doors)
            if terminated or truncated:
                break
    assert episodes >= 3
    pickups = sum(done_per_action[a] for a in (Action.pickup_0, Action.pickup_1, Action.pickup_2))
    assert done_per_action[Action.forward] > 0 and pickups > 0, done_per_action


def _snapshot(world: World) -> tuple:
    objects = tuple((o.name, o.pos, o.level, o.cells, tuple(sorted(o.states.items()))) for o in world.objects)
    carried = world.carrying.name if world.carrying is not None else None
    return objects, world.agent_pos, world.agent_dir, carried


def test_world_copy_is_equal_and_independent(env_id):
    """``World.copy`` (the expert plans on copies) equals the original and never shares mutable state."""
    env = make_env(env_id)
    rng = np.random.default_rng(zlib.crc32(env_id.encode()) + 7)
    explorer = Explorer(rng)
    env.reset(seed=11)
    walls, doors = grid_copy(env.world.wall), grid_copy(env.world.door)
    for step in range(400):
        if step % 5 == 0:
            world = env.world
            before = _snapshot(world)
            twin = world.copy()
            assert _snapshot(twin) == before
            assert_invariants(twin, walls, doors)
            for action in rng.permutation(len(Action))[:6]:
                actions.apply(twin, int(action), np.random.default_rng(step))
                dynamics.update(twin, dynamics.build_index(twin))
                assert_invariants(twin, walls, doors)
            assert _snapshot(world) == before, "mutating a copy changed the original"
        _, _, terminated, truncated, _ = env.step(explorer.act(env.world))
        if terminated or truncated:
            env.reset()
            walls, doors = grid_copy(env.world.wall), grid_copy(env.world.door)
