"""The differences from the paper as config switches: each switch's field, our value and the paper's.

Every difference between this suite's learners and the paper's that a config can undo is one field of the
learners' configs, with our choice as its default (so a default config trains exactly as before the switch
existed) and the paper's as its other value (docs/paper_switches.md):

* ``inputs`` (every learner): ``engineered`` (:func:`~.features.row_features`: offsets to the agent, in its
  frame, faces-it and stands-on-it flags, walkable neighbours, the nearest doorway) or ``raw`` (what the
  paper's networks read: per item its category, state, absolute position and level, and the robot's position,
  direction and held item; nothing derived from the agent's position).
* ``recipe`` (every learner): ``converged`` (epochs with early stopping on held-out demonstrations, shuffled,
  the best epoch kept) or ``paper`` (:data:`PAPER_RECIPE`).
* ``action_set`` (BC and DT): ``all`` 15 primitives, or ``paper``, the task's subset
  (:func:`minibehavior_abil.paper.actions.paper_actions`).
* ``grounding`` (ABIL): ``spec`` (the knowledge base is grounded on the task variant's declared instances) or
  ``observed`` (on the instances the first observation shows: an item hidden in a closed container is unknown).

The horizon is not a learner switch: success at the paper's horizon is read from the same rollouts
(``paper_horizon_success``; why that suffices is in docs/paper_switches.md).

A switch at its default is left out of the learner config's canonical JSON (:func:`hashed_values`), so adding
a switch changes no cache key and no ``learner_config_hash`` of a default config.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

Inputs = Literal["engineered", "raw"]
Recipe = Literal["converged", "paper"]
ActionSet = Literal["all", "paper"]
Grounding = Literal["spec", "observed"]

SWITCHES: Mapping[str, tuple[str, str]] = MappingProxyType(
    {
        "inputs": ("engineered", "raw"),
        "recipe": ("converged", "paper"),
        "action_set": ("all", "paper"),
        "grounding": ("spec", "observed"),
    }
)
"""Switch field -> (ours, the default; the paper's)."""


@dataclass(frozen=True)
class PaperRecipe:
    """The paper's training recipe (reference study of its code, sections 5.1-5.4: BC, DT and both ABIL heads)."""

    epochs: int = 50
    """Fixed epochs, no early stopping; the final weights are kept (checkpoints every 10 epochs)."""
    lr: float = 5e-4
    """AdamW learning rate of its run scripts."""
    weight_decay: float = 5e-4
    batch_size: int = 32
    shuffle: bool = False
    """Minibatches are contiguous slices of the demonstrations in generation order."""
    holdout: float = 0.0
    """Its validation set (a tenth more demonstrations) was only printed, never used to choose: every
    demonstration is trained on."""


PAPER_RECIPE = PaperRecipe()


def hashed_values(values: Mapping[str, Any]) -> dict[str, Any]:
    """A learner config's values without the switches that are at their default (ours)."""
    return {k: v for k, v in values.items() if not (k in SWITCHES and v == SWITCHES[k][0])}


def paper_values(field_names: set[str] | frozenset[str]) -> dict[str, str]:
    """The paper's value of every switch among ``field_names`` (a config's fields)."""
    return {name: paper for name, (_, paper) in SWITCHES.items() if name in field_names}
