"""minibehavior-abil: Mini-BEHAVIOR household tasks as data, experts, and BC / DT / ABIL learners.

Importing the package registers every (task, variant) found in ``tasks/`` with gymnasium under the
``MiniBehavior`` namespace, e.g. ``gymnasium.make("MiniBehavior/InstallingAPrinter-v0")``, and every BabyAI
level of ``tasks/babyai/`` under ``AbilBabyAI``, e.g. ``gymnasium.make("AbilBabyAI/GoTo-Gen-v0")``.
"""

from __future__ import annotations

from minibehavior_abil.version import __version__ as __version__


def _register() -> None:
    # Registration reads only the ids each task file declares (no validation, no pydantic), because every
    # process that imports the package pays it; it is idempotent, so importing twice is harmless.
    # Each domain's knowledge symbols are registered by key for the knowledge and suite loaders.
    from minibehavior_abil.babyai.registration import register_babyai
    from minibehavior_abil.env.registration import register_envs
    from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN, register_symbols
    from minibehavior_abil.spec.minibehavior_symbols import minibehavior_symbols

    register_envs()
    register_symbols(DEFAULT_DOMAIN, minibehavior_symbols)
    register_babyai()


_register()
