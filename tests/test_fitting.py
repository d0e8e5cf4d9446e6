"""Training budgets: the held-out slice, early stopping, best-checkpoint selection, progress and curves."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import torch
from torch import Tensor, nn

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.learners.base import LearnerConfig, TrainingProgress
from minibehavior_abil.learners.bc import BCConfig, BCLearner
from minibehavior_abil.learners.fitting import fit_epochs, holdout_split
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task

SUITE = load_suite("minibehavior")


@dataclass(frozen=True)
class Scalars:
    """Samples that are just their indices; the loss function decides what they mean."""

    size: int
    kind: str

    def __len__(self) -> int:
        return self.size

    def batch(self, index: Tensor) -> tuple[str, Tensor]:
        return self.kind, index


class Weight(nn.Module):
    """One scalar parameter ``w``, starting at 0."""

    def __init__(self) -> None:
        super().__init__()
        self.w = nn.Parameter(torch.zeros(()))


def drifting_loss(model: nn.Module, batch: tuple[str, Tensor]) -> Tensor:
    """Training pulls ``w`` towards 1; the held-out optimum is 0.5, so the held-out loss falls, then rises."""
    kind, _ = batch
    target = 1.0 if kind == "train" else 0.5
    return (model.w - target) ** 2


def toy_config(**fields: object) -> LearnerConfig:
    """A budget for the one-weight toy: no weight decay and one minibatch per epoch at least, unless given."""
    return LearnerConfig(**{"weight_decay": 0.0, "min_epoch_steps": 1, **fields})


@pytest.mark.parametrize("count", [1, 2, 9, 10, 31, 100])
@pytest.mark.parametrize("fraction", [0.1, 0.25])
def test_holdout_split_partitions_the_episodes(count: int, fraction: float) -> None:
    episodes = list(range(count))
    train, held = holdout_split(episodes, fraction, seed=3)
    assert sorted(train + held) == episodes and not set(train) & set(held)
    assert train == sorted(train) and held == sorted(held)  # order kept
    expected = 0 if count == 1 else min(count - 1, max(1, round(fraction * count)))
    assert len(held) == expected
    assert holdout_split(episodes, fraction, seed=3) == (train, held)  # deterministic in the seed


def test_holdout_split_depends_on_the_seed_and_rejects_bad_fractions() -> None:
    splits = {tuple(holdout_split(list(range(50)), 0.1, seed)[1]) for seed in range(5)}
    assert len(splits) > 1
    assert holdout_split(list(range(5)), 0.0, 0) == (list(range(5)), [])
    with pytest.raises(ValueError, match="holdout"):
        holdout_split([1, 2], 1.0, 0)


@pytest.mark.parametrize("learner_seed", [0, 1, 2])
def test_heldout_episodes_are_demonstrations_never_evaluation_episodes(learner_seed: int) -> None:
    """The held-out slice is drawn from the training demonstrations, whose seeds the suite keeps apart."""
    demo_seeds = list(SUITE.demo_seeds(learner_seed, 40))
    _, held = holdout_split(demo_seeds, 0.1, learner_seed)
    evaluation = set(SUITE.eval_seeds(1000))
    assert held and set(held) <= set(demo_seeds) and not set(held) & evaluation


def test_early_stopping_keeps_the_best_epoch_and_restores_its_weights() -> None:
    config = toy_config(lr=0.05, batch_size=1, max_epochs=200, patience=4, min_improvement=0.0)
    model = Weight()
    seen: list[float] = []

    def loss_fn(m: nn.Module, batch: tuple[str, Tensor]) -> Tensor:
        if batch[0] == "held":
            seen.append(m.w.item())
        return drifting_loss(m, batch)

    curve = fit_epochs(model, Scalars(4, "train"), Scalars(1, "held"), loss_fn, config, "toy")
    best = int(np.argmin(curve.heldout_loss)) + 1
    assert curve.best_epoch == best and 1 < best < 200
    assert len(curve.heldout_loss) == best + config.patience  # stopped `patience` epochs after the best
    assert model.w.item() == pytest.approx(seen[best - 1])  # the best epoch's weights, not the last
    assert model.w.item() == pytest.approx(0.5, abs=0.1)
    assert curve.train_loss[-1] < curve.train_loss[best - 1]  # training alone kept improving
    assert curve.steps == 4 * len(curve.train_loss) and curve.samples == curve.steps


def test_small_sets_get_at_least_min_epoch_steps_updates_per_epoch() -> None:
    config = toy_config(lr=0.01, batch_size=2, max_epochs=3, patience=9, min_epoch_steps=10)
    curve = fit_epochs(Weight(), Scalars(4, "train"), None, drifting_loss, config, "toy")
    assert curve.steps == 3 * 10 and curve.samples == 3 * 20  # 4 samples, 5 passes per epoch
    large = fit_epochs(Weight(), Scalars(40, "train"), None, drifting_loss, config, "toy")
    assert large.steps == 3 * 20  # 40 samples exceed 10 minibatches of 2: one pass


def test_max_epoch_steps_checks_a_large_set_more_often_than_once_per_pass() -> None:
    capped = toy_config(lr=0.01, batch_size=2, max_epochs=3, patience=9, max_epoch_steps=5)
    curve = fit_epochs(Weight(), Scalars(40, "train"), None, drifting_loss, capped, "toy")
    assert curve.steps == 3 * 5 and curve.samples == 3 * 10  # 5 minibatches per epoch, not a pass of 20
    small = fit_epochs(Weight(), Scalars(6, "train"), None, drifting_loss, capped, "toy")
    assert small.steps == 3 * 3  # a set smaller than the cap is still visited once per epoch


@pytest.mark.parametrize("tolerance, stops_early", [(0.0, False), (0.5, True)])
def test_improvements_below_min_improvement_do_not_reset_the_patience(
    tolerance: float, stops_early: bool
) -> None:
    """The held-out loss keeps falling (towards 0.5 from 0), but by ever smaller shares."""
    config = toy_config(lr=0.01, batch_size=1, max_epochs=30, patience=2, min_improvement=tolerance)
    curve = fit_epochs(Weight(), Scalars(1, "held"), Scalars(1, "held"), drifting_loss, config, "toy")
    assert (len(curve.heldout_loss) < 30) == stops_early
    assert curve.best_epoch == int(np.argmin(curve.heldout_loss)) + 1  # the best weights are kept either way


def test_max_epochs_bounds_training_without_a_heldout_set() -> None:
    config = toy_config(lr=0.01, batch_size=2, max_epochs=7, patience=3)
    curve = fit_epochs(Weight(), Scalars(4, "train"), None, drifting_loss, config, "toy")
    assert len(curve.train_loss) == 7 and curve.best_epoch == 7  # the training loss picks the epoch
    assert curve.heldout_loss == curve.train_loss


def test_progress_reports_epochs_losses_and_fractions_within_the_span() -> None:
    config = toy_config(lr=0.05, batch_size=1, max_epochs=50, patience=2)
    reports: list[TrainingProgress] = []
    fit_epochs(
        Weight(),
        Scalars(3, "train"),
        Scalars(1, "held"),
        drifting_loss,
        config,
        "toy",
        progress=reports.append,
        span=(0.2, 0.6),
    )
    fractions = [r.fraction for r in reports]
    assert fractions == sorted(fractions) and fractions[0] > 0.2 and fractions[-1] == 0.6
    assert {r.stage for r in reports} == {"toy"} and reports[0].epoch == 1
    assert np.isnan(reports[0].heldout_loss) and not np.isnan(reports[-1].heldout_loss)


def test_bc_holds_out_demonstrations_and_stores_its_curve(tmp_path) -> None:
    spec = load_task("installing_a_printer")
    episodes = [expert_episode(spec, seed) for seed in SUITE.demo_seeds(0, 10)]
    config = BCConfig(d_model=16, max_epochs=3, patience=3, device="cpu")
    learner = BCLearner()
    policy = learner.fit(episodes, config)
    (curve,) = policy.diagnostics["curves"]
    _, held = holdout_split(episodes, config.holdout, config.seed)
    assert curve["heldout_samples"] == sum(len(ep.actions) for ep in held) > 0
    assert len(curve["train_loss"]) == len(curve["heldout_loss"]) == 3
    learner.save(policy, tmp_path / "bc.pt")
    assert learner.load(tmp_path / "bc.pt").diagnostics["curves"] == [curve]


def test_training_flushes_denormals_and_restores_the_setting() -> None:
    from minibehavior_abil.learners.fitting import flush_denormals

    tiny = torch.tensor([1e-40], dtype=torch.float32)  # a denormal float32
    assert float(tiny * 1.0) != 0.0
    with flush_denormals():
        if torch.set_flush_denormal(True):  # the CPU supports flushing
            assert float(tiny * 1.0) == 0.0
    assert float(tiny * 1.0) != 0.0


@pytest.mark.parametrize("converged_loss, epochs", [(0.0, 30), (0.01, None)])
def test_a_heldout_loss_at_converged_loss_ends_training(converged_loss: float, epochs: int | None) -> None:
    """The held-out loss (w - 0.5)^2 falls to 0 while every epoch improves it: only the floor stops early."""
    config = toy_config(lr=0.05, batch_size=1, max_epochs=30, patience=30, converged_loss=converged_loss)
    curve = fit_epochs(Weight(), Scalars(1, "held"), Scalars(1, "held"), drifting_loss, config, "toy")
    losses = curve.heldout_loss
    if epochs is not None:
        assert len(losses) == epochs and min(losses) > 0.0
    else:  # stops at the first epoch whose held-out loss is at most the floor, and keeps it
        assert losses[-1] <= 0.01 < min(losses[:-1]) and curve.best_epoch == len(losses) < 30
