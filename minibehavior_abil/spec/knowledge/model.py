"""The records of a knowledge base: the YAML schema (pydantic, strict) and the validated frozen dataclasses.

Parsing and validation live in :mod:`minibehavior_abil.spec.knowledge.parse`; the format is in docs/knowledge.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.domain import Domain
from minibehavior_abil.spec.knowledge.operators import Execute
from minibehavior_abil.spec.knowledge.syntax import Param
from minibehavior_abil.spec.yamlio import LineMap


class OperatorUseModel(BaseModel):
    """``operators.<name>`` of a KB file: restrict the operator's actions for this task."""

    model_config = ConfigDict(extra="forbid")

    actions: list[str] = Field(min_length=1)


class EdgeModel(BaseModel):
    """One entry of ``edges``."""

    model_config = ConfigDict(extra="forbid")

    from_: str = Field(alias="from")
    to: str | list[str]
    operator: str
    args: str
    if_: str | None = Field(default=None, alias="if")
    add: str | list[str] | None = None
    del_: str | list[str] | None = Field(default=None, alias="del")
    description: str = ""


class KnowledgeModel(BaseModel):
    """A KB file at the top level."""

    model_config = ConfigDict(extra="forbid")

    task: str
    description: str = ""
    provenance: str = ""
    predicates: list[str] = Field(min_length=1)
    operators: dict[str, OperatorUseModel] = Field(default_factory=dict)
    nodes: dict[str, str] = Field(min_length=1)
    init: list[str] = Field(default_factory=list)
    initial: str
    accepting: list[str] = Field(min_length=1)
    edges: list[EdgeModel] = Field(min_length=1)


@dataclass(frozen=True)
class Template:
    """A tracked predicate template: ``(ontop ?b - book ?s - shelf)`` grounds to one atom per binding."""

    pred: str
    params: tuple[Param, ...]
    text: str


@dataclass(frozen=True)
class Edge:
    """One lifted FSM edge; ``args`` are the operator's arguments, then any auxiliary variables.

    ``pre``, ``add`` and ``delete`` are the operator's, renamed to the edge's variables, plus the edge's own
    extra effects; ``effect_actions`` are action indices (the domain's, restricted by the task's ``operators``).
    """

    index: int
    source: str
    targets: tuple[str, ...]
    operator: str
    args: tuple[Param, ...]
    arity: int
    guard: logic.Expr | None
    pre: logic.Expr | None
    add: tuple[logic.Atom, ...]
    delete: tuple[logic.Atom, ...]
    execute: Execute
    actions: tuple[int, ...]
    effect_actions: tuple[int, ...]
    description: str = ""


@dataclass(frozen=True)
class KnowledgeBase:
    """A validated knowledge base (lifted; ground it with :func:`minibehavior_abil.spec.fsm.machine.ground_fsm`)."""

    task: str
    path: str
    description: str
    predicates: tuple[Template, ...]
    nodes: tuple[tuple[str, logic.Expr], ...]
    initial: str
    accepting: tuple[str, ...]
    edges: tuple[Edge, ...]
    domain: Domain
    lines: LineMap
    init: tuple[logic.Expr, ...] = ()
    """Conditions every initial state satisfies (``init:`` formulas); states violating one are not initial."""

    @property
    def node_names(self) -> tuple[str, ...]:
        """Node names in file (classification) order."""
        return tuple(name for name, _ in self.nodes)

    def fail(self, message: str, path: tuple = (), choices=None) -> SpecError:
        """A :class:`SpecError` about this file at the YAML ``path`` (e.g. ``("edges", 2, "to")``)."""
        key = ".".join(str(p) for p in path) or None
        return SpecError(
            self.path, message, key=key, line=self.lines.line(path) if path else None, choices=choices
        )
