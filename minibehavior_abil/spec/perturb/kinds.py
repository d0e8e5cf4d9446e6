"""Perturbation kinds as data (``knowledge/_perturbations.yaml``) and the ``KIND:SEVERITY:SEED`` reference.

A *kind* names one generic operation of :mod:`minibehavior_abil.spec.perturb.operations` and its parameters; a
:class:`Perturbation` asks for ``severity`` operations of one kind, drawn from ``seed``. Applying it is
:func:`minibehavior_abil.spec.perturb.apply.perturb_knowledge`. Format: docs/knowledge_robustness.md.

>>> Perturbation.parse("drop_edge:2:0")
Perturbation(kind='drop_edge', severity=2, seed=0)
>>> Perturbation.parse("drop_edge:2:0").label
'drop_edge:2:0'
>>> sorted(load_kinds().kinds)[:2]
['drop_condition_atom', 'drop_edge']
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import knowledge_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.yamlio import load_yaml

KINDS_FILE = "_perturbations.yaml"
"""The kinds file's name inside ``knowledge/``."""
PERTURBATION_LOG = "kb_perturbations.csv"
"""The record of a run's planned perturbations (applied, or why impossible), next to the leaderboard CSV."""


class _KindModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    description: str = ""
    operation: str
    params: dict[str, Any] = Field(default_factory=dict)


class _KindsModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    max_draws: int = Field(default=24, ge=1)
    kinds: dict[str, _KindModel] = Field(min_length=1)


@dataclass(frozen=True)
class Kind:
    """One perturbation kind: a generic ``operation`` with its ``params``."""

    name: str
    description: str
    operation: str
    params: MappingProxyType


@dataclass(frozen=True)
class Kinds:
    """Every kind of the kinds file, and how many draws an operation may try before giving up."""

    path: str
    max_draws: int
    kinds: MappingProxyType

    def get(self, name: str) -> Kind:
        """The kind ``name``; an unknown name raises a :class:`SpecError` listing the kinds."""
        if name not in self.kinds:
            raise SpecError(self.path, f"unknown perturbation kind {name!r}", key="kinds", choices=self.kinds)
        return self.kinds[name]


@dataclass(frozen=True)
class Perturbation:
    """``severity`` operations of ``kind``, drawn deterministically from ``seed``."""

    kind: str
    severity: int
    seed: int

    @property
    def label(self) -> str:
        """``KIND:SEVERITY:SEED``, the form of ``--perturb`` options, configs and cache keys."""
        return f"{self.kind}:{self.severity}:{self.seed}"

    @classmethod
    def parse(cls, text: str) -> Perturbation:
        """Parse ``KIND:SEVERITY:SEED`` (``KIND:SEVERITY`` means seed 0); raises ``ValueError``."""
        parts = text.strip().split(":")
        if len(parts) not in (2, 3) or not parts[0]:
            raise ValueError(f"a perturbation is KIND:SEVERITY:SEED (e.g. drop_edge:1:0), got {text!r}")
        try:
            severity, seed = int(parts[1]), int(parts[2]) if len(parts) == 3 else 0
        except ValueError:
            raise ValueError(f"severity and seed of a perturbation are integers, got {text!r}") from None
        if severity < 1 or seed < 0:
            raise ValueError(f"a perturbation needs severity >= 1 and seed >= 0, got {text!r}")
        return cls(parts[0], severity, seed)


def parse_kinds_file(path: str | Path, text: str | None = None) -> Kinds:
    """Parse and validate a kinds file; every operation must be one of the generic operations."""
    from minibehavior_abil.spec.perturb.operations import OPERATIONS

    data, lines = load_yaml(path, text)
    model = validate_model(_KindsModel, data, path, lines)
    kinds = {}
    for name, kind in model.kinds.items():
        where = ("kinds", name, "operation")
        if kind.operation not in OPERATIONS:
            raise SpecError(
                path,
                f"unknown operation {kind.operation!r}",
                key=".".join(where),
                line=lines.line(where),
                choices=OPERATIONS,
            )
        problem = OPERATIONS[kind.operation].check_params(kind.params)
        if problem:
            where = ("kinds", name, "params")
            raise SpecError(path, problem, key=".".join(where), line=lines.line(where))
        kinds[name] = Kind(name, kind.description, kind.operation, MappingProxyType(dict(kind.params)))
    return Kinds(str(path), model.max_draws, MappingProxyType(kinds))


@lru_cache(maxsize=4)
def load_kinds(path: str | None = None) -> Kinds:
    """The kinds of ``knowledge/_perturbations.yaml`` (or of ``path``), cached."""
    return parse_kinds_file(Path(path) if path else knowledge_dir() / KINDS_FILE)
