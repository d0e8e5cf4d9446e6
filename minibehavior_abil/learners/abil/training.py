"""ABIL training (the paper's Algorithm 1), generic over tasks: only the knowledge base and demonstrations.

1. Perception f (object rows -> atom probabilities) starts untrained.
2. Each round: abduce, for every demonstration, the FSM state sequence minimising the squared distance to
   f's outputs, with the demonstrated actions as evidence for where edges may fire (exact Viterbi); refit f
   to the abduced truth assignments (epochs, early-stopped on the abduced labels of held-out demonstrations).
   Repeat ``rounds`` times; a start whose held-out loss stays high goes on while it improves. A start that
   still fails (a high loss, or an operator the demonstrations carry out left unexplained) is replaced by
   fresh starts, the best kept (``AbilConfig.restarts``).
3. Cut every demonstration at the abduced edge firings (:func:`.operators.segments`): the steps up to a firing belong to
   that edge's operator, with its argument objects marked in a ``roles`` observation; train one policy per
   operator.
The oracle variant abduces with the true atoms in place of f (an upper bound of the symbolic route).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from minibehavior_abil.learners.abil.coverage import (
    evidenced_bindings,
    evidenced_operators,
    unexplained_operators,
)
from minibehavior_abil.learners.abil.fit import abduce_demonstration, true_atoms
from minibehavior_abil.learners.abil.operators import Segment, segments
from minibehavior_abil.learners.abil.perception import (
    AtomTargets,
    PerceptionNet,
    PerceptionVocabulary,
    fit_perception,
    make_perception,
    predict_featurized,
    stack_states,
)
from minibehavior_abil.learners.abil.symbolic import SymbolicModel
from minibehavior_abil.learners.base import ProgressFn
from minibehavior_abil.learners.features import obs_to_tensors
from minibehavior_abil.learners.fitting import TrainingCurve, holdout_split, training_config


def abduce_episode(
    probs: np.ndarray, episode, model: SymbolicModel, facing_weight: float, firing_bonus: float = 0.0
):
    """Exact abduction for one episode, the domain's static prior included: (states (T+1,), fired edge per
    action (T,)); the evidence is :func:`.fit.abduce_demonstration`'s."""
    result = abduce_demonstration(probs, episode, model, facing_weight, firing_bonus=firing_bonus)
    return result.states, result.fired


@dataclass
class Demonstrations:
    """The states of some episodes, featurized once for perception, and where each episode's states start."""

    episodes: Sequence
    features: dict[str, torch.Tensor]
    bounds: np.ndarray

    @classmethod
    def of(cls, episodes: Sequence, net: PerceptionNet, device: torch.device) -> Demonstrations:
        """Stack and featurize every state (T + 1 per episode) of ``episodes``."""
        if not episodes:
            return cls([], {}, np.zeros(1, dtype=np.int64))
        obs = obs_to_tensors(stack_states(episodes), device)
        bounds = np.cumsum([0, *(len(ep.actions) + 1 for ep in episodes)])
        return cls(list(episodes), net.featurize(obs), bounds)

    def abduce(
        self, probs: np.ndarray | None, model: SymbolicModel, config
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Every episode's abduced (states, fired edges), from f's ``probs`` (M, A) or the true atoms (oracle)."""
        paths = []
        for i, ep in enumerate(self.episodes):
            p = true_atoms(ep, model) if probs is None else probs[self.bounds[i] : self.bounds[i + 1]]
            paths.append(abduce_episode(p, ep, model, config.facing_weight, config.firing_bonus))
        return paths

    def targets(self, paths: Sequence[tuple[np.ndarray, np.ndarray]], model: SymbolicModel) -> AtomTargets:
        """The abduced truth of every atom in every state, as perception's training samples."""
        truth = np.concatenate([model.truth[states] for states, _ in paths]).astype(np.float32)
        device = self.features["mask"].device
        return AtomTargets(self.features, torch.as_tensor(truth, device=device))


@dataclass
class AbductionResult:
    """What :func:`abduction_rounds` returns: f, the last abduction of both episode sets, diagnostics."""

    perception: PerceptionNet
    paths: list[tuple[np.ndarray, np.ndarray]]
    heldout_paths: list[tuple[np.ndarray, np.ndarray]]
    agreement: list[float]
    """Per round, the share of atoms where f's thresholded output matched the abduced truth (training set)."""
    curves: list[TrainingCurve]
    start_losses: list[float] = dataclasses.field(default_factory=list)
    """The final held-out loss of every start tried (one unless it failed, see ``AbilConfig.restarts``)."""
    unexplained: tuple[str, ...] = ()
    """Operators the training demonstrations carry out that no abduced path fires (:mod:`.coverage`)."""

    @property
    def final_loss(self) -> float:
        """The held-out loss of f's last fit (0 without one: the oracle trains no perception)."""
        return self.curves[-1].best_heldout_loss if self.curves else 0.0


RESTART_SEED_STRIDE = 1_000_003
"""Start ``k`` seeds perception with ``config.seed + k * RESTART_SEED_STRIDE`` (apart from the rounds' ``+ r``)."""


def abduction_rounds(
    episodes: Sequence,
    heldout_episodes: Sequence,
    model: SymbolicModel,
    config,
    device: torch.device,
    progress: ProgressFn | None = None,
    span: tuple[float, float] = (0.0, 1.0),
) -> AbductionResult:
    """Algorithm 1 (:func:`abduction_start`), started again from a fresh f while the kept start failed, at most
    ``config.restarts`` times. A start fails when its last held-out loss is above ``config.restart_loss`` or
    when its abduction leaves an operator the demonstrations carry out unexplained (:mod:`.coverage`). The
    kept start explains the most such operators, then has the lowest held-out loss (criteria of the training
    demonstrations only). The demonstrations are featurized once for all starts (features do not depend on
    f's weights)."""
    vocabulary = PerceptionVocabulary.of(model)
    net = make_perception(config, device, vocabulary)
    train, held = Demonstrations.of(episodes, net, device), Demonstrations.of(heldout_episodes, net, device)
    evidenced = evidenced_operators(train.episodes, model) | evidenced_bindings(train.episodes, model)
    best = _covered(abduction_start(net, train, held, model, config, progress, span), evidenced, model)
    losses = [best.final_loss]
    for k in range(1, 1 + (0 if config.oracle else config.restarts)):
        if not _failed(best, config.restart_loss):
            break
        seeded = dataclasses.replace(config, seed=config.seed + k * RESTART_SEED_STRIDE)
        fresh = make_perception(seeded, device, vocabulary)
        candidate = abduction_start(fresh, train, held, model, seeded, progress, span, k)
        candidate = _covered(candidate, evidenced, model)
        losses.append(candidate.final_loss)
        if _rank(candidate) < _rank(best):
            best = candidate
    return dataclasses.replace(best, start_losses=losses)


def _covered(result: AbductionResult, evidenced: frozenset[str], model: SymbolicModel) -> AbductionResult:
    """``result`` with the evidenced operators its training paths leave unexplained."""
    return dataclasses.replace(result, unexplained=unexplained_operators(evidenced, result.paths, model))


def _failed(result: AbductionResult, restart_loss: float) -> bool:
    """Whether a start failed: an operator left unexplained, or a held-out loss above ``restart_loss``."""
    return bool(result.unexplained) or _ranked(result.final_loss) > restart_loss


def _rank(result: AbductionResult) -> tuple[int, float]:
    """Sort key of starts, best first: fewer unexplained operators, then a lower held-out loss."""
    return len(result.unexplained), _ranked(result.final_loss)


def _ranked(loss: float) -> float:
    """A held-out loss for comparison: NaN (a fit without an epoch) ranks last."""
    return math.inf if math.isnan(loss) else loss


def abduction_start(
    net: PerceptionNet,
    train: Demonstrations,
    held: Demonstrations,
    model: SymbolicModel,
    config,
    progress: ProgressFn | None = None,
    span: tuple[float, float] = (0.0, 1.0),
    start: int = 0,
) -> AbductionResult:
    """Algorithm 1 from the untrained f ``net`` (initialised with ``config.seed``): alternate exact abduction
    and fitting f, ``config.rounds`` times, and on (at most ``config.max_rounds`` in all) while
    :func:`_keeps_improving`.

    The held-out episodes are abduced with the same f each round; their abduced labels are the held-out
    criterion of the perception fit (the loss of f against the labels the knowledge base and the demonstrated
    actions imply). The oracle abduces once with the true atoms and trains no perception.
    """
    atoms = torch.as_tensor(model.atom_index, device=next(net.parameters()).device)
    rounds = 1 if config.oracle else max(1, config.rounds)
    history: list[float] = []
    curves: list[TrainingCurve] = []
    for r in range(max(rounds, config.max_rounds)):
        if r >= rounds and not _keeps_improving(curves, config.restart_loss):
            break
        probs, paths, held_paths = _abduce_round(net, train, held, atoms, model, config)
        if config.oracle:
            break  # the oracle acts on the true atoms: perception is never used, so it is not trained
        assert probs is not None  # f's probabilities exist whenever it is not the oracle
        targets = train.targets(paths, model)
        history.append(float(((probs > 0.5) == (targets.targets.cpu().numpy() > 0.5)).mean()))
        held_targets = held.targets(held_paths, model) if held.episodes else None
        stage = f"perception round {r + 1}" + (f" (start {start + 1})" if start else "")
        fit_span = _round_span(span, min(r, rounds - 1), rounds)
        curve = fit_perception(net, targets, held_targets, atoms, progress, config.seed + r, stage, fit_span)
        curves.append(curve)
    return AbductionResult(net, paths, held_paths, history, curves)


def _keeps_improving(curves: Sequence[TrainingCurve], failed_above: float) -> bool:
    """Whether another round is worth it: the last fit's held-out loss is finite, above ``failed_above`` and at
    most nine tenths of the one before."""
    losses = [math.inf, *(_ranked(c.best_heldout_loss) for c in curves)]
    return failed_above < losses[-1] <= 0.9 * losses[-2] and math.isfinite(losses[-1])


def _round_span(span: tuple[float, float], r: int, rounds: int) -> tuple[float, float]:
    """Round ``r``'s equal share of the progress ``span``."""
    width = (span[1] - span[0]) / rounds
    return span[0] + r * width, span[0] + (r + 1) * width


def _abduce_round(
    net: PerceptionNet,
    train: Demonstrations,
    held: Demonstrations,
    atoms: torch.Tensor,
    model: SymbolicModel,
    config,
) -> tuple[np.ndarray | None, list[tuple[np.ndarray, np.ndarray]], list[tuple[np.ndarray, np.ndarray]]]:
    """One round's abduction of both episode sets with the current f (the true atoms for the oracle).

    Returns f's probabilities on the training states (None for the oracle) and both sets' abduced paths.
    """
    probs = None if config.oracle else predict_featurized(net, train.features, atoms)
    held_probs = None if config.oracle or not held.episodes else predict_featurized(net, held.features, atoms)
    return probs, train.abduce(probs, model, config), held.abduce(held_probs, model, config)


@dataclass
class Abduced:
    """What :func:`abduce_and_segment` made of the demonstrations: f and the operator segments to train on."""

    perception: PerceptionNet
    agreement: list[float]
    """As in :class:`AbductionResult` (empty when no demonstration was usable)."""
    curves: list[TrainingCurve]
    parts: list[Segment]
    """The training demonstrations' segments."""
    held_parts: list[Segment]
    """The held-out demonstrations' segments (the operator heads' early-stopping criterion)."""
    start_losses: list[float] = dataclasses.field(default_factory=list)
    """As in :class:`AbductionResult`."""
    unexplained: tuple[str, ...] = ()
    """As in :class:`AbductionResult`: the kept start's."""


def abduce_and_segment(
    episodes: Sequence,
    model: SymbolicModel,
    config,
    device: torch.device,
    progress: ProgressFn | None = None,
    span: tuple[float, float] = (0.0, 1.0),
) -> Abduced:
    """Hold out some demonstrations, run :func:`abduction_rounds`, cut both sets into operator segments.

    With no demonstration (the knowledge base explains none) f stays untrained and there are no segments.
    """
    if not episodes:
        return Abduced(make_perception(config, device, PerceptionVocabulary.of(model)), [], [], [], [])
    train, heldout = holdout_split(episodes, training_config(config).holdout, config.seed)
    result = abduction_rounds(train, heldout, model, config, device, progress, span)
    parts = segments(train, result.paths, model)
    held_parts = segments(heldout, result.heldout_paths, model)
    return Abduced(
        result.perception,
        result.agreement,
        result.curves,
        parts,
        held_parts,
        result.start_losses,
        result.unexplained,
    )
