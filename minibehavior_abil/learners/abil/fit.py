"""How well a knowledge base explains demonstrations: the abduction's fit, before any training or evaluation.

For each demonstration, exact abduction (:func:`~.abduction.abduce`, the objective ABIL trains with) finds the
cheapest FSM path given per-step atom values and the demonstrated actions. With the *true* atoms (the
privileged labels stored with every expert demonstration) a correct knowledge base explains every expert
demonstration at cost zero: each step's atoms are a state of the FSM, and each change is an edge the
demonstrated action may fire, while the agent faces the operator's object. A wrong knowledge base leaves
demonstrations it explains only at a cost (the number of atoms it must get wrong, plus the facing penalty), or
not at all (no path from an initial to an accepting state fires its edges on the demonstrated actions).

:func:`knowledge_fit` is this knowledge-only check (privileged: a diagnostic, never a training signal);
:func:`explainable` is the label-free part (is there any consistent path?), which the learner may use.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from minibehavior_abil.learners.abil.abduction import (
    AbductionError,
    AbductionResult,
    abduce,
    cost_from_probabilities,
    edge_allowed_from_actions,
)
from minibehavior_abil.learners.abil.facing import step_facing_cost
from minibehavior_abil.learners.abil.symbolic import SymbolicModel

ZERO = 1e-9
"""A demonstration whose abduction costs less than this is explained exactly."""
TRUE_ATOMS = "true atoms (privileged labels of the expert demonstrations)"
"""What :func:`knowledge_fit` abduces from, for reports."""


@dataclass(frozen=True)
class KnowledgeFit:
    """Fit of one knowledge base on ``demos`` demonstrations.

    ``explained``: demonstrations abduced at cost zero; ``unexplainable``: demonstrations with no consistent
    path at all; ``mean_cost``: mean abduction cost over the others (the explainable ones; NaN if none).
    """

    demos: int
    explained: int
    unexplainable: int
    mean_cost: float
    atoms: str = TRUE_ATOMS

    @property
    def share_explained(self) -> float:
        """Share of demonstrations explained at cost zero (NaN without demonstrations)."""
        return self.explained / self.demos if self.demos else math.nan

    def diagnostics(self) -> dict[str, float]:
        """The fit as flat diagnostics (stored with a trained model and in leaderboard rows)."""
        return {
            "kb_fit_explained": self.share_explained,
            "kb_fit_mean_cost": self.mean_cost,
            "kb_fit_unexplainable": self.unexplainable / self.demos if self.demos else math.nan,
        }

    def summary(self) -> str:
        """One line for the command line."""
        cost = "n/a" if math.isnan(self.mean_cost) else f"{self.mean_cost:.3f}"
        return (
            f"explained at zero cost: {self.explained}/{self.demos} ({self.share_explained:.3f}); "
            f"mean cost {cost}; no consistent path: {self.unexplainable}/{self.demos}; atoms: {self.atoms}"
        )


def abduce_demonstration(
    probs: np.ndarray,
    episode: Any,
    model: SymbolicModel,
    facing_weight: float,
    with_prior: bool = True,
    firing_bonus: float = 0.0,
) -> AbductionResult:
    """Exact abduction of one demonstration given atom values ``probs`` (T + 1, A) (:func:`.abduction.abduce`).

    Evidence for where an edge fires: the demonstrated action must be one that completes its operator, and
    (softly, ``facing_weight``) the agent must face the operator's object. ``with_prior=False`` leaves out the
    domain's static prior (a learning regulariser that charges every true static atom, so with it no
    demonstration of a domain with static predicates costs zero). ``firing_bonus`` is subtracted from the cost
    of every edge fired on a step that evidences it (a completing action while the agent faces the operator's
    object): without it staying is free, so f's uninformative outputs of the first round pick the path with
    the fewest firings, and the next rounds learn those labels (thawing_frozen_food: 3 of 13 firings abduced).
    The fits report costs without it (zero means explained). Raises :class:`.abduction.AbductionError` if no path.
    """
    actions = np.asarray(episode.actions)
    cost = cost_from_probabilities(probs, model.truth, np.ones_like(model.truth))
    if with_prior:
        cost = cost + model.prior()[None, :]
    allowed = edge_allowed_from_actions(actions, model.edge_actions)
    obs = episode.observations
    edge_cost = None
    if facing_weight or firing_bonus:
        facing = step_facing_cost(model, obs, len(actions), 1.0)
        edge_cost = np.where(facing > 0, facing_weight, -firing_bonus)
    return abduce(cost, [tuple(e) for e in model.edges], allowed, model.initial, model.accepting, edge_cost)


def abduction_cost(
    probs: np.ndarray, episode: Any, model: SymbolicModel, facing_weight: float, with_prior: bool = True
) -> float:
    """The cost of the best FSM path for ``episode`` (see :func:`abduce_demonstration`); inf if none."""
    try:
        return abduce_demonstration(probs, episode, model, facing_weight, with_prior).total_cost
    except AbductionError:
        return math.inf


def true_atoms(episode, model: SymbolicModel) -> np.ndarray:
    """Privileged truth (T + 1, A) of the model's atoms from the episode's stored facts (oracle only)."""
    from minibehavior_abil.data.episode import str_to_fact

    rows = [model.atom_truth({str_to_fact(f) for f in facts}) for facts in episode.privileged["facts"]]
    return np.asarray(rows, dtype=np.float32)


def explainable(episode: Any, model: SymbolicModel) -> bool:
    """Whether any FSM path fires its edges on the demonstrated actions (label-free: no atoms are read)."""
    zeros = np.zeros((len(episode.actions) + 1, len(model.atoms)))
    return math.isfinite(abduction_cost(zeros, episode, model, 0.0))


def knowledge_fit(episodes: Sequence[Any], model: SymbolicModel, facing_weight: float = 1.0) -> KnowledgeFit:
    """Abduce every demonstration from its true atoms (privileged) and summarise the costs.

    The static prior is left out: the fit asks whether the knowledge base explains what the expert did, and a
    correct one explains every demonstration at zero cost in every domain.
    """
    costs = [
        abduction_cost(true_atoms(ep, model), ep, model, facing_weight, with_prior=False) for ep in episodes
    ]
    finite = [c for c in costs if math.isfinite(c)]
    return KnowledgeFit(
        demos=len(costs),
        explained=sum(c < ZERO for c in finite),
        unexplainable=len(costs) - len(finite),
        mean_cost=float(np.mean(finite)) if finite else math.nan,
    )


def usable_demonstrations(episodes: Sequence[Any], model: SymbolicModel) -> list[Any]:
    """The demonstrations some FSM path explains (:func:`explainable`); abduction cannot use the others."""
    return [ep for ep in episodes if explainable(ep, model)]


def fit_diagnostics(episodes: Sequence[Any], model: SymbolicModel, facing_weight: float) -> dict[str, float]:
    """:meth:`KnowledgeFit.diagnostics` of the demonstrations, or ``{}`` if they carry no true atoms."""
    if not episodes or not all("facts" in (getattr(ep, "privileged", None) or {}) for ep in episodes):
        return {}
    return knowledge_fit(episodes, model, facing_weight).diagnostics()
