"""Register every (task, variant) found in ``tasks/`` with gymnasium (namespace ``MiniBehavior``).

Registration never raises (design D2'): a task file that does not load is still registered under the ids it
declares, so ``gymnasium.make`` of one of them raises that file's :class:`~minibehavior_abil.spec.errors.SpecError`
(from :class:`~minibehavior_abil.env.household.HouseholdEnv`), while every healthy task stays usable.
"""

from __future__ import annotations

import gymnasium as gym

from minibehavior_abil.spec.registry import scan_tasks

ENTRY_POINT = "minibehavior_abil.env.household:HouseholdEnv"


def _register(env_id: str, task: str, variant: str) -> None:
    if env_id not in gym.registry:
        gym.register(
            id=env_id,
            entry_point=ENTRY_POINT,
            kwargs={"task": task, "variant": variant},
            max_episode_steps=None,
            disable_env_checker=False,
        )


def register_envs() -> list[str]:
    """Register all ids; idempotent. Returns the healthy ids (sorted by task, then variant order).

    Broken task files are registered too (their ``gym.make`` raises the file's error) but not returned.
    """
    scan = scan_tasks()
    for spec in scan.specs:
        _register(spec.gym_id, spec.key, spec.variant)
    for broken in scan.broken:
        for env_id, variant in broken.gym_ids:
            _register(env_id, broken.key, variant)
    return [spec.gym_id for spec in scan.specs]
