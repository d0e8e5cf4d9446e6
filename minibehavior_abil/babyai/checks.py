"""``abil-bench validate`` of a BabyAI task file with the engine: parsed, then laid out on minigrid's level.

The Mini-BEHAVIOR counterpart is :mod:`minibehavior_abil.env.checks` (which samples layouts); the file dispatch
is :mod:`minibehavior_abil.spec.checks`, which gets this check from :func:`minibehavior_abil.domains.validate_paths`.
A module of its own, so that the env's import closure (a root of the demonstrations' cache key) does not
include the validation machinery.
"""

from __future__ import annotations

from pathlib import Path

from minibehavior_abil.babyai.env import BabyAIEnv
from minibehavior_abil.babyai.task import parse_task_file
from minibehavior_abil.env.checks import SAMPLE_SEEDS
from minibehavior_abil.spec.errors import SpecError


def check_task_file(path: Path) -> list[SpecError]:
    """Parse a BabyAI task file, then lay out every variant with the seeds Mini-BEHAVIOR's layouts are sampled
    with (:data:`~minibehavior_abil.env.checks.SAMPLE_SEEDS`) on minigrid's level."""
    errors = []
    for spec in parse_task_file(path):
        try:
            env = BabyAIEnv(spec)
            for seed in SAMPLE_SEEDS:
                env.reset(seed=seed)
        except Exception as exc:  # an engine failure on valid-looking data is still a problem of this file
            errors.append(
                SpecError(path, f"cannot build variant {spec.variant!r}: {type(exc).__name__}: {exc}")
            )
    return errors
