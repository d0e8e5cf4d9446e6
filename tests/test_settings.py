"""Learner configs are checked with pydantic before any work starts (issue 9.5), for every registered learner."""

from __future__ import annotations

import dataclasses

import pytest

from minibehavior_abil.learners import get_learner, learner_names
from minibehavior_abil.learners.settings import validated_config
from minibehavior_abil.runner.configs import make_config
from minibehavior_abil.spec.suite import load_suite, suite_names

BAD_VALUES = [
    ("steps", 0),
    ("steps", -3),
    ("steps", 2.5),
    ("epochs", 0),
    ("batch_size", 0),
    ("rounds", 0),
    ("perception_steps", 0),
    ("lr", 0),
    ("lr", -1e-3),
    ("lr", "fast"),
    ("weight_decay", -0.1),
    ("dropout", 1.0),
    ("dropout", -0.5),
    ("d_model", 0),
    ("n_head", 0),
    ("num_categories", 10),
    ("device", "gpu"),
    ("device", "cuda:x"),
    ("layers", -1),
    ("max_epochs", 0),
    ("patience", 0),
    ("perception_max_epochs", 0),
    ("holdout", 1.0),
    ("holdout", -0.1),
]
CONFIGS = {name: get_learner(name).config_cls for name in learner_names()}
CASES = [
    (name, field, value)
    for name, cls in CONFIGS.items()
    for field, value in BAD_VALUES
    if field in {f.name for f in dataclasses.fields(cls)}
]


@pytest.mark.parametrize("name", list(CONFIGS))
def test_the_defaults_of_every_learner_pass(name):
    config = make_config(CONFIGS[name], {}, seed=2)
    assert getattr(config, "seed", 2) == 2


@pytest.mark.parametrize(("name", "field", "value"), CASES, ids=[f"{n}-{f}={v}" for n, f, v in CASES])
def test_out_of_range_values_are_refused_naming_the_field(name, field, value):
    cls = CONFIGS[name]
    with pytest.raises(ValueError) as info:
        make_config(cls, {field: value}, seed=0)
    assert str(info.value).startswith(f"{cls.__name__}.{field}={value!r}: "), str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name", list(CONFIGS))
def test_a_negative_learner_seed_is_refused(name):
    if "seed" not in {f.name for f in dataclasses.fields(CONFIGS[name])}:
        pytest.skip("no seed field")
    with pytest.raises(ValueError, match=r"\.seed=-1: "):
        make_config(CONFIGS[name], {}, seed=-1)


def test_an_int_is_a_valid_float_but_a_bool_is_not_a_number():
    cls = CONFIGS["bc"]
    assert validated_config(cls, {"lr": 1}).lr == 1
    with pytest.raises(ValueError, match="lr=True"):
        validated_config(cls, {"lr": True})


def test_cuda_is_refused_where_it_is_missing():
    import torch

    if torch.cuda.is_available():
        pytest.skip("this machine has CUDA")
    with pytest.raises(ValueError, match="CUDA is not available on this machine"):
        make_config(CONFIGS["bc"], {"device": "cuda"}, seed=0)


@pytest.mark.parametrize("suite", suite_names())
def test_every_preset_override_in_the_suites_passes(suite):
    for preset in load_suite(suite).presets.values():
        for method, overrides in preset.learners.items():
            make_config(get_learner(method).config_cls, dict(overrides), seed=0)
