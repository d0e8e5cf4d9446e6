"""minibehavior-abil: Mini-BEHAVIOR household tasks as data, experts, and BC / DT / ABIL learners.

Importing the package registers every (task, variant) found in ``tasks/`` with gymnasium under the
``MiniBehavior`` namespace, e.g. ``gymnasium.make("MiniBehavior/InstallingAPrinter-v0")``.
"""

from __future__ import annotations

__version__ = "0.1.0"


def _register() -> None:
    # Registration reads the task YAMLs once; it is idempotent, so importing twice is harmless.
    from minibehavior_abil.env.registration import register_envs

    register_envs()


_register()
