"""Register every BabyAI (task, variant) with gymnasium, beside the Mini-BEHAVIOR ids (namespace ``AbilBabyAI``).

Registration never raises: a broken task file is skipped here and reported by ``abil-bench validate`` and by
``gym.make`` of its id (which then does not exist).
"""

from __future__ import annotations

import gymnasium as gym

from minibehavior_abil.spec.babyai import parse_task_file, task_files
from minibehavior_abil.spec.errors import SpecError

ENTRY_POINT = "minibehavior_abil.env.babyai.env:BabyAIEnv"


def register_babyai_envs() -> list[str]:
    """Register all BabyAI ids; idempotent. Returns the ids of the healthy task files."""
    ids = []
    for path in task_files():
        try:
            specs = parse_task_file(path)
        except SpecError:
            continue
        for spec in specs:
            if spec.gym_id not in gym.registry:
                gym.register(
                    id=spec.gym_id,
                    entry_point=ENTRY_POINT,
                    kwargs={"task": spec.key, "variant": spec.variant},
                    disable_env_checker=False,
                )
            ids.append(spec.gym_id)
    return ids
