"""Training budgets that follow the data: epochs with early stopping on held-out demonstrations.

Every built-in learner trains through :func:`fit_epochs` (the minGPT ``trainer.py`` idea: it knows nothing about
the model; it gets a training set, a held-out set and a loss). One epoch visits every training sample once in a
seeded random order. After each epoch the loss on the held-out set is measured; the weights of the best epoch
are kept, training stops after ``patience`` epochs without improvement, once the held-out loss is at most
``converged_loss`` (nothing left to learn) or at ``max_epochs``, and the best weights
are restored. :func:`holdout_split` picks the held-out episodes among the *training demonstrations* (their
seeds are demonstration seeds, which the suite keeps apart from every evaluation seed), so nothing is ever
tuned on an evaluation episode. The per-epoch losses are returned as a :class:`TrainingCurve`, stored with the
checkpoint. Under ``recipe="paper"`` (:func:`training_config`) the loop is the paper's instead: a fixed number
of epochs over every sample in order, its optimiser settings, no early stopping, the final weights kept.
The optimiser (:func:`make_optimizer`, AdamW) and the numerics of the loop (:func:`flush_denormals`) close the
module.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Generic, Protocol, TypeVar

import numpy as np
import torch
from torch import Tensor, nn

from minibehavior_abil.learners.base import LearnerConfig, ProgressFn, TrainingProgress
from minibehavior_abil.learners.switches import PAPER_RECIPE

EpisodeT = TypeVar("EpisodeT")
EVAL_CHUNK = 2048
"""Samples per forward pass when measuring the held-out loss."""


class Samples(Protocol):
    """A training or held-out set: a length and minibatches by index."""

    def __len__(self) -> int: ...

    def batch(self, index: Tensor) -> Any:
        """The minibatch of samples ``index`` (long (B,)), in whatever form the loss function reads."""
        ...


ModelT = TypeVar("ModelT", bound=nn.Module)
LossFn = Callable[[ModelT, Any], Tensor]
"""``loss_fn(model, batch)``: the mean loss of a minibatch (a scalar tensor)."""


@dataclass
class TrainingCurve:
    """How one network was trained: losses per epoch and the epoch whose weights were kept."""

    stage: str
    train_loss: list[float] = field(default_factory=list)
    """Mean training loss of every epoch."""
    heldout_loss: list[float] = field(default_factory=list)
    """Held-out loss after every epoch (the training loss when there is no held-out set)."""
    best_epoch: int = 0
    """The epoch (from 1) whose weights were kept."""
    steps: int = 0
    samples: int = 0
    seconds: float = 0.0
    heldout_samples: int = 0

    @property
    def best_heldout_loss(self) -> float:
        """The held-out loss of the kept weights (NaN before any epoch)."""
        return self.heldout_loss[self.best_epoch - 1] if self.best_epoch else math.nan

    def to_dict(self) -> dict[str, Any]:
        """A JSON-like dict (for checkpoint metadata)."""
        return asdict(self)


ConfigT = TypeVar("ConfigT", bound=LearnerConfig)


def training_config(config: ConfigT) -> ConfigT:
    """The config the training loop runs with: ``config`` itself, or under ``recipe="paper"`` with the paper's
    optimiser, batch size, epochs and held-out share (:data:`~.switches.PAPER_RECIPE`; ABIL's perception fits
    too, ``perception_max_epochs`` where the config has it)."""
    if not is_paper_recipe(config):
        return config
    recipe = PAPER_RECIPE
    changes: dict[str, Any] = {
        "lr": recipe.lr,
        "weight_decay": recipe.weight_decay,
        "batch_size": recipe.batch_size,
        "max_epochs": recipe.epochs,
        "holdout": recipe.holdout,
        "min_epoch_steps": 1,
        "max_epoch_steps": None,
    }
    if "perception_max_epochs" in {f.name for f in dataclasses.fields(config)}:
        changes["perception_max_epochs"] = recipe.epochs
    return dataclasses.replace(config, **changes)


def is_paper_recipe(config: object) -> bool:
    """Whether ``config`` asks for the paper's training recipe (``recipe="paper"``)."""
    return getattr(config, "recipe", "converged") == "paper"


def holdout_split(
    episodes: Sequence[EpisodeT], fraction: float, seed: int
) -> tuple[list[EpisodeT], list[EpisodeT]]:
    """(training, held-out) episodes: a seeded random ``fraction`` of them held out, rounded to nearest.

    At least one episode is held out when there are two or more and ``fraction`` > 0; a single episode is never
    held out (the criterion then falls back to the training loss). Order within each part is kept.
    """
    if not 0.0 <= fraction < 1.0:
        raise ValueError(f"holdout must be in [0, 1), got {fraction}")
    n = len(episodes)
    count = 0 if n < 2 or fraction == 0 else min(n - 1, max(1, round(fraction * n)))
    held = set(np.random.default_rng(seed).permutation(n)[:count].tolist())
    train = [ep for i, ep in enumerate(episodes) if i not in held]
    return train, [ep for i, ep in enumerate(episodes) if i in held]


def epoch_order(n: int, gen: torch.Generator, subset: int | None, at_least: int) -> Tensor:
    """The sample indices of one epoch: a seeded permutation of ``n`` (cut to ``subset`` if given), followed by
    fresh permutations until the epoch holds ``at_least`` indices (every sample equally often, up to one pass)."""
    first = torch.randperm(n, generator=gen)[:subset]
    parts, total = [first], len(first)
    while total < at_least:
        parts.append(torch.randperm(n, generator=gen))
        total += n
    return torch.cat(parts)[: max(len(first), at_least)]


@torch.no_grad()
def mean_loss(model: ModelT, samples: Samples, loss_fn: LossFn[ModelT]) -> float:
    """The loss over every sample of ``samples`` (chunks weighted by size), in eval mode."""
    was_training = model.training
    model.eval()
    total, n = 0.0, len(samples)
    for start in range(0, n, EVAL_CHUNK):
        index = torch.arange(start, min(n, start + EVAL_CHUNK))
        total += float(loss_fn(model, samples.batch(index))) * len(index)
    model.train(was_training)
    return total / max(1, n)


@dataclass
class _Run:
    """The mutable state of one :func:`fit_epochs` call."""

    curve: TrainingCurve
    best_state: dict[str, Tensor] | None = None
    stale: int = 0
    reference: float = math.inf
    """The held-out loss that the next epoch must beat by ``min_improvement`` to reset the patience."""


def fit_epochs(
    model: ModelT,
    train: Samples,
    heldout: Samples | None,
    loss_fn: LossFn[ModelT],
    config: LearnerConfig,
    stage: str,
    progress: ProgressFn | None = None,
    seed: int | None = None,
    span: tuple[float, float] = (0.0, 1.0),
    samples_per_epoch: int | None = None,
) -> TrainingCurve:
    """Train ``model`` by AdamW for up to ``config.max_epochs`` epochs, keep the best held-out weights.

    Args:
        model: the module (on its device); left in ``eval()`` mode with the best epoch's weights.
        train, heldout: the samples to fit and the samples that pick the epoch (None or empty: the training
            loss picks it).
        loss_fn: ``loss_fn(model, batch)`` -> scalar mean loss.
        config: ``lr``, ``weight_decay``, ``batch_size``, ``max_epochs``, ``min_epoch_steps``, ``patience`` (and
            ``seed``).
        stage: the name reported to ``progress`` and stored in the curve.
        progress: optional callback, called after every step.
        seed: overrides ``config.seed`` for the sample order and dropout (e.g. one per abduction round).
        span: the share (start, end) of the whole fit this call covers, for ``TrainingProgress.fraction``.
        samples_per_epoch: visit only this many (a fresh random subset each epoch) instead of every sample
            (the DT's overlapping windows hold each state K times).
    """
    if len(train) == 0:
        raise ValueError(f"{stage}: no training samples")
    config = training_config(config)
    fit = _Fit(model, train, heldout, loss_fn, config, progress, span, samples_per_epoch)
    run = _Run(TrainingCurve(stage, heldout_samples=len(heldout) if heldout is not None else 0))
    _train_epochs(fit, run, config.seed if seed is None else seed)
    if progress is not None:  # the stage is over (early stopping usually ends it before max_epochs)
        _report_end(progress, run.curve, config.max_epochs, span[1])
    return run.curve


@dataclass(frozen=True)
class _Fit(Generic[ModelT]):
    """The inputs of one :func:`fit_epochs` call that every epoch reads (see its arguments)."""

    model: ModelT
    train: Samples
    heldout: Samples | None
    loss_fn: LossFn[ModelT]
    config: LearnerConfig
    progress: ProgressFn | None
    span: tuple[float, float]
    samples_per_epoch: int | None


def _train_epochs(fit: _Fit, run: _Run, seed: int) -> None:
    """Epochs until the patience runs out, the held-out loss reaches ``converged_loss`` or ``max_epochs``; then
    the best epoch's weights are restored. Under the paper's recipe every one of ``max_epochs`` runs and the
    final weights stay."""
    optimizer = make_optimizer(fit.model, fit.config.lr, fit.config.weight_decay)
    gen = torch.Generator().manual_seed(seed)
    device = next(fit.model.parameters()).device
    start = time.perf_counter()
    # Seeding the global RNG (dropout) inside a fork leaves the caller's random state as it was.
    with torch.random.fork_rng(devices=[device] if device.type == "cuda" else []), flush_denormals():
        torch.manual_seed(seed)
        for epoch in range(1, fit.config.max_epochs + 1):
            stale = _epoch(fit, run, optimizer, gen, epoch)
            if is_paper_recipe(fit.config):
                continue
            if stale >= fit.config.patience or run.curve.heldout_loss[-1] <= fit.config.converged_loss:
                break
    if is_paper_recipe(fit.config):  # the final weights are the ones kept
        run.best_state, run.curve.best_epoch = None, len(run.curve.heldout_loss)
    _finish(fit.model, run, time.perf_counter() - start)


def _epoch(fit: _Fit, run: _Run, optimizer: torch.optim.Optimizer, gen: torch.Generator, epoch: int) -> int:
    """Train one epoch and score it; returns the epochs since the last significant improvement."""
    model, config = fit.model, fit.config
    model.train()
    report = _reporter(fit.progress, run.curve.stage, epoch, config.max_epochs, fit.span, run.curve)
    at_least = config.min_epoch_steps * config.batch_size
    if is_paper_recipe(config):  # every sample once, in order (the paper does not shuffle)
        order = torch.arange(len(fit.train))
    else:
        order = epoch_order(len(fit.train), gen, _epoch_subset(fit), at_least)
    train_loss = _one_epoch(model, fit.train, order, fit.loss_fn, optimizer, config.batch_size, report, run)
    # Without held-out samples the training loss picks the epoch.
    heldout = fit.heldout
    score = mean_loss(model, heldout, fit.loss_fn) if heldout is not None and len(heldout) > 0 else train_loss
    return _record_epoch(model, run, train_loss, score, config.min_improvement)


def _epoch_subset(fit: _Fit) -> int | None:
    """How many samples one epoch visits: all, or fewer when the learner or ``max_epoch_steps`` cuts it."""
    cap = fit.config.max_epoch_steps
    limits = [n for n in (fit.samples_per_epoch, cap * fit.config.batch_size if cap else None) if n]
    return min(limits) if limits else None


def _finish(model: nn.Module, run: _Run, seconds: float) -> None:
    """Restore the best epoch's weights, record the time, leave the model in eval mode."""
    if run.best_state is not None:
        model.load_state_dict(run.best_state)
    run.curve.seconds = seconds
    model.eval()


def _report_end(progress: ProgressFn, curve: TrainingCurve, max_epochs: int, fraction: float) -> None:
    epochs, last = len(curve.train_loss), curve.train_loss[-1]
    progress(TrainingProgress(curve.stage, epochs, max_epochs, fraction, last, curve.best_heldout_loss))


def _one_epoch(
    model: ModelT,
    train: Samples,
    order: Tensor,
    loss_fn: LossFn[ModelT],
    optimizer: torch.optim.Optimizer,
    batch_size: int,
    report: Callable[[int, float], None],
    run: _Run,
) -> float:
    """One pass over the samples ``order`` of ``train``; returns the mean training loss."""
    total, seen = 0.0, 0
    batches = math.ceil(len(order) / batch_size)
    for step, first in enumerate(range(0, len(order), batch_size), start=1):
        index = order[first : first + batch_size]
        loss = loss_fn(model, train.batch(index))
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(model.parameters(), 1.0, foreach=True)
        optimizer.step()
        total += float(loss.detach()) * len(index)
        seen += len(index)
        run.curve.steps += 1
        report(step * 1_000_000 // batches, total / seen)
    run.curve.samples += seen
    return total / seen


def _record_epoch(model: nn.Module, run: _Run, train_loss: float, score: float, tolerance: float) -> int:
    """Append the epoch to the curve, keep the weights if best; returns the epochs since the last significant
    improvement (a new best by more than ``tolerance`` times the reference loss, or 1e-6 absolute)."""
    curve = run.curve
    curve.train_loss.append(train_loss)
    curve.heldout_loss.append(score)
    if curve.best_epoch == 0 or score < curve.best_heldout_loss:
        curve.best_epoch = len(curve.heldout_loss)
        run.best_state = copy.deepcopy(model.state_dict())
    if math.isinf(run.reference) or score < run.reference - max(1e-6, tolerance * run.reference):
        run.reference, run.stale = score, 0
    else:
        run.stale += 1
    return run.stale


def _reporter(
    progress: ProgressFn | None,
    stage: str,
    epoch: int,
    max_epochs: int,
    span: tuple[float, float],
    curve: TrainingCurve,
) -> Callable[[int, float], None]:
    """``report(parts_per_million_of_epoch, loss)`` -> ``progress(TrainingProgress)`` (or nothing)."""
    if progress is None:
        return lambda ppm, loss: None
    heldout = curve.heldout_loss[-1] if curve.heldout_loss else math.nan

    def report(ppm: int, loss: float) -> None:
        done = (epoch - 1 + ppm / 1_000_000) / max_epochs
        fraction = span[0] + (span[1] - span[0]) * done
        progress(TrainingProgress(stage, epoch, max_epochs, fraction, loss, heldout))

    return report


def make_optimizer(model: nn.Module, lr: float, weight_decay: float) -> torch.optim.Optimizer:
    """AdamW with weight decay on Linear weights only (minGPT's rule), multi-tensor (``foreach``) updates."""
    decay: list[nn.Parameter] = []
    no_decay: list[nn.Parameter] = []
    for module in model.modules():
        for name, param in module.named_parameters(recurse=False):
            if param.requires_grad:
                (decay if isinstance(module, nn.Linear) and name == "weight" else no_decay).append(param)
    groups = [{"params": decay, "weight_decay": weight_decay}, {"params": no_decay, "weight_decay": 0.0}]
    return torch.optim.AdamW(groups, lr=lr, foreach=True)


@contextlib.contextmanager
def flush_denormals() -> Iterator[None]:
    """Flush denormal floats to zero while training, then restore the setting.

    Why: once an easy head's loss is near zero (a one-action operator), its gradients and Adam moments become
    denormal, and CPU matrix products on denormals run 10-100x slower (measured: an operator head at 130 ms per
    step instead of 10). Flushing changes no result that matters (values below 1e-38).
    """
    was = torch.set_flush_denormal(True)  # returns whether the CPU supports it
    try:
        yield
    finally:
        if was:
            torch.set_flush_denormal(False)
