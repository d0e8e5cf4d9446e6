"""ABIL on the BabyAI suite: the evidence its abduction and state filter read (parameterised over the registry).

A ``reach`` operator (BabyAI's ``goto``) has its effect appear with the move that makes the agent face its
object, so its edges are judged on the observation *after* the action; Mini-BEHAVIOR has no such operator and
its facing evidence is unchanged.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from minibehavior_abil.data.babyai_episodes import babyai_expert_episode
from minibehavior_abil.env.babyai.env import BabyAIEnv
from minibehavior_abil.learners.abil.agent import AbilBCConfig
from minibehavior_abil.learners.abil.fit import knowledge_fit
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model, facing_rows, step_facing_cost
from minibehavior_abil.learners.abil.training import (
    abduce_episode,
    make_perception,
    perception_inputs,
    predict_atoms,
)
from minibehavior_abil.spec import task as minibehavior_tasks
from minibehavior_abil.spec.babyai import all_babyai_specs
from minibehavior_abil.spec.knowledge.parse import load_knowledge

SPECS = all_babyai_specs()


def _model(spec):
    return build_symbolic_model(load_knowledge(spec.key), spec)


def _goto_specs() -> list:
    return [s for s in SPECS if (_model(s).edge_reach >= 0).any()]


def test_only_goto_tasks_have_reach_edges() -> None:
    keys = {s.key for s in _goto_specs()}
    assert keys == {"goto", "gotosingle"}


@pytest.mark.parametrize("key", minibehavior_tasks.task_keys())
def test_minibehavior_models_have_no_reach_edges(key: str) -> None:
    spec = minibehavior_tasks.load_task(key)
    model = build_symbolic_model(load_knowledge(key), spec)
    assert model.edge_reach is not None and (model.edge_reach < 0).all()
    assert not model.same_category and not model.static_predicates  # perception's inputs as before
    perceived = np.arange(len(model.atoms)) % 2 == 0
    assert model.believed(0, perceived) is perceived


@pytest.mark.parametrize("level_spec", _goto_specs(), ids=lambda s: s.gym_id)
def test_an_uninformed_abduction_fires_reach_edges_when_the_agent_then_faces_the_object(level_spec) -> None:
    spec = level_spec
    model = _model(spec)
    for seed in range(10):
        episode = babyai_expert_episode(spec, seed)
        probs = np.full((len(episode.actions) + 1, len(model.atoms)), 0.5)
        _, fired = abduce_episode(probs, episode, model, facing_weight=1.0)
        reach = [(t, e) for t, e in enumerate(fired) if e >= 0 and model.edge_reach[e] >= 0]
        assert reach, (spec.gym_id, seed)
        for t, e in reach:
            after = {k: np.asarray(episode.observations[k])[t + 1] for k in ("objects", "mask", "agent")}
            assert facing_rows(after)[model.edge_reach[e]], (spec.gym_id, seed, t)


@pytest.mark.parametrize("level_spec", _goto_specs(), ids=lambda s: s.gym_id)
def test_reach_edges_cost_the_facing_weight_unless_the_next_observation_faces_the_object(level_spec) -> None:
    spec = level_spec
    model = _model(spec)
    episode = babyai_expert_episode(spec, 0)
    cost = step_facing_cost(model, episode.observations, len(episode.actions), 2.0)
    reach = np.flatnonzero(model.edge_reach >= 0)
    for t in range(len(episode.actions)):
        after = {k: np.asarray(episode.observations[k])[t + 1] for k in ("objects", "mask", "agent")}
        faced = facing_rows(after)[model.edge_reach[reach]]
        assert np.array_equal(cost[t, reach], np.where(faced, 0.0, 2.0))


@pytest.mark.parametrize("level_spec", SPECS, ids=lambda s: s.gym_id)
def test_static_atoms_read_categories_only_and_guards_read_the_believed_state(level_spec) -> None:
    spec = level_spec
    model = _model(spec)
    assert model.same_category and set(model.static_predicates) <= {"matches", "fits"}
    net = make_perception(AbilBCConfig(seed=3), torch.device("cpu"), *perception_inputs(model))
    obs, _ = BabyAIEnv(spec).reset(seed=5)
    moved = {**obs, "agent": np.array([1, 1, (int(obs["agent"][2]) + 1) % 4])}
    p0, p1 = (
        predict_atoms(net, {k: np.asarray(o[k])[None] for k in o}, model.atom_index, "cpu")[0]
        for o in (obs, moved)
    )
    assert np.allclose(p0[model.static_atoms], p1[model.static_atoms])
    dynamic = ~model.static_atoms & np.array([a[0] in ("reached", "nextto", "open") for a in model.atoms])
    if dynamic.any() and spec.key in ("goto", "put"):
        assert not np.allclose(p0[dynamic], p1[dynamic])  # geometry still reaches the other atoms
    believed = model.believed(0, ~model.truth[0])
    assert np.array_equal(believed[model.static_atoms], model.truth[0][model.static_atoms])
    assert np.array_equal(believed[~model.static_atoms], ~model.truth[0][~model.static_atoms])


@pytest.mark.parametrize("level_spec", SPECS, ids=lambda s: s.gym_id)
def test_every_correct_babyai_kb_explains_every_bot_demonstration(level_spec) -> None:
    """The fit leaves the static prior out, so a correct KB explains the bot's demonstrations at zero cost."""
    episodes = [babyai_expert_episode(level_spec, seed) for seed in range(3)]
    fit = knowledge_fit(episodes, _model(level_spec))
    assert (fit.share_explained, fit.mean_cost, fit.unexplainable) == (1.0, 0.0, 0)
