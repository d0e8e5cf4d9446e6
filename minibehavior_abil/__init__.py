"""minibehavior-abil: Mini-BEHAVIOR household tasks as data, experts, and BC / DT / ABIL learners.

Importing the package registers every (task, variant) found in ``tasks/`` with gymnasium under the
``MiniBehavior`` namespace, e.g. ``gymnasium.make("MiniBehavior/InstallingAPrinter-v0")``, and every BabyAI
level of ``tasks/babyai/`` under ``AbilBabyAI``, e.g. ``gymnasium.make("AbilBabyAI/GoTo-Gen-v0")``.

The public API is :data:`__all__` (docs/usage.md, "Python API"): making an environment (:func:`make_env`), loading a
task or a suite, running a suite, demonstrations, the learner registry and the evaluation. Its names are
loaded on first use (PEP 562 ``__getattr__``), so ``import minibehavior_abil`` stays cheap: it imports neither
torch nor the runner (``benchmarks/import_time.py``). ``from minibehavior_abil import run_suite`` works as
usual; type checkers read the ``TYPE_CHECKING`` block below.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from minibehavior_abil._version import __version__

_API: dict[str, str] = {
    "make_env": "minibehavior_abil.domains",
    "load_task": "minibehavior_abil.spec.task",
    "task_keys": "minibehavior_abil.spec.task",
    "load_suite": "minibehavior_abil.spec.suite",
    "HouseholdEnv": "minibehavior_abil.env.household",
    "RunOptions": "minibehavior_abil.runner.options",
    "plan_jobs": "minibehavior_abil.runner.plan",
    "run_suite": "minibehavior_abil.runner.suite",
    "prepare_suite": "minibehavior_abil.runner.suite",
    "get_or_create_demos": "minibehavior_abil.data.demos",
    "load_demos": "minibehavior_abil.data.demos",
    "load_minari_dataset": "minibehavior_abil.data.demos",
    "expert_episode": "minibehavior_abil.data.expert_episodes",
    "get_learner": "minibehavior_abil.learners",
    "learner_names": "minibehavior_abil.learners",
    "make_config": "minibehavior_abil.runner.configs",
    "evaluate": "minibehavior_abil.evaluation",
}
"""Each lazily loaded public name -> the module that defines it (read only by :func:`__getattr__`)."""

__all__ = [
    "__version__",
    "make_env",
    "load_task",
    "task_keys",
    "load_suite",
    "HouseholdEnv",
    "RunOptions",
    "plan_jobs",
    "run_suite",
    "prepare_suite",
    "get_or_create_demos",
    "load_demos",
    "load_minari_dataset",
    "expert_episode",
    "get_learner",
    "learner_names",
    "make_config",
    "evaluate",
]

if TYPE_CHECKING:  # the same names for type checkers and IDEs; never executed
    from minibehavior_abil.data.demos import get_or_create_demos, load_demos, load_minari_dataset
    from minibehavior_abil.data.expert_episodes import expert_episode
    from minibehavior_abil.domains import make_env
    from minibehavior_abil.env.household import HouseholdEnv
    from minibehavior_abil.evaluation import evaluate
    from minibehavior_abil.learners import get_learner, learner_names
    from minibehavior_abil.runner.configs import make_config
    from minibehavior_abil.runner.options import RunOptions
    from minibehavior_abil.runner.plan import plan_jobs
    from minibehavior_abil.runner.suite import prepare_suite, run_suite
    from minibehavior_abil.spec.suite import load_suite
    from minibehavior_abil.spec.task import load_task, task_keys


def __getattr__(name: str) -> Any:
    """Load a public name of :data:`_API` from its module on first access (then it is a plain attribute)."""
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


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
