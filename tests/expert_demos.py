"""Expert demonstrations of the minibehavior suite for the learner tests, made once per process."""

from __future__ import annotations

from functools import cache

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task

SUITE = load_suite("minibehavior")
TASK = "installing_a_printer"


@cache
def demos(task: str = TASK, variant: str = "base", count: int = 3) -> tuple:
    """``count`` expert demonstrations from the suite's demonstration seeds of learner seed 0."""
    spec = load_task(task, variant)
    return tuple(expert_episode(spec, seed) for seed in SUITE.demo_seeds(0, count))
