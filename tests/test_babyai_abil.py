"""ABIL on the BabyAI suite: the evidence its abduction and state filter read (parameterised over the registry).

A ``reach`` operator (BabyAI's ``goto``) has its effect appear with the move that makes the agent face its
object, so its edges are judged on the observation *after* the action; Mini-BEHAVIOR has no such operator and
its facing evidence is unchanged. BabyAI's symbols also declare category factors (colour, kind: a static pair
atom holds only through a shared category or factor, so ``fits`` learned on a held key that always fits does
not let the other key of Unlock fit) and interactions that act in front only; Mini-BEHAVIOR declares neither.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from minibehavior_abil.babyai.env import BabyAIEnv
from minibehavior_abil.babyai.expert import babyai_expert_episode
from minibehavior_abil.babyai.task import all_babyai_specs, load_babyai_task
from minibehavior_abil.babyai.vocabulary import CATEGORY_INDEX, colour_factor, kind_factor
from minibehavior_abil.learners.abil.agent import AbilBCConfig
from minibehavior_abil.learners.abil.choice import INTERACTIONS, front_mask
from minibehavior_abil.learners.abil.facing import facing_rows, step_facing_cost
from minibehavior_abil.learners.abil.fit import knowledge_fit
from minibehavior_abil.learners.abil.perception import (
    PerceptionVocabulary,
    make_perception,
    predict_atoms,
    shared_factors,
)
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.learners.abil.training import abduce_episode
from minibehavior_abil.spec import task as minibehavior_tasks
from minibehavior_abil.spec.knowledge.kb import load_knowledge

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
    assert not model.category_factors and not model.front_interactions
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
    assert len(model.category_factors) == 2 and model.front_interactions  # colour and kind
    net = make_perception(AbilBCConfig(seed=3), torch.device("cpu"), PerceptionVocabulary.of(model))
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


def _unlock_model():
    spec = load_babyai_task("pickup_open", "unlock")
    return spec, _model(spec)


def test_a_key_fits_only_a_door_description_of_its_colour_whatever_perception_learned() -> None:
    """In the compositional split the held key always fits, so ``fits`` is learned from positives only; with
    category factors a static pair atom whose rows share neither category nor colour nor kind is false, so the
    other key of Unlock never fits, for an untrained net as for a trained one."""
    spec, model = _unlock_model()
    net = make_perception(AbilBCConfig(seed=0), torch.device("cpu"), PerceptionVocabulary.of(model))
    fits = [i for i, a in enumerate(model.atoms) if a[0] == "fits"]
    env = BabyAIEnv(spec)
    for seed in range(20):
        obs, info = env.reset(seed=seed)
        p = predict_atoms(net, {k: np.asarray(v)[None] for k, v in obs.items()}, model.atom_index, "cpu")[0]
        true = [i for i in fits if model.atoms[i] in info["facts"]]
        assert len(true) == 1
        assert p[true[0]] > 1e-3 and all(p[i] < 1e-6 for i in fits if i not in true), (seed, p[fits])


def test_shared_factor_columns_read_colour_and_kind() -> None:
    colour, kind = (torch.tensor(t) for t in (colour_factor(), kind_factor()))
    names = ("red_key", "red_door", "blue_door", "any_key", "word_open")
    objects = torch.tensor([[[CATEGORY_INDEX[n]] for n in names]])
    arg0, arg1 = torch.tensor([0, 0, 0, 3, 4]), torch.tensor([1, 2, 3, 0, 4])
    shared = shared_factors(objects, torch.ones(1, 5), arg0, arg1, torch.stack([colour, kind]))
    assert shared[0].tolist() == [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [0.0, 1.0], [0.0, 0.0]]


def test_operators_that_face_their_target_interact_only_in_front_of_it() -> None:
    spec, model = _unlock_model()
    obs, _ = BabyAIEnv(spec).reset(seed=0)
    pick = next(e for e, op in enumerate(model.edge_operator) if op == "pick")
    allowed = np.zeros(len(INTERACTIONS), dtype=bool)
    allowed[[0, 1, 2, 9]] = True  # left, right, forward, pickup_0
    away = front_mask(model, pick, allowed, None, in_front=False)
    assert away is not None and away.tolist() == (allowed & ~INTERACTIONS).tolist()
    assert front_mask(model, pick, allowed, None, in_front=True) is None
    minibehavior = dataclasses.replace(model, front_interactions=False)
    assert front_mask(minibehavior, pick, allowed, None, in_front=False) is None
