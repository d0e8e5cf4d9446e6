"""minibehavior-abil: Mini-BEHAVIOR household tasks as data, experts, and BC / DT / ABIL learners.

Importing the package registers every (task, variant) found in ``tasks/`` with gymnasium under the
``MiniBehavior`` namespace, e.g. ``gymnasium.make("MiniBehavior/InstallingAPrinter-v0")``, and every BabyAI
level of ``tasks/babyai/`` under ``AbilBabyAI``, e.g. ``gymnasium.make("AbilBabyAI/GoTo-Gen-v0")``.
"""

from __future__ import annotations

__version__ = "0.1.0"


def _register() -> None:
    # Registration reads only the ids each task file declares (no validation, no pydantic), because every
    # process that imports the package pays it; it is idempotent, so importing twice is harmless.
    from minibehavior_abil.babyai.registration import register_babyai_envs
    from minibehavior_abil.env.registration import register_envs

    register_envs()
    register_babyai_envs()


_register()
