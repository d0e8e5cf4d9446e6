"""Learners by name: ``get_learner("bc")``. Imports are lazy, so listing names never imports torch.

A learner follows :class:`~minibehavior_abil.learners.base.Learner`: ``name``, ``config_cls`` (a dataclass of
documented hyperparameters), ``fit(episodes, config, progress=None, task=None) -> Policy``,
``save(policy, path, meta)`` and ``load(path) -> Policy``. Methods outside this package plug in as
``package.module:factory`` (a callable returning such an object) or through the ``minibehavior_abil.learners``
entry-point group; see docs/custom_method.md. Every learner is checked against the contract when it is loaded
(:func:`~minibehavior_abil.learners.base.check_learner`), so a missing member is named up front.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from importlib.metadata import entry_points
from typing import Any

from minibehavior_abil.learners.base import Learner, check_learner

LEARNERS: dict[str, str] = {
    "bc": "minibehavior_abil.learners.bc:BCLearner",
    "dt": "minibehavior_abil.learners.dt:DTLearner",
    "abil-bc": "minibehavior_abil.learners.abil.agent:AbilBCLearner",
    "abil-dt": "minibehavior_abil.learners.abil.agent:AbilDTLearner",
    "abil-oracle": "minibehavior_abil.learners.abil.agent:AbilOracleLearner",
    "expert": "minibehavior_abil.experts.expert:ExpertLearner",
    "bot": "minibehavior_abil.babyai.expert:BotLearner",
}
ENTRY_POINT_GROUP = "minibehavior_abil.learners"
SUITE_ONLY: dict[str, tuple[str, ...]] = {"bot": ("babyai",)}
"""Registered methods that serve only some suites (an expert that plans on one suite's simulator); every other
method serves every suite."""


def serves(name: str, suite: str) -> bool:
    """Whether the registered method ``name`` can run on ``suite``'s environments."""
    return suite in SUITE_ONLY.get(name, (suite,))


class UnknownLearnerError(KeyError):
    """The name is neither registered, an installed entry point, nor an importable ``module:factory``."""

    def __str__(self) -> str:
        return str(self.args[0])


def learner_names() -> list[str]:
    """Built-in names plus installed entry points."""
    plugins = [ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)]
    return [*LEARNERS, *sorted(set(plugins) - set(LEARNERS))]


def _load_target(target: str) -> Any:
    module_name, _, attr = target.partition(":")
    module = importlib.import_module(module_name)
    return getattr(module, attr)


def get_learner(name: str) -> Learner:
    """The learner called ``name``, or built by the factory ``package.module:attr``, checked against the contract.

    Raises:
        UnknownLearnerError: with the valid choices.
        ContractError: the object lacks a member of :class:`~minibehavior_abil.learners.base.Learner` (named).
    """
    return check_learner(learner_factory(name)(), name)


def learner_factory(name: str) -> Callable[[], Any]:
    """The callable that builds the learner called ``name`` (a class of this package, an entry point's
    target or ``package.module:attr``): what a job's cache key reads the method's code from.

    Raises:
        UnknownLearnerError: with the valid choices.
    """
    if name in LEARNERS:
        return _load_target(LEARNERS[name])
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name == name:
            return ep.load()
    if ":" in name:
        try:
            return _load_target(name)
        except (ImportError, AttributeError) as exc:
            raise UnknownLearnerError(f"cannot load method {name!r}: {exc}") from None
    raise UnknownLearnerError(
        f"unknown method {name!r}; valid choices: {', '.join(learner_names())}, or package.module:factory"
    )
