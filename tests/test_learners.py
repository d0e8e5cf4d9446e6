"""Every registered learner end to end on real expert demonstrations, with tiny configs (seconds in total).

For each name in :data:`minibehavior_abil.learners.LEARNERS`: trains on 3 demonstrations of
installing_a_printer (and compositionally on opening_packages n1, acting on n3), acts legally through
:func:`~minibehavior_abil.evaluation.evaluate`, survives a save/load round trip with identical actions, and is
deterministic in its seed. Plus the registry's errors and plug-ins, and ABIL's grounding accuracy of f (its
abduction diagnostics are ``test_abduction_accuracy.py``).
"""

from __future__ import annotations

import dataclasses
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import torch
from expert_demos import SUITE, TASK, demos
from torch import nn

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.evaluation import evaluate
from minibehavior_abil.learners import LEARNERS, UnknownLearnerError, get_learner, learner_names, serves
from minibehavior_abil.runner.configs import make_config
from minibehavior_abil.spec.task import TaskSpec, load_task

NAMES = [name for name in LEARNERS if serves(name, "minibehavior")]  # the bot plans on BabyAI levels only
TINY = {"max_epochs": 1, "min_epoch_steps": 1, "perception_max_epochs": 1, "rounds": 1, "device": "cpu"}
"""Overrides applied where the learner's config has the field (``make_config`` rejects unknown ones)."""
NUM_ACTIONS = 15
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def tiny_config(learner, seed: int = 0):
    fields = {f.name for f in dataclasses.fields(learner.config_cls)}
    return make_config(learner.config_cls, {k: v for k, v in TINY.items() if k in fields}, seed)


def fit(name: str, task: str = TASK, variant: str = "base", seed: int = 0):
    """A freshly trained policy (``learner.fit`` with the tiny config)."""
    learner = get_learner(name)
    return learner.fit(list(demos(task, variant)), tiny_config(learner, seed), task=load_task(task, variant))


@cache
def trained(name: str, task: str = TASK, variant: str = "base"):
    """The seed-0 policy, shared by the tests that only read it."""
    return fit(name, task, variant)


def weights(policy) -> dict[str, torch.Tensor]:
    """Every tensor the policy's networks hold, by a flat name (empty for the expert)."""
    modules = {}
    for attr in ("net", "model", "perception"):
        module = getattr(policy, attr, None)
        if isinstance(module, nn.Module):
            modules[attr] = module
    operators = getattr(policy, "operators", None)
    if operators is not None:
        modules.update({f"op/{k}": v for k, v in operators.nets.items()})
    return {f"{m}.{k}": v for m, module in modules.items() for k, v in module.state_dict().items()}


def is_trainable(name: str) -> bool:
    return bool(weights(trained(name)))


class Recorder:
    """Wraps a policy for :func:`evaluate` and records every episode's actions.

    ``bind`` passes through; ``reset_many`` / ``act_many`` (lockstep evaluation) only with ``lockstep`` and when
    the policy has them, so ``lockstep=False`` makes :func:`evaluate` run the episodes one after another.
    """

    def __init__(self, policy, lockstep: bool = True) -> None:
        self.policy, self.episodes, self._slots = policy, [], []
        if lockstep and hasattr(policy, "act_many") and hasattr(policy, "reset_many"):
            self.reset_many, self.act_many = self._reset_many, self._act_many
        if hasattr(policy, "bind"):
            self.bind = policy.bind

    @property
    def actions(self) -> list:
        return [a for episode in self.episodes for a in episode]

    def reset(self, task=None) -> None:
        self.policy.reset(task)
        self._slots = [[]]
        self.episodes.extend(self._slots)

    def act(self, obs, info=None) -> int:
        action = self.policy.act(obs, info)
        self._slots[0].append(action)
        return action

    def _reset_many(self, task, count: int) -> None:
        self.policy.reset_many(task, count)
        self._slots = [[] for _ in range(count)]
        self.episodes.extend(self._slots)

    def _act_many(self, slots, observations, infos) -> list:
        actions = self.policy.act_many(slots, observations, infos)
        assert len(actions) == len(slots)
        for slot, action in zip(slots, actions, strict=True):
            self._slots[slot].append(action)
        return actions


def assert_legal(actions: list) -> None:
    assert actions, "the policy never acted"
    for a in actions:
        assert isinstance(a, int | np.integer) and not isinstance(a, bool), f"action {a!r} is not an int"
        assert 0 <= a < NUM_ACTIONS, f"illegal action {a!r}"


def rollout(policy, spec: TaskSpec, seed: int) -> list[int]:
    """The actions of one greedy episode."""
    env = HouseholdEnv(spec)
    if hasattr(policy, "bind"):
        policy.bind(env)
    obs, info = env.reset(seed=seed)
    policy.reset(spec)
    actions, done = [], False
    while not done:
        actions.append(policy.act(obs, info))
        obs, _, terminated, truncated, info = env.step(actions[-1])
        done = terminated or truncated
    env.close()
    return actions


# ------------------------------------------------------------------------------------------- every learner
@pytest.mark.parametrize("name", NAMES)
def test_learner_trains_and_acts_legally(name: str) -> None:
    recorder = Recorder(trained(name))
    summary = evaluate(recorder, TASK, "base", SUITE.eval_seeds(2))
    assert summary.episodes == 2 and 0.0 <= summary.success_rate <= 1.0
    assert len(recorder.actions) == sum(r.steps for r in summary.results)
    assert_legal(recorder.actions)
    if name == "expert":
        assert summary.success_rate == 1.0


@pytest.mark.parametrize("name", NAMES)
def test_compositional_train_on_one_package_act_on_three(name: str) -> None:
    policy = trained(name, "opening_packages", "n1")
    recorder = Recorder(policy)
    summary = evaluate(recorder, load_task("opening_packages", "n3"), "n3", SUITE.eval_seeds(2))
    assert summary.episodes == 2 and summary.variant == "n3"
    assert_legal(recorder.actions)


@pytest.mark.parametrize("name", NAMES)
def test_lockstep_evaluation_matches_one_episode_at_a_time(name: str) -> None:
    policy = trained(name)
    if not hasattr(policy, "act_many"):
        pytest.skip(f"{name} evaluates one episode at a time")
    for variant in ("base", "gen"):
        seeds = SUITE.eval_seeds(5)
        lockstep, sequential = Recorder(policy), Recorder(policy, lockstep=False)
        batched = evaluate(lockstep, TASK, variant, seeds, batch=3)  # a batch and a remainder
        single = evaluate(sequential, TASK, variant, seeds)
        assert lockstep.episodes == sequential.episodes
        fields = ("seed", "success", "steps", "goal_fraction", "success_step")
        assert [[getattr(r, f) for f in fields] for r in batched.results] == [
            [getattr(r, f) for f in fields] for r in single.results
        ]


@pytest.mark.parametrize("name", NAMES)
def test_save_load_round_trip_gives_identical_actions(name: str, tmp_path: Path) -> None:
    learner, policy = get_learner(name), trained(name)
    path = tmp_path / f"{name}.ckpt"
    learner.save(policy, path, {"task": TASK})
    loaded = learner.load(path)
    before, after = weights(policy), weights(loaded)
    assert before.keys() == after.keys()
    for key in before:
        assert torch.equal(before[key], after[key]), key
    for variant in ("base", "gen"):
        spec = load_task(TASK, variant)
        for seed in SUITE.eval_seeds(2):
            expected = rollout(policy, spec, seed)
            assert rollout(loaded, spec, seed) == expected, f"{variant} seed {seed}"
            assert_legal(expected)


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_weights_different_seed_different(name: str) -> None:
    if not is_trainable(name):
        pytest.skip(f"{name} has no weights")
    reference = weights(trained(name))
    again = weights(fit(name, seed=0))
    other = weights(fit(name, seed=1))
    assert reference.keys() == again.keys() == other.keys()
    assert all(torch.equal(reference[k], again[k]) for k in reference)
    assert any(not torch.equal(reference[k], other[k]) for k in reference)


# ------------------------------------------------------------------------------------------- registry
def test_unknown_learner_lists_the_valid_names() -> None:
    with pytest.raises(UnknownLearnerError) as excinfo:
        get_learner("no-such-method")
    message = str(excinfo.value)
    assert all(name in message for name in LEARNERS), message
    assert isinstance(excinfo.value, KeyError)
    assert set(LEARNERS) <= set(learner_names())


def test_unloadable_factory_is_an_unknown_learner() -> None:
    with pytest.raises(UnknownLearnerError, match="cannot load"):
        get_learner("no_such_module_xyz:Factory")


def test_module_factory_names_resolve(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.syspath_prepend(str(EXAMPLES))
    learner = get_learner("frequency_baseline:FrequencyLearner")
    assert learner.name == "frequency"
    policy = learner.fit(list(demos()), make_config(learner.config_cls, {}, 0), task=load_task(TASK))
    recorder = Recorder(policy)
    evaluate(recorder, TASK, "base", SUITE.eval_seeds(2))
    assert_legal(recorder.actions)
    learner.save(policy, tmp_path / "freq.json", {"task": TASK})
    loaded = learner.load(tmp_path / "freq.json")
    spec = load_task(TASK)
    assert rollout(loaded, spec, 7) == rollout(policy, spec, 7)


# ------------------------------------------------------------------------------------------- ABIL diagnostics
def test_grounding_accuracy_after_an_evaluation_with_facts() -> None:
    policy = trained("abil-bc")
    policy.pop_grounding_accuracy()  # forget anything earlier tests accumulated
    evaluate(policy, TASK, "base", SUITE.eval_seeds(2))
    value = policy.pop_grounding_accuracy()
    assert isinstance(value, float) and 0.0 <= value <= 1.0
    assert np.isnan(policy.pop_grounding_accuracy())  # the counters restart after each call
