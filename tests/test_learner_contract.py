"""The learner contract: plug-ins are checked when loaded, and the ABIL head is validated at config time."""

from __future__ import annotations

import dataclasses
import typing

import pytest

from minibehavior_abil.learners import LEARNERS, get_learner
from minibehavior_abil.learners.abil.agent import AbilConfig, AbilDTConfig, Head
from minibehavior_abil.learners.abil.operators import HEADS
from minibehavior_abil.learners.base import ContractError, Learner, check_learner, check_policy
from minibehavior_abil.runner.configs import make_config

PLUGIN = """
from dataclasses import dataclass


@dataclass(frozen=True)
class Config:
    seed: int = 0


class NoSave:
    name = "nosave"
    config_cls = Config

    def fit(self, episodes, config, progress=None, task=None):
        return None

    def load(self, path):
        return None


class NoDefault(NoSave):
    @dataclass(frozen=True)
    class config_cls:
        width: int

    def save(self, policy, path, meta=None):
        pass
"""


@pytest.fixture
def plugin_module(tmp_path, monkeypatch):
    (tmp_path / "contract_plugin.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    return "contract_plugin"


@pytest.mark.parametrize("name", list(LEARNERS))
def test_every_builtin_learner_satisfies_the_contract(name: str) -> None:
    learner = get_learner(name)
    assert isinstance(learner, Learner)


def test_a_plugin_without_save_is_named(plugin_module: str) -> None:
    with pytest.raises(ContractError, match=r"'contract_plugin:NoSave' is not a learner: it has no save"):
        get_learner(f"{plugin_module}:NoSave")


def test_a_config_field_without_default_is_named(plugin_module: str) -> None:
    with pytest.raises(ContractError, match="config field.*width.*need a default"):
        get_learner(f"{plugin_module}:NoDefault")


def test_policies_need_reset_act_and_both_lockstep_members() -> None:
    class Acts:
        def reset(self, task=None): ...

        def act(self, obs, info=None):
            return 0

    class HalfLockstep(Acts):
        def act_many(self, slots, observations, infos):
            return []

    assert check_policy(Acts(), "x") is not None
    with pytest.raises(ContractError, match="has no reset, act method"):
        check_policy(object(), "x")
    with pytest.raises(ContractError, match="needs both"):
        check_policy(HalfLockstep(), "x")
    with pytest.raises(ContractError, match="dataclass"):
        check_learner(
            type("L", (), {"name": "l", "config_cls": int, "fit": print, "save": print, "load": print})(), "l"
        )


def test_the_abil_head_is_validated_when_the_config_is_built() -> None:
    assert AbilDTConfig().head == "dt" and AbilConfig().head == "bc"
    assert set(typing.get_args(Head)) == set(HEADS)
    with pytest.raises(ValueError, match=r"head\n  Input should be 'bc' or 'dt'"):
        AbilConfig(head="gpt")
    with pytest.raises(ValueError, match=r"AbilConfig.head='transformer': Input should be 'bc' or 'dt'"):
        make_config(AbilConfig, {"head": "transformer"}, 0)  # --set abil-bc.head=transformer
    assert dataclasses.replace(AbilConfig(), head="dt").head == "dt"
