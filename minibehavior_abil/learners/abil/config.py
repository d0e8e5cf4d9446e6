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
    optimiser, the epoch budget of every operator head) are :class:`~minibehavior_abil.learners.base.LearnerConfig`'s.

    The runs behind the defaults are in benchmarks/README.md, "Why the ABIL defaults are what they are".
    """

    head: Head = "bc"
    """Operator policy head: ``bc`` or ``dt`` (see ``operators.HEADS``)."""
    oracle: bool = False
    """Use the true atoms instead of perception (the ``abil-oracle`` diagnostic row)."""
    rounds: int = 3
    """Abduction rounds (abduce, then refit perception) per start."""
    max_rounds: int = 10
    """Rounds a start may have in all: past ``rounds`` it goes on while its held-out loss is above
    ``restart_loss`` and still falls by a tenth or more per round. Why: a grounding that converges slowly is
    then given the rounds it needs instead of being judged failed at ``rounds``; 10 bounds what a loss that
    creeps down can cost."""
    restarts: int = 3
    """Fresh perception starts tried after the first while the kept start failed: its last held-out loss is
    above ``restart_loss``, or its abduction leaves an operator the demonstrations carry out unexplained
    (:mod:`.coverage`). The start explaining the most operators, then with the lowest loss, is kept. Why:
    abduction from an untrained f can settle on labels that no f fits, or on self-consistent labels that skip
    an optional edge, and a fresh start (other initial weights) usually does not; a start that converges ends
    the search, so the restarts cost nothing on the usual fit, and 3 make a failure in every start rare."""
    restart_loss: float = 0.05
    """Held-out perception loss (mean binary cross-entropy on the abduced labels of the held-out training
    demonstrations) above which a start counts as failed. Why 0.05: it lies in the gap between the losses of
    converged fits and of failed groundings, which are several times apart on every task of both suites."""
    facing_weight: float = 1.0
    """Abduction evidence: cost of an edge firing while the agent does not face the operator's object."""
    firing_bonus: float = 0.9
    """Abduction evidence: cost taken off an edge firing on a step that evidences it (its operator's completing
    action while the agent faces its object). Without it staying is free and an uninformed f abduces the path
    with the fewest firings; below 1 (one atom wrong for one step), so the true atoms' path stays the best."""
    forward_filter: bool = True
    """Whether the run-time state filter never moves back past an observed effect (only descendants of its
    current best state stay possible). Off, a perception that later doubts an effect it saw can send the agent
    back to redo it. On by default: where it changed success it raised it, and elsewhere it changed nothing."""
    perception_max_epochs: int = 100
    """Epoch bound of each perception fit (one per round; early stopping on the held-out demonstrations
    usually ends it sooner). 100, the heads' ``max_epochs``: a tighter bound cut fits that were still
    improving."""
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
