"""The firing bonus of abduction: an uninformed f must not abduce the path with the fewest firings.

thawing_frozen_food, 100 demonstrations: with staying free, the first round's abduction from an untrained f
fired 3 of the 13 edges of each demonstration (open, pick and place of the date, then straight to ``done``),
perception learned those labels to a held-out loss of 0.042 (below the restart threshold) and ABIL-BC scored
0.00 on both seeds. The bonus makes every evidenced firing worth taking.
"""

from __future__ import annotations

import numpy as np
from expert_demos import demos

from minibehavior_abil.learners.abil.agent import AbilConfig
from minibehavior_abil.learners.abil.diagnostics import abduction_accuracy, true_path
from minibehavior_abil.learners.abil.fit import abduction_cost, true_atoms
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.learners.abil.training import abduce_episode
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.task import load_task

TASK = "thawing_frozen_food"


def _problem():
    spec = load_task(TASK)
    return list(demos(TASK, "base", 3)), build_symbolic_model(load_knowledge(TASK), spec)


def _uninformed(episode, model, seed: int) -> np.ndarray:
    """An untrained f's outputs: near 0.5 everywhere, a little noise."""
    rng = np.random.default_rng(seed)
    return 0.5 + 0.05 * rng.standard_normal((len(episode.actions) + 1, len(model.atoms)))


def _binding_accuracy(episodes, model, bonus: float) -> float:
    paths = [
        abduce_episode(_uninformed(ep, model, i), ep, model, 1.0, bonus) for i, ep in enumerate(episodes)
    ]
    return abduction_accuracy(episodes, paths, model)["binding_accuracy"]


def test_the_default_bonus_abduces_most_firings_from_an_uninformed_perception() -> None:
    episodes, model = _problem()
    without, default = (_binding_accuracy(episodes, model, b) for b in (0.0, AbilConfig().firing_bonus))
    assert without < 0.7, "without the bonus the fewest firings win"
    assert default >= 0.8 and default - without >= 0.15


def test_the_bonus_keeps_the_true_atoms_path_and_the_zero_cost_fit() -> None:
    episodes, model = _problem()
    bonus = AbilConfig().firing_bonus
    assert 0.0 < bonus < 1.0, "below one atom wrong for one step, so the true path stays the cheapest"
    for ep in episodes:
        states, fired = abduce_episode(true_atoms(ep, model), ep, model, 1.0, bonus)
        want_states, want_fired = true_path(ep, model)
        assert np.array_equal(fired, want_fired) and np.array_equal(states, want_states)
        assert abduction_cost(true_atoms(ep, model), ep, model, 1.0, with_prior=False) == 0.0
