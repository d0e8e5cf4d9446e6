"""The schema of suite files (``tasks/suites/<name>.yaml``): pydantic models, strict (unknown keys refused).

:mod:`minibehavior_abil.spec.suite` validates files against these and builds the
:class:`~minibehavior_abil.spec.suite_model.Suite` the runner reads.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN
from minibehavior_abil.spec.split_plan import PerturbationsModel


class SplitModel(BaseModel):
    """A ``splits.<name>`` entry: which tasks, the variant to train on and the variants to evaluate on."""

    model_config = ConfigDict(extra="forbid")

    description: str = ""
    tasks: list[str] | None = None
    train: str | dict[str, str]
    eval: list[str] | dict[str, list[str]]
    methods: list[str] | None = None
    perturbations: PerturbationsModel | None = None
    on_request: bool = False
    demos: list[int] | None = Field(default=None, min_length=1)
    configs: dict[str, dict[str, Any]] | None = Field(default=None, min_length=1)


class SeedsModel(BaseModel):
    """The ``seeds`` entry: the first demonstration seed, its stride per learner seed, the first eval seed."""

    model_config = ConfigDict(extra="forbid")

    demos: int = Field(ge=0)
    stride: int = Field(ge=1)
    eval: int = Field(ge=0)


class PresetModel(BaseModel):
    """A ``presets.<name>`` entry: a budget and the selection it runs."""

    model_config = ConfigDict(extra="forbid")

    description: str = ""
    demos: int = Field(ge=1)
    eval_episodes: int = Field(ge=1)
    seeds: list[int] = Field(min_length=1)
    tasks: list[str] | None = None
    methods: list[str] | None = None
    splits: list[str] | None = None
    learners: dict[str, dict[str, Any]] = Field(default_factory=dict)
    minutes: float | None = Field(default=None, gt=0)


class SuiteModel(BaseModel):
    """A whole suite file."""

    model_config = ConfigDict(extra="forbid")

    suite: str
    domain: str = DEFAULT_DOMAIN
    version: int = Field(ge=0)
    description: str = ""
    tasks: list[str] = Field(min_length=1)
    splits: dict[str, SplitModel] = Field(min_length=1)
    methods: list[str] = Field(min_length=1)
    diagnostics: list[str] = Field(default_factory=list)
    seeds: SeedsModel
    presets: dict[str, PresetModel] = Field(min_length=1)
    protocol: str | None = None
