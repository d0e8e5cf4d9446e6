"""Register every BabyAI (task, variant) with gymnasium, beside the Mini-BEHAVIOR ids (namespace ``AbilBabyAI``).

Registration reads only the ids each file declares
(:func:`~minibehavior_abil.spec.gym_ids.declared_babyai_ids`), so it is cheap and never raises: a broken task
file is registered under the ids it declares (``gymnasium.make`` of one raises the file's
:class:`~minibehavior_abil.spec.errors.SpecError`, as for Mini-BEHAVIOR), and ``abil-bench validate`` reports
it; a file without a ``name`` declares no id and is not registered.
"""

from __future__ import annotations

from minibehavior_abil.env.registration import register_declared
from minibehavior_abil.spec.gym_ids import babyai_task_files, declared_babyai_ids

ENTRY_POINT = "minibehavior_abil.babyai.env:BabyAIEnv"


def register_babyai_envs() -> list[str]:
    """Register the ids of every BabyAI task file; idempotent. Returns them, by task, then variant order."""
    return register_declared(((path, declared_babyai_ids(path)) for path in babyai_task_files()), ENTRY_POINT)
