"""Layouts on which the greedy expert once reached a dead end: each is solved, greedy-first, as documented.

Found by running the expert on every seed the minibehavior20 presets use (the demonstration seeds of learner
seeds 0-2 at 1,000 demonstrations and the evaluation seeds): thawing_frozen_food's greedy expert leaves the
next fish no cell by the sink (the careful expert solves these), and preparing_salad set out both plates
before filling either (version 2 of its knowledge base fills a plate first; the greedy expert solves them).
"""

from __future__ import annotations

import pytest

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.evaluation import evaluate
from minibehavior_abil.experts.expert import ExpertError, ExpertPolicy, KnowledgeExpert, LayoutExperts, solves
from minibehavior_abil.spec.task import load_task

GREEDY_DEAD_ENDS = [("thawing_frozen_food", "base", seed) for seed in (1000172, 1000825, 1000000071)]
ONCE_DEAD_ENDS = [("preparing_salad", "base", 724), ("preparing_salad", "base", 807)]


def reset_world(task: str, variant: str, seed: int):
    env = HouseholdEnv(load_task(task, variant))
    env.reset(seed=seed)
    return env


@pytest.mark.parametrize(("task", "variant", "seed"), GREEDY_DEAD_ENDS)
def test_the_careful_expert_solves_what_the_greedy_one_cannot(task: str, variant: str, seed: int) -> None:
    spec = load_task(task, variant)
    env = reset_world(task, variant, seed)
    greedy = KnowledgeExpert.for_spec(spec)
    with pytest.raises(ExpertError, match="no enabled edge can be realised"):
        for _ in range(spec.max_steps):
            env.step(greedy.act(env.world))
    env.reset(seed=seed)
    assert not solves(greedy, env.world, spec.max_steps)
    assert solves(KnowledgeExpert.for_spec(spec, careful=True), env.world, spec.max_steps)
    assert LayoutExperts(spec).for_layout(env.world).careful
    episode = expert_episode(spec, seed)  # the demonstration falls back to the careful expert
    assert episode.success and len(episode) <= spec.max_steps


def test_the_expert_row_uses_the_careful_expert_where_it_must() -> None:
    task, variant, seed = GREEDY_DEAD_ENDS[-1]  # an evaluation seed of the suite
    spec = load_task(task, variant)
    # careful, greedy, careful again: the policy's experts are built once and carry no plan across episodes
    seeds = [seed, seed + 1, 1000000074]
    assert evaluate(ExpertPolicy(), spec, variant, seeds).success_rate == 1.0


@pytest.mark.parametrize(("task", "variant", "seed"), ONCE_DEAD_ENDS)
def test_greedy_solves_the_layouts_its_old_knowledge_base_could_not(
    task: str, variant: str, seed: int
) -> None:
    spec = load_task(task, variant)
    env = reset_world(task, variant, seed)
    assert not LayoutExperts(spec).for_layout(env.world).careful
    assert expert_episode(spec, seed).success


@pytest.mark.parametrize(("task", "variant"), [("making_tea", "base"), ("preparing_salad", "gen")])
def test_a_layout_the_greedy_expert_solves_keeps_its_demonstration(task: str, variant: str) -> None:
    """The careful expert is used only where it must be: what the greedy expert solves is recorded by it."""
    spec = load_task(task, variant)
    for seed in range(3):
        env = reset_world(task, variant, seed)
        assert not LayoutExperts(spec).for_layout(env.world).careful
        greedy = KnowledgeExpert.for_spec(spec)
        actions = []
        env.reset(seed=seed)
        done = False
        while not done:
            actions.append(greedy.act(env.world))
            _, _, done, truncated, _ = env.step(actions[-1])
            done = done or truncated
        assert list(expert_episode(spec, seed).actions) == actions


def test_the_horizon_leaves_the_rule_margin_on_the_longest_layout_found() -> None:
    """cleaning_up_the_kitchen_only gen evaluation seed 1000000029 needs 299 expert steps, more than its old
    horizon of 290; a horizon is 1.1 x the worst case the presets' seeds reach, rounded up to ten."""
    spec = load_task("cleaning_up_the_kitchen_only", "gen")
    episode = expert_episode(spec, 1000000029)
    assert episode.success
    assert 1.1 * len(episode) <= spec.max_steps
