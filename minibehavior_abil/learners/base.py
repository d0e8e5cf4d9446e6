"""The learner contract (what the runner and the evaluation may call), the shared config base, devices, seeding.

A *learner* turns demonstrations into a *policy*. :class:`Learner` and :class:`Policy` list every member the
runner (``jobs``), the evaluation and ``abil-bench train`` / ``eval`` use, required and optional; a plug-in is
checked against them when it is loaded (:func:`check_learner`, :func:`check_policy`), so a missing member is a
one-line error naming it instead of an ``AttributeError`` deep inside a run. :class:`LearnerConfig` holds the
fields every built-in learner's hyperparameters share (optimiser and the epoch budget of
:mod:`.fitting`). This module imports no torch: the evaluation and the runner read the contract cheaply.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import MISSING, dataclass, fields, is_dataclass
from pathlib import Path
from typing import Any, Protocol, TypeGuard, runtime_checkable

import numpy as np
from pydantic.dataclasses import dataclass as pydantic_dataclass

from minibehavior_abil.learners.settings import (
    STRICT,
    Categories,
    Count,
    Depth,
    Device,
    LearningRate,
    NonNegative,
    Share,
)
from minibehavior_abil.learners.switches import Inputs, Recipe


@dataclass(frozen=True)
class TrainingProgress:
    """One progress report of a running ``fit`` (after every optimisation step)."""

    stage: str
    """What is being trained, e.g. ``bc``, ``perception round 2``, ``operator pickup``."""
    epoch: int
    """The current epoch (from 1)."""
    max_epochs: int
    """The epoch bound of this stage (early stopping usually ends sooner)."""
    fraction: float
    """Share of the whole fit's epoch budget done, 0..1 (an upper bound of the remaining work)."""
    loss: float
    """Mean training loss of the current epoch so far."""
    heldout_loss: float
    """Held-out loss after the last finished epoch (NaN before the first)."""


ProgressFn = Callable[[TrainingProgress], None]
"""Called as ``progress(report)`` during training; learners that do not report simply never call it."""


class EpisodeLike(Protocol):
    """What learners read from a demonstration (``data.episode.Episode`` satisfies it).

    ``observations`` maps the observation keys (``objects``, ``mask``, ``agent``, ``carrying``, ``surroundings``,
    ``doors`` and optionally ``roles``) to arrays with one leading row per state (T or T + 1 rows); ``actions`` and
    ``rewards`` have T rows; ``seed`` is the environment seed the episode was recorded from.
    """

    observations: Mapping[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    seed: int


@runtime_checkable
class Policy(Protocol):
    """Acts in evaluation episodes. Required: ``reset`` and ``act``.

    Optional members (the evaluation and the runner use them when present, see :data:`OPTIONAL_POLICY_MEMBERS`):

    * ``reset_many(task, count)`` and ``act_many(slots, observations, infos)``: ``count`` episodes in lockstep,
      one batched forward pass per step for every running episode (both or neither).
    * ``bind(env)``: the policy acts on the simulator itself (the expert); it is then run one episode at a time.
    * ``pop_grounding_accuracy() -> float``: share of knowledge-base atoms perception got right since the last
      call, which resets the count (ABIL; fills the CSV column ``grounding_accuracy``).
    * ``pop_grounding_by_predicate() -> dict[str, float]``: the same per predicate (``abil-bench eval``).
    * ``diagnostics``: a JSON-like dict (training curves, abduction agreement) stored with the checkpoint.
    """

    def reset(self, task: Any | None = None) -> None:
        """Forget the episode history; ``task`` is the episode's TaskSpec (ABIL grounds its knowledge on it)."""
        ...

    def act(self, obs: dict, info: dict | None = None) -> int:
        """The primitive action for the observation dict of architecture.md section 3.2.

        ``info`` is the env's info dict; it holds privileged facts that only oracle and expert rows may read.
        """
        ...


@runtime_checkable
class BatchPolicy(Policy, Protocol):
    """A :class:`Policy` that also runs many episodes in lockstep."""

    def reset_many(self, task: Any | None, count: int) -> None:
        """Start ``count`` episodes of ``task`` (one task variant), evaluated together."""
        ...

    def act_many(
        self, slots: Sequence[int], observations: Sequence[dict], infos: Sequence[dict | None] | None
    ) -> list[int]:
        """One action for each running episode ``slots`` (indices into the ``reset_many`` episodes)."""
        ...


@runtime_checkable
class Learner(Protocol):
    """Turns demonstrations into a policy. Required: ``name``, ``config_cls``, ``fit``, ``save``, ``load``.

    Optional: ``needs_demos`` (default True; False skips generating demonstrations and ``fit`` gets ``[]``).
    """

    name: str
    config_cls: type
    """A dataclass of hyperparameters whose fields all have defaults (``--set`` overrides them)."""

    def fit(
        self,
        episodes: Sequence[EpisodeLike],
        config: Any,
        progress: ProgressFn | None = None,
        task: Any | None = None,
    ) -> Policy:
        """Train on ``episodes`` (of the TaskSpec ``task``) with a ``config_cls`` instance; return the policy."""
        ...

    def save(self, policy: Policy, path: str | Path, meta: Mapping[str, Any] | None = None) -> None:
        """Write the policy to the one file ``path`` (a ``Path`` whose folder exists; any format); ``meta`` is a
        JSON-like description of the training. The runner then seals the file (docs/custom_method.md)."""
        ...

    def load(self, path: str | Path) -> Policy:
        """The policy :meth:`save` wrote to ``path`` (possibly in another process or a later run)."""
        ...


REQUIRED_LEARNER_MEMBERS = ("name", "config_cls", "fit", "save", "load")
REQUIRED_POLICY_MEMBERS = ("reset", "act")
OPTIONAL_POLICY_MEMBERS = (
    "reset_many",
    "act_many",
    "bind",
    "pop_grounding_accuracy",
    "pop_grounding_by_predicate",
    "diagnostics",
)


class ContractError(TypeError):
    """A learner or policy lacks a member of the contract (the message names it)."""


def check_learner(learner: Any, label: str) -> Learner:
    """Return ``learner`` if it provides every required member, else raise :class:`ContractError`.

    ``label`` names it in the message (the ``--methods`` text). ``config_cls`` must be a dataclass whose fields
    all have defaults, and ``fit``, ``save``, ``load`` must be callable.
    """
    missing = [m for m in REQUIRED_LEARNER_MEMBERS if not hasattr(learner, m)]
    if missing:
        raise ContractError(
            f"method {label!r} is not a learner: it has no {', '.join(missing)} (see docs/custom_method.md)"
        )
    for member in ("fit", "save", "load"):
        if not callable(getattr(learner, member)):
            raise ContractError(f"method {label!r}: {member} must be a method")
    config_cls = learner.config_cls
    if not (isinstance(config_cls, type) and is_dataclass(config_cls)):
        raise ContractError(f"method {label!r}: config_cls must be a dataclass, got {config_cls!r}")
    required = [f.name for f in fields(config_cls) if f.default is MISSING and f.default_factory is MISSING]
    if required:
        raise ContractError(f"method {label!r}: config field(s) {', '.join(required)} need a default")
    return learner


def check_policy(policy: Any, label: str) -> Policy:
    """Return ``policy`` if it has ``reset`` and ``act`` (and both or neither of the lockstep pair)."""
    missing = [m for m in REQUIRED_POLICY_MEMBERS if not callable(getattr(policy, m, None))]
    if missing:
        raise ContractError(f"method {label!r}: its policy has no {', '.join(missing)} method")
    if hasattr(policy, "reset_many") != hasattr(policy, "act_many"):
        raise ContractError(f"method {label!r}: a policy with reset_many or act_many needs both")
    return policy


def runs_in_lockstep(policy: Policy) -> TypeGuard[BatchPolicy]:
    """True if the evaluation may run the policy's episodes together (lockstep members, no ``bind``)."""
    return isinstance(policy, BatchPolicy) and not hasattr(policy, "bind")


def needs_demos(learner: Learner) -> bool:
    """False for learners that declare ``needs_demos = False`` (the expert): no demonstrations are generated."""
    return bool(getattr(learner, "needs_demos", True))


def policy_diagnostics(policy: Policy) -> dict[str, Any]:
    """The policy's ``diagnostics`` dict (empty when it has none)."""
    return dict(getattr(policy, "diagnostics", None) or {})


def pop_grounding_accuracy(policy: Policy) -> float:
    """The policy's grounding accuracy since the last call (NaN for policies without perception)."""
    pop = getattr(policy, "pop_grounding_accuracy", None)
    return float(pop()) if pop is not None else float("nan")


@pydantic_dataclass(frozen=True, config=STRICT)
class LearnerConfig:
    """Fields every built-in learner's hyperparameters share: widths, optimiser, the epoch budget, seed, device.

    Training runs epochs over the demonstrations with early stopping on a held-out slice of them
    (:func:`.fitting.fit_epochs`): after every epoch the loss on the held-out episodes is measured, the best
    weights are kept, and training stops after ``patience`` epochs without improvement or at ``max_epochs``.
    """

    d_model: Count = 64
    """Width of the encoders and heads."""
    n_head: Count = 2
    """Attention heads; must divide ``d_model``."""
    num_categories: Categories = 128
    """Size of the category embedding table; must exceed every catalog category index."""
    lr: LearningRate = 2e-3
    """AdamW learning rate (suited to ``batch_size`` on CPU)."""
    weight_decay: NonNegative = 5e-4
    """AdamW weight decay on weight matrices."""
    batch_size: Count = 256
    """Samples per minibatch (each epoch visits every training sample once, in a seeded random order)."""
    max_epochs: Count = 100
    """Upper bound on epochs over the training demonstrations."""
    min_epoch_steps: Count = 40
    """An epoch is at least this many minibatches (reshuffled passes over the samples until reached), so that a
    small training set (a rare operator, 50 demonstrations) gets enough updates between two held-out checks; a
    set of more than ``min_epoch_steps * batch_size`` samples is visited exactly once per epoch."""
    max_epoch_steps: Count | None = None
    """If set, an epoch is at most this many minibatches (a fresh random subset of the samples each epoch), so
    that on a large training set the held-out loss is checked, and the patience counted, at least this often
    instead of once per full pass; ``max_epochs`` then bounds the number of such checks. None: full passes."""
    patience: Count = 6
    """Stop after this many epochs without a significant new best held-out loss (see ``min_improvement``)."""
    min_improvement: Share = 0.01
    """A new best held-out loss resets the patience only if it improves on the last such loss by this share of
    it: a loss creeping from 1e-4 to 0.9e-4 is converged (the best weights are still the ones kept)."""
    converged_loss: NonNegative = 1e-3
    """Stop as soon as the held-out loss (mean nats per sample) is at most this. A wrong arg-max costs at least
    ln 2, so then at most one held-out sample in 690 can be wrong and more epochs cannot improve held-out
    accuracy; a one-action operator head stops after its first epoch instead of ``patience`` more."""
    holdout: Share = 0.1
    """Share of the demonstration episodes held out for early stopping (at least one when there are two)."""
    seed: Depth = 0
    """Seeds the weight initialisation, the held-out split, minibatch order and dropout."""
    device: Device = "auto"
    """``auto`` (CUDA if available, else CPU), ``cpu`` or ``cuda[:i]``."""
    inputs: Inputs = "engineered"
    """What the networks read (a switch to the paper's, :mod:`.switches`): ``engineered``, per row its offsets
    to the agent (also in the agent's frame), faces-it and stands-on-it flags, and for the agent its walkable
    neighbours and nearest doorway; or ``raw``, what the paper's networks read (per row category, state bits,
    absolute position, level and footprint; the agent's position, direction and whether it holds something),
    nothing derived from the agent's position. ``engineered`` by default: the derived geometry is what lets a
    small network trained on 1,000 demonstrations navigate (``raw`` is there to measure by how much)."""
    recipe: Recipe = "converged"
    """How the networks are trained (a switch to the paper's, :mod:`.switches`): ``converged``, the epoch
    budget above (early stopping on held-out demonstrations, shuffled minibatches, the best epoch kept); or
    ``paper``, the paper's (:data:`.switches.PAPER_RECIPE`: 50 epochs over every demonstration in order, AdamW
    lr 5e-4, weight decay 5e-4, batch 32, the final weights kept; the fields above are then ignored).
    ``converged`` by default: a budget that follows the data, so no learner is judged under- or over-trained."""
