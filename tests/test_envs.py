"""The gymnasium contract of every registered id: checker, spaces, seeding, determinism, reward and horizon."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from conftest import CATALOG, SPEC_BY_ID, layout, make_env
from gymnasium.utils.env_checker import check_env

from minibehavior_abil.env import predicates
from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.observations import COLUMN
from minibehavior_abil.env.sampler import plan_init
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.vocabulary import ABILITIES

INFO_KEYS = {"success", "goal_fraction", "action_done", "facts"}


def _rollout(env: HouseholdEnv, seed: int, steps: int, action_seed: int) -> list:
    """Reset with ``seed`` and take random actions (resetting unseeded when an episode ends)."""
    rng = np.random.default_rng(action_seed)
    obs, info = env.reset(seed=seed)
    trace = [(obs, info)]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(int(rng.integers(env.action_space.n)))
        trace.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            trace.append(env.reset())
    return trace


def _same_obs(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]) for k in a)


def _same_info(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(a[k] == b[k] for k in a)


def test_env_checker(env_id):
    env = make_env(env_id)
    check_env(env, skip_render_check=True)


def test_gym_make(env_id):
    env = gym.make(env_id)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    obs, reward, terminated, truncated, info = env.step(int(Action.left))
    assert env.observation_space.contains(obs)
    assert env.unwrapped.task.gym_id == env_id
    assert env.action_space.n == len(Action) == 15
    env.close()


def test_obs_in_space_and_info(env_id):
    env = make_env(env_id)
    for obs, *rest in _rollout(env, seed=1, steps=300, action_seed=1):
        assert env.observation_space.contains(obs)
        info = rest[-1]
        assert set(info) == INFO_KEYS
        assert 0.0 <= info["goal_fraction"] <= 1.0
        assert isinstance(info["facts"], frozenset)
        if len(rest) == 4:  # a step
            reward, terminated, truncated, _ = rest
            assert reward == (1.0 if info["success"] else 0.0)
            assert terminated == info["success"]
            assert not (terminated and truncated)


def test_observation_matches_world(env_id):
    env = make_env(env_id)
    rng = np.random.default_rng(2)
    obs, _ = env.reset(seed=2)
    for _ in range(200):
        world = env.world
        assert tuple(obs["agent"]) == (*world.agent_pos, world.agent_dir)
        assert obs["carrying"][0] == (-1 if world.carrying is None else world.carrying.index)
        for row, mask, obj in zip(obs["objects"], obs["mask"], world.objects, strict=True):
            assert row[COLUMN["category"]] == obj.category.index
            if world.closed_container(obj):
                assert mask == 0 and not row[1:].any()
                continue
            assert mask == 1
            if obj.pos is None:
                assert (row[COLUMN["x"]], row[COLUMN["y"]], row[COLUMN["level"]], row[COLUMN["carried"]]) == (
                    -1,
                    -1,
                    -1,
                    1,
                )
            else:
                level = -1 if obj.furniture else obj.level
                assert (row[COLUMN["x"]], row[COLUMN["y"]], row[COLUMN["level"]]) == (*obj.pos, level)
                assert (row[COLUMN["width"]], row[COLUMN["height"]]) == obj.category.footprint
                assert row[COLUMN["carried"]] == 0
            for name in ABILITIES:
                assert row[COLUMN[name]] == int(obj.states.get(name, False))
        obs, _, terminated, truncated, _ = env.step(int(rng.integers(15)))
        if terminated or truncated:
            obs, _ = env.reset()


def test_same_seed_same_trajectory(env_id):
    first = _rollout(make_env(env_id), seed=7, steps=400, action_seed=3)
    second = _rollout(make_env(env_id), seed=7, steps=400, action_seed=3)
    assert len(first) == len(second)
    for a, b in zip(first, second, strict=True):
        assert len(a) == len(b)
        assert _same_obs(a[0], b[0])
        assert a[1:-1] == b[1:-1]  # reward, terminated, truncated
        assert _same_info(a[-1], b[-1])


def test_different_seeds_different_layouts(env_id):
    env = make_env(env_id)
    layouts = set()
    for seed in range(10):
        env.reset(seed=seed)
        layouts.add(layout(env.world))
    assert len(layouts) >= 2


def test_reset_seed_is_honoured(env_id):
    env = make_env(env_id)
    env.reset(seed=5)  # the very first reset honours the seed (fixed original bug)
    first = layout(env.world)
    env.step(int(Action.forward))
    env.reset(seed=5)
    assert layout(env.world) == first
    env.reset()
    env.reset(seed=5)
    assert layout(env.world) == first
    assert layout(_reset(make_env(env_id), 5)) == first
    # fresh environments: the first layout depends on the seed (the original re-seeded with 1337)
    assert len({layout(_reset(make_env(env_id), seed)) for seed in range(5)}) >= 2


def _reset(env: HouseholdEnv, seed: int):
    env.reset(seed=seed)
    return env.world


def _seed_without_success(env: HouseholdEnv) -> int:
    for seed in range(50):
        _, info = env.reset(seed=seed)
        if not info["success"]:
            return seed
    pytest.fail("the goal holds at reset for 50 seeds")


def test_truncated_exactly_at_max_steps(env_id):
    env = make_env(env_id)
    seed = _seed_without_success(env)
    env.reset(seed=seed)
    for t in range(1, env.max_steps + 1):
        _, reward, terminated, truncated, info = env.step(int(Action.left if t % 2 else Action.right))
        if terminated:
            assert info["success"] and reward == 1.0 and not truncated
            return
        assert truncated == (t == env.max_steps), f"truncated={truncated} at step {t} of {env.max_steps}"
        assert reward == 0.0


def test_max_steps_override():
    env = HouseholdEnv("installing_a_printer", max_steps=3)
    env.reset(seed=0)
    flags = [env.step(int(Action.left))[3] for _ in range(3)]
    assert flags == [False, False, True]


def test_success_iff_goal_holds_on_facts(env_id):
    """``facts`` is ``all_facts`` of the state; ``success``/``goal_fraction`` agree with the goal on them."""
    env = make_env(env_id)
    parts = logic.conjuncts(env.goal)
    rng = np.random.default_rng(4)
    _, info = env.reset(seed=3)
    for _ in range(200):
        facts = info["facts"]
        assert facts == predicates.all_facts(env.world)
        assert info["success"] == logic.evaluate(env.goal, facts.__contains__) == env.goal_satisfied()
        share = sum(logic.evaluate(p, facts.__contains__) for p in parts) / len(parts)
        assert info["goal_fraction"] == pytest.approx(share)
        assert (info["goal_fraction"] == 1.0) == info["success"]
        _, _, terminated, truncated, info = env.step(int(rng.integers(15)))
        if terminated or truncated:
            _, info = env.reset()


def test_reset_satisfies_init(env_id):
    """The sampler makes every init atom true (category targets: some instance of the category)."""
    spec = SPEC_BY_ID[env_id]
    plan = plan_init(spec, CATALOG)
    by_category = spec.objects_by_category()
    env = make_env(env_id)
    for seed in range(5):
        env.reset(seed=seed)
        world = env.world
        for name, (relation, target) in plan.placement.items():
            if target is None:
                ok = predicates.holds(world, (relation, name))
            else:
                ok = any(
                    predicates.holds(world, (relation, name, t)) for t in by_category.get(target, [target])
                )
            assert ok, f"seed {seed}: ({relation} {name} {target}) does not hold"
        for name, room in plan.rooms.items():
            obj = world.by_name[name]
            assert all(world.room_of(x, y) == room for x, y in obj.cells), f"{name} not in room {room}"
        set_by_init = {(state, name) for state, name, value in plan.states if value}
        for state, name, value in plan.states:
            assert world.by_name[name].states[state] == value
        for obj in world.objects:
            for state, value in obj.states.items():
                if value and state != "frozen":
                    assert (state, obj.name) in set_by_init, f"{obj.name} starts {state} without an init atom"


def test_sliceable_objects_start_unsliced(env_id):
    """Fixed original bug: every sliceable object used to start sliced."""
    env = make_env(env_id)
    for seed in range(3):
        env.reset(seed=seed)
        for obj in env.world.objects:
            assert not obj.states.get("sliced", False), f"{obj.name} starts sliced"


def test_forced_success_pays_reward():
    env = HouseholdEnv("installing_a_printer")
    _, info = env.reset(seed=0)
    assert not info["success"] and info["goal_fraction"] == 0.0
    world = env.world
    printer, table = world.by_name["printer_0"], world.by_name["table_0"]
    world.remove_item(printer)
    x, y = table.cells[0]
    world.put_item(printer, x, y, 2)
    _, reward, terminated, truncated, info = env.step(int(Action.left))
    assert info["goal_fraction"] == 0.5 and reward == 0.0 and not terminated
    printer.states["toggled_on"] = True
    _, reward, terminated, truncated, info = env.step(int(Action.left))
    assert reward == 1.0 and terminated and not truncated and info["success"] and info["goal_fraction"] == 1.0


def test_step_errors():
    env = HouseholdEnv("installing_a_printer")
    with pytest.raises(RuntimeError):
        env.step(0)
    env.reset(seed=0)
    for bad in (-1, 15, 2.5, "left"):
        with pytest.raises(ValueError):
            env.step(bad)
    env.step(np.int64(1))
