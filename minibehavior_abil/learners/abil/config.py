"""ABIL's hyperparameters: one config per learner row, the operator head a validated ``Literal``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from minibehavior_abil.learners.abil.operators import HEADS
from minibehavior_abil.learners.base import LearnerConfig

Head = Literal["bc", "dt"]


@dataclass(frozen=True)
class AbilConfig(LearnerConfig):
    """Hyperparameters of ABIL (perception, abduction rounds, operator policies); the shared ones (widths,
    optimiser, the epoch budget of every operator head) are :class:`~minibehavior_abil.learners.base.LearnerConfig`'s."""

    head: Head = "bc"
    """Operator policy head: ``bc`` or ``dt`` (see ``operators.HEADS``)."""
    oracle: bool = False
    """Use the true atoms instead of perception (the ``abil-oracle`` diagnostic row)."""
    rounds: int = 3
    """Abduction rounds (abduce, then refit perception) per start."""
    max_rounds: int = 10
    """Rounds a start may go on past ``rounds`` while its held-out loss is above ``restart_loss`` and still
    falls by a tenth or more per round (laying_wood_floors, 100 demonstrations: 0.37 -> 0.13 -> 0.11 at round
    3 for seed 2)."""
    restarts: int = 3
    """Fresh perception starts tried after the first while the kept start failed: its last held-out loss is
    above ``restart_loss``, or its abduction leaves an operator the demonstrations carry out unexplained
    (:mod:`.coverage`). The start explaining the most operators, then with the lowest loss, is kept.
    Abduction from an untrained f can settle on labels that no f fits (laying_wood_floors, 100
    demonstrations: 2 of 6 seeds, grounding 0.49 and 0.84), or on self-consistent labels that skip an
    optional edge (collect_misplaced_items, 1,000 demonstrations, seed 1: ``open`` never fired, success 0.01)."""
    restart_loss: float = 0.05
    """Held-out perception loss (abduced labels of the held-out demonstrations) above which a start counts as
    failed: converged fits end at or below 0.036 on every task of both suites, failed groundings at 0.14-0.39."""
    facing_weight: float = 1.0
    """Abduction evidence: cost of an edge firing while the agent does not face the operator's object."""
    firing_bonus: float = 0.9
    """Abduction evidence: cost taken off an edge firing on a step that evidences it (its operator's completing
    action while the agent faces its object). Without it staying is free and an uninformed f abduces the path
    with the fewest firings; below 1 (one atom wrong for one step), so the true atoms' path stays the best."""
    forward_filter: bool = True
    """Run-time state filter never moves back past an observed effect (only descendants of its current best
    state stay possible). On by default: with 100 demonstrations it took Throw 1 -> 3 from 0.53 to 0.62 and
    changed no other measured task (Open 1 -> 3, sorting_books, making_tea, installing_a_printer, the oracle on
    collect_misplaced_items); off, a perception that later doubts an effect can send the agent back."""
    perception_max_epochs: int = 100
    """Epoch bound of each perception fit (one per round; early-stopped on the held-out demonstrations). At 30,
    perception still improved at the bound on 100 demonstrations (making_tea, sorting_books)."""
    layers: int = 0
    """Set-attention blocks in the operator heads' encoders (0: rows pooled without interacting, the argument
    rows read out directly; faster at the same validation success, ``benchmarks/config_ablation.py``)."""
    context: int = 10
    """DT head: timesteps per context window."""
    kb_perturbation: str = ""
    """Abduce and act with the task's KB perturbed by ``KIND:SEVERITY:SEED`` (``knowledge/_perturbations.yaml``;
    empty: the KB as written). The demonstrations still come from the expert with the correct KB."""

    def __post_init__(self) -> None:
        if self.head not in HEADS:
            raise ValueError(
                f"{type(self).__name__}.head must be one of {', '.join(HEADS)}, got {self.head!r}"
            )


@dataclass(frozen=True)
class AbilBCConfig(AbilConfig):
    """ABIL with behaviour-cloning operator heads (``abil-bc``)."""


@dataclass(frozen=True)
class AbilDTConfig(AbilConfig):
    """ABIL with Decision-Transformer operator heads (``abil-dt``)."""

    head: Head = "dt"
    lr: float = 1e-3
    batch_size: int = 64


@dataclass(frozen=True)
class AbilOracleConfig(AbilConfig):
    """ABIL with the true atoms in place of perception (diagnostic upper bound)."""

    oracle: bool = True
