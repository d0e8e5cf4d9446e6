"""Register every (task, variant) found in ``tasks/`` with gymnasium (namespace ``MiniBehavior``)."""

from __future__ import annotations

import gymnasium as gym

from minibehavior_abil.spec.task import all_specs

ENTRY_POINT = "minibehavior_abil.env.household:HouseholdEnv"


def register_envs() -> list[str]:
    """Register all ids; idempotent. Returns the ids (sorted by task, then variant order)."""
    ids = []
    for spec in all_specs():
        if spec.gym_id not in gym.registry:
            gym.register(
                id=spec.gym_id,
                entry_point=ENTRY_POINT,
                kwargs={"task": spec.key, "variant": spec.variant},
                max_episode_steps=None,
                disable_env_checker=False,
            )
        ids.append(spec.gym_id)
    return ids
