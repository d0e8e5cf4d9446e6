"""ABIL's grounding where the first start fails (about two minutes; ``pytest -m slow tests/test_grounding_slow.py``).

laying_wood_floors' boards all look alike, so the demonstrated actions alone do not say which board each step
moved, and abduction from an untrained perception can settle on labels no perception fits. At 100
demonstrations of learner seed 2 the first start does (held-out loss 0.39 after every round, grounding 0.49
when it was the only start); the restarts must then find a grounding that matches the true atoms.
"""

from __future__ import annotations

import pytest
from grounding_runs import ground

TASK, SEED, DEMOS = "laying_wood_floors", 2, 100


@pytest.mark.slow
def test_a_failed_first_start_is_replaced_by_one_that_grounds() -> None:
    grounding = ground(TASK, SEED, DEMOS)
    losses = grounding.result.start_losses
    assert losses[0] > grounding.config.restart_loss and len(losses) > 1
    assert grounding.accuracy() >= 0.95
