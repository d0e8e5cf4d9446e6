"""The knowledge-driven expert solves every (task, variant) of the registry within ``max_steps``.

Tests taking `spec` run over the whole registry (tests/conftest.py). CI runs 20 seeds per (task, variant); ``pytest -m slow tests/test_expert.py`` runs 200.
"""

from __future__ import annotations

import random
from collections import deque

import gymnasium as gym
import numpy as np
import pytest

import minibehavior_abil  # noqa: F401  (registers the environments)
from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.env.actions import apply
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.world import DIR_TO_VEC, World
from minibehavior_abil.evaluation import evaluate
from minibehavior_abil.experts.expert import ExpertLearner, ExpertPolicy, KnowledgeExpert
from minibehavior_abil.experts.navigation import Navigator
from minibehavior_abil.experts.report import expert_lengths, markdown
from minibehavior_abil.spec.task import TaskSpec, load_task


def _solve(spec: TaskSpec, seeds: range) -> list[int]:
    row = expert_lengths(spec, seeds)
    failed = [seed for seed, n in zip(seeds, row.lengths, strict=True) if n >= spec.max_steps]
    assert row.successes == len(seeds), (
        f"{spec.key}/{spec.variant}: no success within {spec.max_steps} on {failed}"
    )
    return list(row.lengths)


def test_expert_solves_every_variant(spec: TaskSpec) -> None:
    lengths = _solve(spec, range(20))
    assert max(lengths) <= spec.max_steps


@pytest.mark.slow
def test_expert_solves_200_seeds_of_every_variant(spec: TaskSpec) -> None:
    lengths = _solve(spec, range(200))
    assert np.mean(lengths) <= 0.9 * spec.max_steps, "the expert needs more than 90% of max_steps on average"


def test_expert_is_deterministic() -> None:
    spec = load_task("collect_misplaced_items", "gen")
    first, second = expert_episode(spec, 7), expert_episode(spec, 7)
    assert first.actions.tobytes() == second.actions.tobytes()
    for key, value in first.privileged.items():
        other = second.privileged[key]
        assert np.array_equal(value, other) if isinstance(value, np.ndarray) else value == other, key


def test_expert_episode_labels_every_state() -> None:
    ep = expert_episode(load_task("making_tea"), 1)
    assert ep.success
    for key in ("facts", "fsm_state", "fsm_node", "operator", "args"):
        assert len(ep.privileged[key]) == len(ep.actions) + 1, key
    assert ep.privileged["fsm_node"][0] == "get_knife" and ep.privileged["fsm_node"][-1] == "done"
    assert ep.privileged["operator"][-1] is None and ep.privileged["args"][-1] == []
    assert "slice" in ep.privileged["operator"]


def test_expert_works_through_gymnasium_make_and_as_a_learner_row() -> None:
    env = gym.make("MiniBehavior/WateringHouseplants-Gen-v0")
    expert = KnowledgeExpert.for_spec(env.unwrapped.task)
    _, info = env.reset(seed=5)
    done = False
    while not done:
        _, _, terminated, truncated, info = env.step(expert.act(env.unwrapped.world, info["facts"]))
        done = terminated or truncated
    assert info["success"]
    learner = ExpertLearner()
    policy = learner.fit([], learner.config_cls())
    assert isinstance(policy, ExpertPolicy)
    summary = evaluate(policy, "installing_a_printer", "gen", range(3))
    assert summary.success_rate == 1.0


def test_report_table_has_a_row_per_variant() -> None:
    rows = [expert_lengths(load_task("opening_packages", v), range(3)) for v in ("base", "n1")]
    text = markdown(
        rows,
        {
            ("opening_packages", "base"): {
                "paper_max_steps": "60",
                "paper_expert_ok": "100",
                "paper_expert_mean": "19.4",
            }
        },
    )
    assert "| opening_packages | base | 3/3 |" in text and "| 60 | 100 | 19.4 |" in text
    assert "| opening_packages | n1 | 3/3 |" in text


# ------------------------------------------------------------------------------------------ navigation
def _reference_distances(world: World, start: tuple[tuple[int, int], int]) -> dict:
    """Plain BFS over ((x, y), d) with dicts: the reference for the flat-array navigator."""
    dist = {start: 0}
    queue = deque([start])
    while queue:
        (x, y), d = pose = queue.popleft()
        dx, dy = DIR_TO_VEC[d]
        moves = [((x, y), (d + 3) % 4), ((x, y), (d + 1) % 4)]
        if world.is_walkable(x + dx, y + dy):
            moves.append(((x + dx, y + dy), d))
        for nxt in moves:
            if nxt not in dist:
                dist[nxt] = dist[pose] + 1
                queue.append(nxt)
    return dist


@pytest.mark.parametrize("seed", range(5))
def test_navigation_paths_are_shortest(seed: int) -> None:
    env = HouseholdEnv("washing_pots_and_pans")
    env.reset(seed=seed)
    world = env.world
    start = (world.agent_pos, world.agent_dir)
    reference = _reference_distances(world, start)
    nav = Navigator(world)
    rng = random.Random(seed)
    free = [(x, y) for x in range(world.width) for y in range(world.height) if not world.wall[x][y]]
    target = rng.choice(free)
    facing = [
        p for p in reference if (p[0][0] + DIR_TO_VEC[p[1]][0], p[0][1] + DIR_TO_VEC[p[1]][1]) == target
    ]
    hit = next(nav.hits(nav.pose(*start), {nav.cell(*target)}), None)
    if not facing:
        assert hit is None
        return
    assert hit is not None and len(nav.path(hit)) == min(reference[p] for p in facing)
    twin = world.copy()
    for action in nav.path(hit):  # the path is executable and ends facing the target
        assert action in (0, 1, 2)
        assert apply(twin, action, np.random.default_rng(0))
    assert twin.front_pos() == target
