"""How a suite's split is run, beyond its tasks and variants: its own methods, knowledge perturbations, named
learner-config variants, and whether it runs only when named (the ``kb_robustness`` split;
docs/knowledge_robustness.md; the ``paper_ledger`` split's ``configs``, docs/paper_switches.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.yamlio import LineMap


class PerturbationsModel(BaseModel):
    """A split's ``perturbations`` key: knowledge perturbation kinds (default: all) and severities."""

    model_config = ConfigDict(extra="forbid")

    kinds: list[str] | None = None
    severities: list[int] = Field(default_factory=lambda: [1], min_length=1)


@dataclass(frozen=True)
class SplitPlan:
    """How a split is run: its ``methods`` (``None``: the run's), the knowledge perturbations
    (``kinds`` x ``severities``; each learner seed is also the perturbation seed) and whether it runs only
    when named (``on_request``: ``--splits`` or the preset's ``splits``), and its named config variants."""

    methods: tuple[str, ...] | None = None
    kinds: tuple[str, ...] = ()
    severities: tuple[int, ...] = ()
    on_request: bool = False
    configs: tuple[tuple[str, tuple[tuple[str, Any], ...]], ...] = ()
    """Named learner-config variants, ``(label, ((field, value), ...))`` in file order: every method of the split
    is trained once per variant, with the variant's fields that its config has (a variant none of whose
    fields the method has is the same training as the empty one, so it is not run again for that method).
    Empty: the learners' configs as they are."""


def split_plan(name: str, model: Any, methods: list[str], file: str, lines: LineMap) -> SplitPlan:
    """A split's methods and perturbations (``model``: its parsed ``splits.<name>`` entry), checked against the
    suite's methods and the perturbation kinds."""
    for method in model.methods or ():
        if method not in methods:
            raise SpecError(
                file,
                f"unknown method {method!r}",
                key=f"splits.{name}.methods",
                line=lines.line(("splits", name, "methods")),
                choices=methods,
            )
    kinds: tuple[str, ...] = ()
    severities: tuple[int, ...] = ()
    if model.perturbations is not None:
        from minibehavior_abil.spec.perturb.kinds import load_kinds

        known = load_kinds().kinds
        kinds = tuple(model.perturbations.kinds or known)
        for kind in kinds:
            if kind not in known:
                raise SpecError(
                    file,
                    f"unknown perturbation kind {kind!r}",
                    key=f"splits.{name}.perturbations",
                    line=lines.line(("splits", name, "perturbations")),
                    choices=known,
                )
        severities = tuple(model.perturbations.severities)
        if min(severities) < 1:
            raise SpecError(
                file,
                "perturbation severities are >= 1",
                key=f"splits.{name}.perturbations",
                line=lines.line(("splits", name, "perturbations")),
            )
    methods_of = tuple(model.methods) if model.methods else None
    configs = tuple(
        (label, tuple(sorted(values.items())))
        for label, values in (getattr(model, "configs", None) or {}).items()
    )
    return SplitPlan(methods_of, kinds, severities, model.on_request, configs)
