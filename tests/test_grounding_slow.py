"""ABIL's grounding where the first start fails (about two minutes; ``pytest -m slow tests/test_grounding_slow.py``).

laying_wood_floors' boards all look alike, so the demonstrated actions alone do not say which board each step
moved, and abduction from an untrained perception can settle on labels no perception fits. At 100
demonstrations of learner seed 2 the first start does (held-out loss 0.39 after every round, grounding 0.49
when it was the only start); the restarts must then find a grounding that matches the true atoms.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.learners.abil.config import AbilBCConfig
from minibehavior_abil.learners.abil.fit import true_atoms
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.learners.abil.training import Demonstrations, abduction_rounds, predict_featurized
from minibehavior_abil.learners.fitting import holdout_split
from minibehavior_abil.spec.knowledge.parse import load_knowledge
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task

TASK, SEED, DEMOS = "laying_wood_floors", 2, 100


@pytest.mark.slow
def test_a_failed_first_start_is_replaced_by_one_that_grounds() -> None:
    torch.set_num_threads(1)
    spec = load_task(TASK)
    model = build_symbolic_model(load_knowledge(TASK), spec)
    episodes = [expert_episode(spec, s) for s in load_suite("minibehavior").demo_seeds(SEED, DEMOS)]
    config = AbilBCConfig(seed=SEED, device="cpu")
    train, held = holdout_split(episodes, config.holdout, config.seed)
    result = abduction_rounds(train, held, model, config, torch.device("cpu"))
    assert result.start_losses[0] > config.restart_loss and len(result.start_losses) > 1
    states = Demonstrations.of(train, result.perception, torch.device("cpu"))
    probs = predict_featurized(result.perception, states.features, torch.as_tensor(model.atom_index))
    truth = np.concatenate([true_atoms(ep, model) for ep in train])
    assert float(((probs > 0.5) == (truth > 0.5)).mean()) >= 0.95
