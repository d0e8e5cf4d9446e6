"""Real abduction rounds on a task's expert demonstrations, for the grounding tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.learners.abil.agent import AbilBCConfig
from minibehavior_abil.learners.abil.fit import true_atoms
from minibehavior_abil.learners.abil.perception import predict_featurized
from minibehavior_abil.learners.abil.symbolic import SymbolicModel, build_symbolic_model
from minibehavior_abil.learners.abil.training import AbductionResult, Demonstrations, abduction_rounds
from minibehavior_abil.learners.fitting import holdout_split
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task


@dataclass
class Grounding:
    """What perception learned: the abduction result, and f's probabilities beside the true atoms."""

    result: AbductionResult
    config: AbilBCConfig
    model: SymbolicModel
    probs: np.ndarray  # (M, A) on the training demonstrations' states
    truth: np.ndarray  # (M, A)

    def accuracy(self, atoms: np.ndarray | slice = slice(None)) -> float:
        """Share of thresholded probabilities that match the true atoms (of the chosen atom columns)."""
        return float(((self.probs[:, atoms] > 0.5) == (self.truth[:, atoms] > 0.5)).mean())


def ground(task: str, seed: int, demos: int, **overrides) -> Grounding:
    """ABIL-BC's abduction rounds (its default config with ``overrides``, one CPU thread) on ``demos`` expert
    demonstrations of learner ``seed``, as a training run makes them."""
    torch.set_num_threads(1)
    spec = load_task(task)
    model = build_symbolic_model(load_knowledge(task), spec)
    episodes = [expert_episode(spec, s) for s in load_suite("minibehavior").demo_seeds(seed, demos)]
    config = AbilBCConfig(seed=seed, device="cpu", **overrides)
    train, held = holdout_split(episodes, config.holdout, config.seed)
    result = abduction_rounds(train, held, model, config, torch.device("cpu"))
    states = Demonstrations.of(train, result.perception, torch.device("cpu"))
    probs = predict_featurized(result.perception, states.features, torch.as_tensor(model.atom_index))
    truth = np.concatenate([true_atoms(ep, model) for ep in train])
    return Grounding(result, config, model, probs, truth)
