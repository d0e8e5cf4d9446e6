"""Random-action fuzz of every registered id: no exception, and the state invariants hold after every step.

Uniformly random actions rarely face an object, so the fuzzer mixes uniform actions with an explorer that walks
to a random object (shortest path over (cell, direction)) and then tries random object actions on it. Every
primitive action is still drawn at random; only the choice of where to be is guided.
"""

from __future__ import annotations

import zlib
from collections import deque

import numpy as np
from conftest import assert_invariants, grid_copy, make_env

from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.world import DIR_TO_VEC, World

STEPS = 2500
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
