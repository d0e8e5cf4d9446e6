"""The project's horizon rule, applied to one task: the expert's worst case over seeds, times 1.1, rounded up.

Every task's ``max_steps`` is the next multiple of 10 at or above 1.1 x the knowledge expert's longest episode
over the seeds it was measured on (the tasks' ``changes``, docs/expert_lengths.md), so that every sampled
layout can be solved in time with a margin a learner can use. :func:`measure` runs the expert on a variant
with the horizon lifted (so the worst case is not cut off at the current ``max_steps``) and
:func:`rule_horizon` gives the horizon; ``abil-bench horizon TASK`` prints both.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.experts.expert import ExpertError, KnowledgeExpert
from minibehavior_abil.spec.task import TaskSpec

MARGIN_TENTHS = 11
"""The rule's factor, 1.1, in tenths (integer arithmetic: 1.1 * 100 is 110.00000000000001 in floats)."""
ROUND_TO = 10
"""Horizons are multiples of this many steps."""
CAP_FACTOR = 5
"""While measuring, an episode may run this many times the task's ``max_steps`` before it counts as unsolved."""


def rule_horizon(worst: int) -> int:
    """The horizon the rule gives for an expert worst case of ``worst`` steps: ceil(1.1 x worst / 10) x 10.

    >>> rule_horizon(114), rule_horizon(98), rule_horizon(100), rule_horizon(299)
    (130, 110, 110, 330)
    """
    return -(-worst * MARGIN_TENTHS // (10 * ROUND_TO)) * ROUND_TO


@dataclass(frozen=True)
class HorizonRow:
    """The expert's episodes on one (task, variant): the length per seed (``None``: not solved)."""

    task: str
    variant: str
    max_steps: int
    cap: int
    lengths: tuple[tuple[int, int | None], ...]
    """``(seed, steps)``; steps is ``None`` when the expert did not reach the goal within ``cap`` steps."""
    failures: tuple[tuple[int, str], ...] = ()
    """``(seed, reason)`` of the seeds the expert could not solve."""

    @property
    def solved(self) -> list[int]:
        """Lengths of the solved episodes."""
        return [steps for _, steps in self.lengths if steps is not None]

    @property
    def worst(self) -> tuple[int, int] | None:
        """``(seed, steps)`` of the longest solved episode (the lowest such seed), or ``None``."""
        solved = [(steps, -seed) for seed, steps in self.lengths if steps is not None]
        if not solved:
            return None
        steps, seed = max(solved)
        return -seed, steps

    @property
    def horizon(self) -> int | None:
        """The rule's horizon from the worst solved episode (``None`` when no seed was solved)."""
        return None if self.worst is None else rule_horizon(self.worst[1])

    @property
    def meets_rule(self) -> bool:
        """Every seed was solved and ``max_steps`` is at least the rule's horizon."""
        return not self.failures and self.horizon is not None and self.max_steps >= self.horizon


def measure(spec: TaskSpec, seeds: Iterable[int], cap_factor: int = CAP_FACTOR) -> HorizonRow:
    """Run the expert on ``spec`` for every seed with the horizon lifted to ``cap_factor x max_steps``."""
    cap = spec.max_steps * cap_factor
    env = HouseholdEnv(replace(spec, max_steps=cap))
    expert = KnowledgeExpert.for_task(
        spec.key, spec.variant
    )  # its FSM is the variant's; max_steps plays no part
    lengths: list[tuple[int, int | None]] = []
    failures: list[tuple[int, str]] = []
    for seed in seeds:
        _, info = env.reset(seed=seed)
        expert.reset()
        steps, done = 0, False
        try:
            while not done:
                assert env.world is not None  # reset made it
                _, _, terminated, truncated, info = env.step(expert.act(env.world, info["facts"]))
                steps += 1
                done = terminated or truncated
        except ExpertError as exc:  # a dead end on this layout: reported, the other seeds still count
            failures.append((seed, str(exc)))
            lengths.append((seed, None))
            continue
        if info["success"]:
            lengths.append((seed, steps))
        else:
            failures.append((seed, f"goal not reached within {cap} steps"))
            lengths.append((seed, None))
    return HorizonRow(spec.key, spec.variant, spec.max_steps, cap, tuple(lengths), tuple(failures))
