"""Register every (task, variant) found in ``tasks/`` with gymnasium (namespace ``MiniBehavior``).

Registration reads only the ids each file declares (:func:`~minibehavior_abil.spec.gym_ids.declared_ids`), so
it is cheap and never raises (design D2'): a task file that does not load is registered under the ids it
declares like any other, and ``gymnasium.make`` of one of them raises that file's
:class:`~minibehavior_abil.spec.errors.SpecError` (from :class:`~minibehavior_abil.env.household.HouseholdEnv`),
while every healthy task stays usable.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import gymnasium as gym

from minibehavior_abil.spec.gym_ids import DeclaredIds, declared_ids, task_files

ENTRY_POINT = "minibehavior_abil.env.household:HouseholdEnv"


def register_envs() -> list[str]:
    """Register the ids of every task file; idempotent. Returns them, sorted by task, then variant order.

    The ids of a broken file are registered and returned too: only making one tells that it is broken.
    """
    return register_declared(((path, declared_ids(path)) for path in task_files()), ENTRY_POINT)


def register_declared(files: Iterable[tuple[Path, DeclaredIds]], entry_point: str) -> list[str]:
    """Register each file's declared ``(gym id, variant)`` pairs with ``entry_point`` (built with the file's
    task key and the variant); idempotent. Returns the ids in the order given. Shared by every suite."""
    ids = []
    for path, declared in files:
        for env_id, variant in declared:
            if env_id not in gym.registry:
                gym.register(
                    id=env_id,
                    entry_point=entry_point,
                    kwargs={"task": path.stem, "variant": variant},
                    max_episode_steps=None,
                    disable_env_checker=False,
                )
            ids.append(env_id)
    return ids
