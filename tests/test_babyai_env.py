"""The BabyAI suite's environments: registry, gymnasium contract, determinism, observation, mechanics.

Parameterised over every (task, variant) of ``tasks/babyai/``: a new task file is tested with no edits here.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import minibehavior_abil  # noqa: F401  (registers every id)
from minibehavior_abil.babyai import adapter
from minibehavior_abil.babyai.env import DROP, FORWARD, LEFT, PICKUP, TOGGLE, BabyAIEnv
from minibehavior_abil.babyai.registration import register_babyai
from minibehavior_abil.babyai.task import BabyTaskSpec, all_babyai_specs, load_babyai_task
from minibehavior_abil.env.world import DIR_TO_VEC
from minibehavior_abil.spec.errors import SpecError

SPECS = all_babyai_specs()
IDS = [s.gym_id for s in SPECS]


def test_registry_has_every_task_and_variant() -> None:
    ids = register_babyai()
    assert ids == IDS and len(ids) == 15
    assert {"AbilBabyAI/GoTo-Gen-v0", "AbilBabyAI/Unlock-v0", "AbilBabyAI/Put-Gen-v0"} <= set(ids)
    assert all(i in gym.registry for i in ids)


@pytest.mark.parametrize("baby", SPECS, ids=IDS)
def test_check_env(baby: BabyTaskSpec) -> None:
    spec = baby
    check_env(gym.make(spec.gym_id).unwrapped, skip_render_check=True)


@pytest.mark.parametrize("baby", SPECS, ids=IDS)
def test_same_seed_same_layout_and_obs_in_space(baby: BabyTaskSpec) -> None:
    spec = baby
    a, b = BabyAIEnv(spec), BabyAIEnv(spec)
    layouts = set()
    for seed in range(12):
        obs_a, info_a = a.reset(seed=seed)
        obs_b, info_b = b.reset(seed=seed)
        assert all(np.array_equal(obs_a[k], obs_b[k]) for k in obs_a)
        assert info_a["facts"] == info_b["facts"] and a.level.mission == b.level.mission
        assert a.observation_space.contains(obs_a)
        layouts.add(obs_a["objects"].tobytes() + bytes(obs_a["agent"]))
    assert len(layouts) > 6  # seeds really change the layout


@pytest.mark.parametrize("baby", SPECS, ids=IDS)
def test_layout_follows_the_spec(baby: BabyTaskSpec) -> None:
    spec = baby
    env = BabyAIEnv(spec)
    for seed in range(30):
        obs, info = env.reset(seed=seed)
        level = env.level
        lay = level.layout  # the spec itself, or the part of a mixture laying out this episode
        assert lay is spec or lay in spec.parts
        assert level.width == level.height == spec.room_size == 7
        assert len(level.things) == lay.num_rows <= spec.num_rows
        interior = [o for o in level.things if o.type != "door" and o is not level.carrying]
        assert all(1 <= o.cur_pos[0] <= 5 and 1 <= o.cur_pos[1] <= 5 for o in interior)
        doors = [o for o in level.things if o.type == "door"]
        assert all(o.cur_pos[0] in (0, 6) or o.cur_pos[1] in (0, 6) for o in doors)
        assert all(tuple(o.cur_pos) not in {(0, 0), (0, 6), (6, 0), (6, 6)} for o in doors)
        assert {tuple(o.cur_pos) for o in interior}.isdisjoint({tuple(c) for c in lay.exclude})
        if not lay.agent.random:
            assert tuple(level.agent_pos) == lay.agent.pos and level.agent_dir == lay.agent.dir
        if lay.pairs is not None:
            assert len({d.color for d in doors}) == lay.pairs.count and all(d.is_locked for d in doors)
            held = lay.pairs.keys == "held_goal"
            assert (level.carrying is not None) == held
            assert not held or level.carrying.color == level.target.color
        assert any(f[0] == "matches" for f in info["facts"])
        assert not info["success"] and obs["mask"].sum() == len(level.things) + len(
            adapter.mission_words(spec, level)
        )


def test_mission_tokens_are_rows_that_name_the_target() -> None:
    env = BabyAIEnv(load_babyai_task("pickup"))
    obs, info = env.reset(seed=3)
    target = env.level.target
    tokens = [adapter.CATEGORIES[c - 1] for c in obs["objects"][-2:, 0]]
    assert tokens == [f"{target.color}_{target.type}", "word_pickup"]
    assert (obs["objects"][-2:, 1:4] == -1).all()
    row = env.level.things.index(target)
    assert ("matches", f"o{row}", "m0") in info["facts"]


def test_mixture_draws_both_parts_and_pads_rows() -> None:
    spec = load_babyai_task("pickup_open")
    env = BabyAIEnv(spec)
    seen = set()
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        seen.add(env.level.layout.variant)
        assert obs["objects"].shape == (spec.num_rows + 2, 15) and env.observation_space.contains(obs)
        assert (obs["objects"][obs["mask"] == 0] == 0).all()
    assert seen == {"pickup", "open"}


def test_put_succeeds_when_either_object_is_moved() -> None:
    env = BabyAIEnv(load_babyai_task("put"))
    env.reset(seed=0)
    level = env.level
    ball, box = level.things[0], level.things[1]
    assert (ball.type, box.type) == ("ball", "box")
    # move the box (not the ball minigrid's instruction names) next to the ball by hand, then turn
    level.grid.set(*box.cur_pos, None)
    x, y = ball.cur_pos
    cell = next(
        c
        for c in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1))
        if level.grid.get(*c) is None and tuple(c) != tuple(level.agent_pos)
    )
    level.put_obj(box, *cell)
    _, reward, terminated, _, info = env.step(LEFT)
    assert terminated and reward == 1.0 and info["success"]


def test_doors_are_never_entered_and_no_ops_cost_a_step() -> None:
    env = BabyAIEnv(load_babyai_task("open"))
    env.reset(seed=1)
    level = env.level
    door = level.target
    x, y = DIR_TO_VEC[0]
    inside = level._inside_of(tuple(door.cur_pos))
    level.agent_pos = np.array(inside)
    level.agent_dir = next(
        d for d, (dx, dy) in enumerate(DIR_TO_VEC) if (inside[0] + dx, inside[1] + dy) == tuple(door.cur_pos)
    )
    _, reward, terminated, _, info = env.step(TOGGLE)
    assert door.is_open and terminated and info["success"]
    env.step(FORWARD)
    assert tuple(level.agent_pos) == inside  # an open door is not entered
    before = env.step_count
    _, _, _, _, info = env.step(5)  # index 5 (close) means nothing in BabyAI: a no-op
    assert env.step_count == before + 1 and not info["action_done"]


def test_thirty_step_cap() -> None:
    env = BabyAIEnv(load_babyai_task("goto"))
    env.reset(seed=0)
    for step in range(1, 31):
        _, _, terminated, truncated, _ = env.step(DROP if step % 2 else PICKUP)
        assert not terminated
        assert truncated == (step == 30)


def test_bad_task_and_variant_are_one_line_errors() -> None:
    with pytest.raises(SpecError, match="unknown BabyAI task 'gotoo'.*valid choices: goto"):
        load_babyai_task("gotoo")
    with pytest.raises(SpecError, match="unknown variant 'n3'.*base, gen"):
        load_babyai_task("goto", "n3")
