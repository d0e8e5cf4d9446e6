"""ABIL's grounding restarts and extra rounds: a start whose perception fit stays poor on the held-out
demonstrations goes on while it improves, and is then replaced by a fresh start; the best one is kept.

The fits are scripted (``fit_perception`` replaced by a stub returning given held-out losses), so these tests
check the control flow on any task without training a network.
"""

from __future__ import annotations

import math

import pytest
import torch
from expert_demos import demos

from minibehavior_abil.learners.abil import training
from minibehavior_abil.learners.abil.agent import AbilBCConfig, AbilOracleConfig
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.learners.fitting import TrainingCurve
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.task import load_task

TASK = "installing_a_printer"
SEED = 7


@pytest.fixture
def problem():
    """Two demonstrations of a short task and its symbolic model."""
    model = build_symbolic_model(load_knowledge(TASK), load_task(TASK))
    return list(demos(TASK, "base", 2)), model


def scripted_fits(monkeypatch, losses_by_start: dict[int, list[float]]) -> list[tuple[int, int]]:
    """Replace perception's fit: start ``k`` (told apart by its perception seed) gets the held-out losses
    ``losses_by_start[k]`` round after round. Returns the (start, round) log of the fits made."""
    made: list[tuple[int, int]] = []

    def fit(net, train, held, atoms, progress, seed, stage, span):
        start = (net.config.seed - SEED) // training.RESTART_SEED_STRIDE
        round_index = seed - net.config.seed
        made.append((start, round_index))
        loss = losses_by_start[start][round_index]
        return TrainingCurve(stage, train_loss=[loss], heldout_loss=[loss], best_epoch=1)

    monkeypatch.setattr(training, "fit_perception", fit)
    return made


def rounds(problem, config):
    episodes, model = problem
    return training.abduction_rounds(episodes[:1], episodes[1:], model, config, torch.device("cpu"))


def test_a_converged_start_is_kept_without_restarts(problem, monkeypatch) -> None:
    made = scripted_fits(monkeypatch, {0: [0.3, 0.01, 0.001]})
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu"))
    assert made == [(0, 0), (0, 1), (0, 2)]  # exactly `rounds` rounds
    assert result.start_losses == [0.001] and result.final_loss == 0.001


def test_a_failed_start_goes_on_while_it_improves(problem, monkeypatch) -> None:
    """0.4 -> 0.2 -> 0.1 after three rounds: still falling, so round 4 (0.01) is made; then it has converged."""
    made = scripted_fits(monkeypatch, {0: [0.4, 0.2, 0.1, 0.01, 0.001]})
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu"))
    assert made == [(0, r) for r in range(4)]
    assert result.start_losses == [0.01] and len(result.curves) == 4 and len(result.agreement) == 4


def test_rounds_stop_at_a_plateau_and_at_max_rounds(problem, monkeypatch) -> None:
    made = scripted_fits(monkeypatch, {0: [0.4, 0.4, 0.4, 0.39], 1: [0.01] * 3})
    rounds(problem, AbilBCConfig(seed=SEED, device="cpu", restarts=1))
    assert made.count((0, 3)) == 0  # 0.4 -> 0.4 is no tenth better: no fourth round
    made = scripted_fits(monkeypatch, {0: [0.9 * 0.5**r for r in range(10)]})
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu", restarts=0, max_rounds=5))
    assert made == [(0, r) for r in range(5)] and len(result.curves) == 5


def test_failed_starts_are_replaced_and_the_best_is_kept(problem, monkeypatch) -> None:
    losses = {0: [0.4, 0.39, 0.38], 1: [0.3, 0.2, 0.15, 0.14], 2: [0.5, 0.5, 0.5], 3: [0.3, 0.25, 0.2, 0.2]}
    made = scripted_fits(monkeypatch, losses)
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu"))
    assert {start for start, _ in made} == {0, 1, 2, 3}  # all three restarts tried: none converged
    assert result.start_losses == [0.38, 0.14, 0.5, 0.2]
    assert result.final_loss == 0.14 and result.perception.config.seed == SEED + training.RESTART_SEED_STRIDE


def test_restarts_stop_at_the_first_converged_start(problem, monkeypatch) -> None:
    made = scripted_fits(monkeypatch, {0: [0.4, 0.39, 0.38], 1: [0.2, 0.01, 0.001]})
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu"))
    assert {start for start, _ in made} == {0, 1}
    assert result.start_losses == [0.38, 0.001] and result.final_loss == 0.001


def test_a_fit_without_an_epoch_ranks_last(problem, monkeypatch) -> None:
    made = scripted_fits(monkeypatch, {0: [math.nan] * 3, 1: [0.3] * 3})
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu", restarts=1))
    assert {start for start, _ in made} == {0, 1} and result.final_loss == 0.3


def test_the_oracle_trains_no_perception_and_never_restarts(problem, monkeypatch) -> None:
    made = scripted_fits(monkeypatch, {})
    result = rounds(problem, AbilOracleConfig(seed=SEED, device="cpu"))
    assert made == [] and result.start_losses == [0.0] and len(result.paths) == 1


def test_the_start_seeds_are_apart_from_the_round_seeds() -> None:
    """Start k's rounds use seeds seed + k * stride + r: no two (start, round) pairs share one."""
    assert AbilBCConfig().max_rounds < training.RESTART_SEED_STRIDE


def scripted_coverage(monkeypatch, unexplained_by_start: list[tuple[str, ...]]) -> None:
    """Replace the coverage check: start ``k`` (the k-th start checked) leaves ``unexplained_by_start[k]``."""
    calls = iter(unexplained_by_start)
    monkeypatch.setattr(training, "unexplained_operators", lambda evidenced, paths, model: next(calls))


def test_a_start_that_leaves_an_operator_unexplained_is_replaced(problem, monkeypatch) -> None:
    """A low held-out loss is not enough: the first start never fires ``open``, the second explains it."""
    made = scripted_fits(monkeypatch, {0: [0.01, 0.001, 0.0], 1: [0.02, 0.002, 0.001]})
    scripted_coverage(monkeypatch, [("open",), ()])
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu"))
    assert {start for start, _ in made} == {0, 1}
    assert result.unexplained == () and result.start_losses == [0.0, 0.001] and result.final_loss == 0.001


def test_explaining_more_operators_beats_a_lower_loss(problem, monkeypatch) -> None:
    losses = {0: [0.0] * 3, 1: [0.3] * 3, 2: [0.01] * 3, 3: [0.0] * 3}
    made = scripted_fits(monkeypatch, losses)
    scripted_coverage(monkeypatch, [("open", "pick"), (), ("open",), ("open",)])
    result = rounds(problem, AbilBCConfig(seed=SEED, device="cpu"))
    assert {start for start, _ in made} == {0, 1, 2, 3}  # start 1 explains all but its loss failed
    assert result.unexplained == () and result.final_loss == 0.3


def test_the_row_records_the_starts_and_what_the_kept_start_leaves_unexplained() -> None:
    """A training that is going to fail says so in its leaderboard row, from its training data alone."""
    from minibehavior_abil.runner.stages import _fit_columns

    cells = _fit_columns(
        {
            "kb_fit_explained": 1.0,
            "perception_start_losses": [0.04, 0.03, 0.2, 0.1],
            "unexplained_operators": ["open(electric_refrigerator_0)"],
        }
    )
    assert cells["abduction_starts"] == 4 and cells["abduction_unexplained"] == 1
    assert _fit_columns({})["abduction_starts"] == 0, "a learner without abduction starts nothing"
