"""The environment seeds a planned run uses, and the check that it never learns from a layout it is scored on.

Under a suite's seed scheme, demonstration episode ``i`` of learner seed ``s`` uses the env seed
``demos + s * stride + i`` and evaluation episode ``j`` uses ``eval + j`` (:meth:`Suite.demo_seeds`,
:meth:`Suite.eval_seeds`). With the shipped numbers (stride 1,000,000, eval 1,000,000,000) learner seed 1000's
demonstrations *are* the evaluation episodes, so a seed given on the command line has to be checked, not only the
presets' own. Every seed a job learns from lies in one of the ranges :func:`seed_ranges` lists:

* the demonstrations of every learner seed at every demonstration count; the held-out share the learners split
  off for early stopping (``learners.fitting.holdout_split``) is drawn from these episodes, so it is covered;
* validation seeds used to choose configs (``benchmarks/config_ablation.py``: the demonstration seeds of a
  learner seed no preset trains on), which must meet neither the evaluation nor the training demonstrations;
* the evaluation episodes.

:func:`check_seed_ranges` raises :class:`SeedOverlap` when two ranges of different roles share a seed; the
command line turns it into one line naming the flag, before any work.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Protocol

DEMONSTRATIONS = "demonstration"
VALIDATION = "validation"
EVALUATION = "evaluation"


_CONFLICTS = (
    (DEMONSTRATIONS, EVALUATION, "the method would learn from layouts it is scored on"),
    (VALIDATION, EVALUATION, "configs would be chosen on layouts the leaderboard scores"),
    (DEMONSTRATIONS, VALIDATION, "configs would be validated on layouts the method learned from"),
)
"""The pairs of roles that must not share a seed (the evaluation first), and what sharing one would mean."""


class SeedScheme(Protocol):
    """What :func:`seed_ranges` needs of a suite: its demonstration and evaluation seed ranges."""

    def demo_seeds(self, learner_seed: int, count: int) -> range:
        """Env seeds of the ``count`` demonstrations of ``learner_seed``."""
        ...

    def eval_seeds(self, count: int) -> range:
        """Env seeds of ``count`` evaluation episodes."""
        ...


@dataclass(frozen=True)
class SeedRange:
    """A range of environment seeds, its ``role`` (demonstration, validation, evaluation) and where it comes
    from (``about``: the learner seed and count, for the message)."""

    role: str
    seeds: range
    about: str

    def describe(self) -> str:
        """``demonstration seeds 1000000000..1000000099 (learner seed 1000, 100 episodes)``."""
        return f"{self.role} seeds {self.seeds.start}..{self.seeds.stop - 1} ({self.about})"

    def meets(self, other: SeedRange) -> bool:
        """Whether the two ranges share a seed (an empty range meets nothing)."""
        return bool(self.seeds and other.seeds) and (
            self.seeds.start < other.seeds.stop and other.seeds.start < self.seeds.stop
        )


class SeedOverlap(ValueError):
    """Two seed ranges of different roles share a seed; the message names both (one line)."""


def seed_ranges(
    scheme: SeedScheme,
    learner_seeds: Iterable[int],
    demo_counts: Iterable[int],
    eval_counts: Iterable[int],
    validation: Iterable[tuple[int, int]] = (),
) -> list[SeedRange]:
    """Every seed range a run uses: demonstrations of each learner seed at each count (held-out share
    included), each ``(learner seed, count)`` of ``validation``, and the evaluation episodes at each count."""
    counts = sorted(set(demo_counts))
    ranges = [
        SeedRange(DEMONSTRATIONS, scheme.demo_seeds(seed, count), f"learner seed {seed}, {count} episodes")
        for seed in sorted(set(learner_seeds))
        for count in counts
    ]
    ranges += [
        SeedRange(VALIDATION, scheme.demo_seeds(seed, count), f"validation seed {seed}, {count} episodes")
        for seed, count in validation
    ]
    ranges += [
        SeedRange(EVALUATION, scheme.eval_seeds(count), f"{count} episodes")
        for count in sorted(set(eval_counts))
    ]
    return ranges


def check_seed_ranges(ranges: Sequence[SeedRange]) -> None:
    """Raise :class:`SeedOverlap` naming two ranges of different roles that share a seed.

    Ranges of one role may overlap (two evaluation counts share their first episodes; demonstration sets of one
    learner seed at two counts are nested).
    """
    by_role = {
        role: [r for r in ranges if r.role == role] for role in (DEMONSTRATIONS, VALIDATION, EVALUATION)
    }
    # compared across roles only (thousands of learner seeds stay thousands of comparisons), the evaluation first
    for role, other, consequence in _CONFLICTS:
        for learned in by_role[role]:
            scored = next((r for r in by_role[other] if learned.meets(r)), None)
            if scored is not None:
                raise SeedOverlap(f"{learned.describe()} overlap the {scored.describe()}: {consequence}")
