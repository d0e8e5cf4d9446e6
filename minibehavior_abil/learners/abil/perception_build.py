"""Building ABIL's perception network: its vocabulary (what the knowledge base's domain sizes it by) and the
network itself from an ABIL config."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import torch

from minibehavior_abil.learners.abil.perception import PerceptionConfig, PerceptionNet
from minibehavior_abil.learners.abil.symbolic import PREDICATES, SymbolicModel
from minibehavior_abil.learners.base import LearnerConfig
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY


@dataclass(frozen=True)
class PerceptionVocabulary:
    """What a perception net's heads are sized by; the knowledge base's domain decides it
    (:meth:`of`), the default is Mini-BEHAVIOR's."""

    arity: tuple[int, ...] | None = None
    """Arity (0, 1 or 2) of every predicate, by predicate index (``None``: Mini-BEHAVIOR's predicates)."""
    same_category: bool = False
    """Whether the pair head reads a same-category column (BabyAI's description rows)."""
    static: tuple[int, ...] = ()
    """Indices of the predicates fixed for a whole episode (read from categories only)."""
    category_factors: tuple[tuple[int, ...], ...] = ()
    """Per factor shared across categories (BabyAI: colour, kind), its value per category index."""

    @classmethod
    def of(cls, model: SymbolicModel) -> PerceptionVocabulary:
        """The vocabulary of ``model``'s domain."""
        static = tuple(i for i, p in enumerate(model.predicates) if p in model.static_predicates)
        factors = tuple(tuple(int(v) for v in f) for f in model.category_factors)
        return cls(tuple(model.predicate_arity), bool(model.same_category), static, factors)

    def to_meta(self) -> dict[str, Any]:
        """JSON-like checkpoint metadata (the keys checkpoints have always used)."""
        return {
            "predicate_arity": list(self.arity) if self.arity else None,
            "same_category": self.same_category,
            "static_indices": list(self.static),
            "category_factors": [list(f) for f in self.category_factors],
        }

    @classmethod
    def from_meta(cls, meta: Mapping[str, Any]) -> PerceptionVocabulary:
        """The vocabulary :meth:`to_meta` wrote (missing keys: the defaults, as older checkpoints have)."""
        arity = meta.get("predicate_arity")
        return cls(
            tuple(arity) if arity else None,
            bool(meta.get("same_category", False)),
            tuple(meta.get("static_indices") or ()),
            tuple(tuple(f) for f in meta.get("category_factors") or ()),
        )


def make_perception(
    config, device: torch.device | str, vocabulary: PerceptionVocabulary = PerceptionVocabulary()
) -> PerceptionNet:
    """A perception net sized by the ABIL config (its budget: ``perception_max_epochs`` per round) and the
    ``vocabulary`` (one head column per predicate, the pair head's category columns, the static predicates)."""
    shared = {f.name: getattr(config, f.name) for f in dataclasses.fields(LearnerConfig)}
    cfg = PerceptionConfig(**{**shared, "max_epochs": config.perception_max_epochs, "device": str(device)})
    v = vocabulary
    arity = [PREDICATE_ARITY[p] for p in PREDICATES] if v.arity is None else list(v.arity)
    net = PerceptionNet(
        cfg, arity, same_category=v.same_category, static=v.static, category_factors=v.category_factors
    )
    return net.to(device)
