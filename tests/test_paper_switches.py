"""The switches for each difference from the paper (issue 31): what each changes, and that the defaults don't."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import torch
from expert_demos import demos
from torch import Tensor, nn

from minibehavior_abil.env.actions import Action
from minibehavior_abil.learners import get_learner
from minibehavior_abil.learners.abil.observed import first_observation, observed_task
from minibehavior_abil.learners.base import LearnerConfig
from minibehavior_abil.learners.features import featurize, obs_to_tensors
from minibehavior_abil.learners.fitting import fit_epochs
from minibehavior_abil.learners.switches import PAPER_RECIPE, SWITCHES
from minibehavior_abil.paper.actions import paper_actions, tasks_with_actions
from minibehavior_abil.runner.configs import make_config
from minibehavior_abil.runner.keys import learner_config
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import config_variants, plan_jobs
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task

METHODS = ("bc", "dt", "abil-bc", "abil-dt", "abil-oracle")
SHORT = {"max_epochs": 2, "min_epoch_steps": 1}
SHORT_ABIL = {**SHORT, "perception_max_epochs": 2, "rounds": 1, "max_rounds": 1, "restarts": 0}


def _config(method: str, **values):
    learner = get_learner(method)
    short = SHORT_ABIL if method.startswith("abil") else SHORT
    return dataclasses.replace(make_config(learner.config_cls, {**short, **values}, 0), device="cpu")


@pytest.mark.parametrize("method", METHODS)
def test_every_switch_defaults_to_ours_and_stays_out_of_the_config_hash(method):
    config = make_config(get_learner(method).config_cls, {}, 0)
    present = {f.name for f in dataclasses.fields(config)} & set(SWITCHES)
    assert {"inputs", "recipe"} <= present
    assert all(getattr(config, name) == SWITCHES[name][0] for name in present)
    assert not present & set(json.loads(learner_config(config)))
    moved = make_config(get_learner(method).config_cls, {"inputs": "raw"}, 0)
    assert json.loads(learner_config(moved))["inputs"] == "raw"


@pytest.mark.parametrize(
    ("method", "field"), [("bc", "action_set"), ("dt", "action_set"), ("abil-bc", "grounding")]
)
def test_a_bad_switch_value_is_one_line_naming_the_field(method, field):
    with pytest.raises(ValueError, match=field) as info:
        make_config(get_learner(method).config_cls, {field: "nonsense"}, 0)
    assert "\n" not in str(info.value)


def test_raw_inputs_read_nothing_derived_from_the_agent_position():
    ep = demos()[0]
    obs = {k: np.asarray(v)[:1] for k, v in ep.observations.items()}
    moved = {**obs, "agent": obs["agent"] + np.array([[1, 1, 1]]), "surroundings": 1 - obs["surroundings"]}
    moved["doors"] = obs["doors"] + 1 if "doors" in obs else None
    moved = {k: v for k, v in moved.items() if v is not None}
    raw, raw_moved = (featurize(obs_to_tensors(o), inputs="raw") for o in (obs, moved))
    eng, eng_moved = (featurize(obs_to_tensors(o)) for o in (obs, moved))
    assert torch.equal(raw["row_features"], raw_moved["row_features"])  # rows: nothing relative to the agent
    assert not torch.equal(eng["row_features"], eng_moved["row_features"])
    assert raw["row_features"].shape == eng["row_features"].shape  # the same networks read either
    # the agent's own inputs: its absolute position only (no walkable neighbours, no doorway)
    delta = raw_moved["agent_features"] - raw["agent_features"]
    assert torch.allclose(delta[:, 1:3], torch.full((1, 2), 1 / 8)) and not delta[:, 3:].any()


class _Weight(nn.Module):
    def __init__(self) -> None:
        super().__init__()
        self.w = nn.Parameter(torch.zeros(1))


class _Indices:
    def __init__(self, n: int) -> None:
        self.n = n
        self.seen: list[int] = []

    def __len__(self) -> int:
        return self.n

    def batch(self, index: Tensor) -> Tensor:
        self.seen.extend(index.tolist())
        return index


def test_the_paper_recipe_runs_its_fixed_epochs_in_order_and_keeps_the_final_weights():
    config = LearnerConfig(recipe="paper", max_epochs=3, patience=1, batch_size=256, seed=0, device="cpu")
    scores = iter(range(1, 10_000))

    def loss(m: _Weight, index: Tensor) -> Tensor:
        return (m.w - 1.0).pow(2).sum()

    def growing(m: _Weight, index: Tensor) -> Tensor:  # a held-out loss that early stopping would stop on
        return m.w.sum() * 0 + next(scores) if not m.training else loss(m, index)

    train, model = _Indices(70), _Weight()
    curve = fit_epochs(model, train, _Indices(5), growing, config, "paper")
    assert len(curve.train_loss) == PAPER_RECIPE.epochs  # not max_epochs, not early-stopped
    assert train.seen == list(range(70)) * PAPER_RECIPE.epochs  # every sample once per epoch, in order
    assert curve.steps == PAPER_RECIPE.epochs * -(-70 // PAPER_RECIPE.batch_size)
    assert curve.best_epoch == PAPER_RECIPE.epochs  # the final weights are the ones kept
    converged = dataclasses.replace(config, recipe="converged")
    early = fit_epochs(_Weight(), _Indices(70), _Indices(5), growing, converged, "converged")
    assert len(early.train_loss) < PAPER_RECIPE.epochs and early.best_epoch == 1


@pytest.mark.parametrize("method", ["bc", "dt"])
def test_the_paper_action_set_never_emits_an_action_outside_the_subset(method, tmp_path):
    spec = load_task("installing_a_printer", "base")
    allowed = {Action[name].value for name in paper_actions(spec.key)}
    learner = get_learner(method)
    policy = learner.fit(list(demos()), _config(method, action_set="paper"), task=spec)
    learner.save(policy, tmp_path / "p.pt")
    for each in (policy, learner.load(tmp_path / "p.pt")):
        each.reset(spec)
        for ep in demos():
            for t in range(len(ep.actions)):
                obs = {k: np.asarray(v)[t] for k, v in ep.observations.items()}
                assert each.act(obs) in allowed
    free = learner.fit(list(demos()), _config(method), task=spec)
    assert free.action_mask is None


def test_the_paper_action_subsets_cover_the_fifteen_tasks_and_name_real_actions():
    suite = load_suite("minibehavior")
    assert set(suite.tasks) == set(tasks_with_actions())
    for task in suite.tasks:
        assert {"forward", "left", "right"} <= set(paper_actions(task)) <= {a.name for a in Action}


def test_the_paper_action_set_without_a_subset_is_one_clear_line():
    from minibehavior_abil.learners.action_set import allowed_actions

    with pytest.raises(ValueError, match="no paper action subset") as info:
        allowed_actions(_config("bc", action_set="paper"), load_task("storing_food", "base"))
    assert "\n" not in str(info.value)


def test_observed_grounding_never_knows_an_item_hidden_in_a_closed_container(tmp_path):
    spec = load_task("collect_misplaced_items", "base")
    ep = demos("collect_misplaced_items", "base", 1)[0]
    first = first_observation(ep)
    hidden = [name for (name, _), shown in zip(spec.instances(), first["mask"], strict=True) if not shown]
    assert hidden == ["gym_shoe_0"]
    seen = observed_task(spec, first)
    assert "gym_shoe_0" not in seen.rows and "gym_shoe" not in dict(seen.spec.objects)
    assert all(bool(first["mask"][row]) for row in seen.rows.values())
    learner = get_learner("abil-bc")
    trained = learner.fit([ep], _config("abil-bc", grounding="observed"), task=spec)
    learner.save(trained, tmp_path / "abil.pt")
    for policy in (trained, learner.load(tmp_path / "abil.pt")):
        policy.reset(spec)
        policy.act(first)
        assert not any("gym_shoe" in arg for atom in policy.model.atoms for arg in atom)
    spec_grounded = get_learner("abil-bc").fit([ep], _config("abil-bc"), task=spec)
    spec_grounded.reset(spec)
    assert any("gym_shoe_0" in atom for atom in spec_grounded.model.atoms)


def test_observed_grounding_that_leaves_the_goal_unknown_fails_in_one_line():
    spec = load_task("making_tea", "base")
    with pytest.raises(ValueError, match="grounding='observed'") as info:
        get_learner("abil-bc").fit(
            list(demos("making_tea", "base", 1)), _config("abil-bc", grounding="observed"), task=spec
        )
    assert "\n" not in str(info.value)


def test_the_ledger_preset_trains_each_switch_one_at_a_time_and_all_together():
    jobs = plan_jobs(RunOptions(suite="minibehavior", preset="ledger"))
    assert len(jobs) == 4 * 15 * 5 and {j.demos for j in jobs} == {1000}
    labels = {(j.method, t.config) for j in jobs for t in j.targets}
    assert {label for m, label in labels if m == "bc"} == {"ours", "inputs", "recipe", "action_set", "paper"}
    assert {label for m, label in labels if m == "abil-dt"} == {
        "ours",
        "inputs",
        "recipe",
        "grounding",
        "paper",
    }
    by_label = {t.config: json.loads(j.learner_config) for j in jobs if j.method == "bc" for t in j.targets}
    assert by_label["paper"]["inputs"] == "raw" and by_label["paper"]["recipe"] == "paper"
    assert "inputs" not in by_label["ours"] and by_label["inputs"]["inputs"] == "raw"
    assert {t.variant for j in jobs for t in j.targets} == {"base", "gen"}


def test_a_config_variant_without_the_methods_field_is_not_trained_again():
    configs = (("ours", ()), ("grounding", (("grounding", "observed"),)))
    assert config_variants(configs, "bc") == [("ours", ())]
    assert config_variants(configs, "abil-bc") == [("ours", ()), ("grounding", (("grounding", "observed"),))]
    assert config_variants((), "bc") == [("", ())]


def test_a_config_variant_field_no_method_has_is_refused():
    from minibehavior_abil.runner.plan import _check_configs

    suite = load_suite("minibehavior")
    broken = dataclasses.replace(suite.plan("paper_ledger"), configs=(("typo", (("inptus", "raw"),)),))
    suite = dataclasses.replace(suite, plans={**suite.plans, "paper_ledger": broken})
    with pytest.raises(SpecError, match="inptus"):
        _check_configs(suite, ["paper_ledger"], ["bc"])
