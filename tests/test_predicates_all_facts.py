"""``all_facts`` (and the env's ``info["facts"]``) against brute force over every predicate and argument tuple."""

from __future__ import annotations

import itertools
import zlib

import numpy as np
from conftest import Explorer, make_env, make_world, place

from minibehavior_abil.env import predicates
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY


def brute_force_facts(world) -> frozenset:
    names = [o.name for o in world.objects]
    facts = set()
    for pred, arity in PREDICATE_ARITY.items():
        for args in itertools.product(names, repeat=arity):
            if predicates.holds(world, (pred, *args)):
                facts.add((pred, *args))
    return frozenset(facts)


def _describe(world, got, want) -> str:
    return f"missing {sorted(want - got)}, extra {sorted(got - want)}, objects {world.objects}"


def test_all_facts_equals_brute_force_on_fuzzed_states(env_id):
    env = make_env(env_id)
    rng = np.random.default_rng(zlib.crc32(env_id.encode()) + 1)
    explorer = Explorer(rng)
    checked = 0
    for episode in range(3):
        _, info = env.reset(seed=100 + episode)
        explorer.plan, explorer.tries = [], 0
        for step in range(120):
            if step % 4 == 0:
                want = brute_force_facts(env.world)
                for got in (info["facts"], predicates.all_facts(env.world)):
                    assert got == want, _describe(env.world, got, want)
                checked += 1
            _, _, terminated, truncated, info = env.step(explorer.act(env.world))
            if terminated or truncated:
                break
    assert checked >= 10


def test_all_facts_equals_brute_force_on_hand_built_state():
    world = make_world("table", "cabinet", "sink", "printer", "notebook", "plate", "book", "rag", size=12)
    place(world, "table_0", 1, 1)
    place(world, "cabinet_0", 4, 1)
    place(world, "sink_0", 1, 4)
    place(world, "printer_0", 1, 2, 2)
    place(world, "notebook_0", 1, 2, 0)
    place(world, "plate_0", 4, 3, 0)
    place(world, "book_0", 3, 4, 0)
    place(world, "rag_0", 2, 4, 0)
    world.by_name["sink_0"].states["toggled_on"] = True
    world.agent_pos, world.agent_dir = (3, 3), 0
    assert predicates.all_facts(world) == brute_force_facts(world)
    world.by_name["cabinet_0"].states["open"] = True
    assert predicates.all_facts(world) == brute_force_facts(world)
