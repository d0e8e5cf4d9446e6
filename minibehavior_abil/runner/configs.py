"""Learner configs of jobs: the config dataclass with a job's overrides, each value checked.

A bad method or value fails in the parent before any work starts (:func:`check_overrides`), with one line.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from minibehavior_abil.runner.keys import learner_config
from minibehavior_abil.spec.errors import SpecError

if TYPE_CHECKING:
    from minibehavior_abil.runner.jobs import Job


def parse_value(text: str) -> Any:
    """An override value as written on a command line (``--set METHOD.FIELD=VALUE``): JSON when it parses
    (numbers, booleans, lists), else the string itself; :func:`make_config` then checks it against the field."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def make_config(config_cls: type, overrides: dict[str, Any], seed: int) -> Any:
    """The learner's dataclass config with overrides applied, every value checked (type and range).

    Unknown fields, values of the wrong type or out of the range the field declares
    (:func:`minibehavior_abil.learners.settings.validated_config`), a negative ``seed`` and a ``seed``
    override (the learner seed also picks the demonstrations, so it comes from ``seed``) raise ``ValueError``.
    """
    from minibehavior_abil.learners.settings import validated_config

    if "seed" in overrides:
        raise ValueError("seed is the learner seed (abil-bench run --seeds, train --seed), not a --set field")
    values = dict(overrides)
    if "seed" in {f.name for f in dataclasses.fields(config_cls)}:
        if seed < 0:  # a learner seed, whatever bounds the config declares (a plug-in's may declare none)
            raise ValueError(f"{config_cls.__name__}.seed={seed!r}: a learner seed is at least 0")
        values["seed"] = seed
    return validated_config(config_cls, values)


def checked_learner_config(method: str, overrides: dict[str, Any]) -> str:
    """The method's effective learner config (canonical JSON), checked; a bad method or value is a SpecError."""
    from minibehavior_abil.learners import UnknownLearnerError, get_learner, learner_names
    from minibehavior_abil.learners.base import ContractError

    try:
        learner = get_learner(method)
    except (UnknownLearnerError, ContractError, ImportError, AttributeError) as exc:  # a broken plug-in
        named = isinstance(exc, (UnknownLearnerError, ContractError))
        text = str(exc) if named else f"cannot load method {method!r}: {exc}"
        raise SpecError("--methods", text, choices=[*learner_names(), "package.module:factory"]) from None
    try:
        return learner_config(make_config(learner.config_cls, dict(overrides), 0))
    except (ValueError, TypeError) as exc:
        raise SpecError("--set", f"{method}: {exc}") from None


def check_overrides(jobs: Sequence[Job]) -> None:
    """Build every job's learner config once in the parent, so a bad ``--set`` fails before any work starts.

    :func:`~minibehavior_abil.runner.plan.plan_jobs` already does this for the jobs it plans; this checks jobs
    built some other way.

    Raises:
        SpecError: an unknown method or config field, naming the valid choices.
    """
    for method, overrides in sorted(
        {(job.method, tuple(sorted(job.learner_overrides().items()))) for job in jobs}
    ):
        checked_learner_config(method, dict(overrides))
