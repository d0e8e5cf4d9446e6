"""The domains a suite can name (``domain: babyai`` in ``tasks/suites/<name>.yaml``), wired in Python.

A domain is the code that interprets one family of task files: its task module, the gymnasium env built from
a task spec, the expert that records its demonstrations, the observation adapter that writes the learners'
object rows, and the symbols its knowledge bases are checked against. Mini-BEHAVIOR's are the generic layers'
own modules; every other domain is one package (BabyAI: :mod:`minibehavior_abil.babyai`) that plugs into them.
This module is the only place that names them all, as Python references, so the import graph (``lint-imports``,
the cache keys' import closures, refactoring tools) sees every edge; YAML names a domain by its key only.

The knowledge and suite loaders (spec layer) find a domain's symbols by key through
:func:`~minibehavior_abil.spec.knowledge.symbols.register_symbols`, which each domain calls when the package is
imported; tests/test_domains.py checks that the registrations and this table agree.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType, ModuleType
from typing import Any

import gymnasium as gym

import minibehavior_abil.babyai
from minibehavior_abil.babyai import adapter as babyai_adapter
from minibehavior_abil.babyai import task as babyai_task
from minibehavior_abil.babyai.checks import check_task_file as check_babyai_task_file
from minibehavior_abil.babyai.env import BabyAIEnv
from minibehavior_abil.babyai.expert import babyai_expert_episode
from minibehavior_abil.babyai.ids import BABYAI_NAMESPACE
from minibehavior_abil.babyai.symbols import babyai_symbols
from minibehavior_abil.data.episode import Episode
from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.env import checks as env_checks
from minibehavior_abil.env import observations
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.spec import task as minibehavior_task
from minibehavior_abil.spec.checks import DomainTaskCheck, Note
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.gym_ids import MINIBEHAVIOR_NAMESPACE
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN, Symbols
from minibehavior_abil.spec.minibehavior_symbols import minibehavior_symbols
from minibehavior_abil.spec.suite_model import Suite


@dataclass(frozen=True)
class Domain:
    """One domain's code.

    ``tasks``: the module of its task specs (``task_keys()``, ``variant_names(key)``, ``load_task(key,
    variant)``, ``task_path(key)`` or, for Mini-BEHAVIOR, the catalog-aware inputs of the cache keys);
    ``make_env(spec)``: the gymnasium env of one resolved (task, variant); ``expert_episode(spec, seed)``: one
    recorded demonstration; ``adapter``: the module that writes the learners' observation rows;
    ``symbols(catalog)``: the :class:`~minibehavior_abil.spec.knowledge.symbols.Symbols` of its knowledge
    domain; ``check_task_file(path)``: ``abil-bench validate`` of a file of ``tasks/<key>/`` (``None``: its
    task files are Mini-BEHAVIOR's ``tasks/*.yaml``, checked by :mod:`minibehavior_abil.env.checks`);
    ``package``: the package that holds all of the domain's code (``None``: the generic layers, Mini-BEHAVIOR's).
    """

    key: str
    tasks: ModuleType
    make_env: Callable[[Any], gym.Env]
    expert_episode: Callable[[Any, int], Episode]
    adapter: ModuleType
    symbols: Callable[[Any], Symbols]
    check_task_file: DomainTaskCheck | None = None
    package: ModuleType | None = None
    namespace: str = MINIBEHAVIOR_NAMESPACE
    """The gymnasium namespace its registered ids live in."""

    def code_roots(self) -> dict[str, str]:
        """The module of each part (the roots of the cache keys' import closures, ``runner/keys.py``)."""
        return {
            "tasks": self.tasks.__name__,
            "builder": self.make_env.__module__,
            "expert": self.expert_episode.__module__,
            "adapter": self.adapter.__name__,
            "symbols": self.symbols.__module__,
        }


DOMAINS: Mapping[str, Domain] = MappingProxyType(
    {
        DEFAULT_DOMAIN: Domain(
            key=DEFAULT_DOMAIN,
            tasks=minibehavior_task,
            make_env=HouseholdEnv,
            expert_episode=expert_episode,
            adapter=observations,
            symbols=minibehavior_symbols,
        ),
        "babyai": Domain(
            key="babyai",
            tasks=babyai_task,
            make_env=BabyAIEnv,
            expert_episode=babyai_expert_episode,
            adapter=babyai_adapter,
            symbols=babyai_symbols,
            check_task_file=check_babyai_task_file,
            package=minibehavior_abil.babyai,
            namespace=BABYAI_NAMESPACE,
        ),
    }
)
"""Domain key -> its code; a suite or knowledge domain file names one of these keys."""


def get_domain(key: str) -> Domain:
    """The domain registered under ``key``.

    Raises:
        SpecError: an unknown key (naming this module and the valid keys); a suite file's unknown ``domain:``
            is already refused, naming the file and its line, when the suite loads.
    """
    if key not in DOMAINS:
        raise SpecError(__file__, f"unknown domain {key!r}", key="DOMAINS", choices=list(DOMAINS))
    return DOMAINS[key]


def suite_domain(suite: Suite) -> Domain:
    """The domain of a loaded suite."""
    return get_domain(suite.domain)


def validate_paths(
    paths: Iterable[str | Path], note: Note | None = None, warn: Note | None = None
) -> list[SpecError]:
    """``abil-bench validate``: :func:`minibehavior_abil.env.checks.validate_paths` with every domain's check of
    its own task files (``tasks/<key>/``)."""
    checks = {key: d.check_task_file for key, d in DOMAINS.items() if d.check_task_file is not None}
    return env_checks.validate_paths(paths, note=note, warn=warn, domain_checks=checks)


def make_env(task: str, variant: str = "base", **kwargs: Any) -> gym.Env:
    """``gymnasium.make`` of the registered environment of ``task`` (a task key of any suite, e.g.
    ``installing_a_printer`` or BabyAI's ``goto``) and ``variant`` (``base``, ``gen``, ``n3``, ...).

    ``kwargs`` go to ``gymnasium.make`` (``render_mode="rgb_array"``, ``max_episode_steps``, ...).

    Raises:
        ValueError: no registered environment has this task and variant (the message lists the task's variants,
            or says the task is unknown).
    """
    namespaces = {domain.namespace for domain in DOMAINS.values()}
    ours = [spec for spec in gym.registry.values() if spec.namespace in namespaces]
    of_task = [spec for spec in ours if spec.kwargs.get("task") == task]
    for spec in of_task:
        if spec.kwargs.get("variant") == variant:
            return gym.make(spec.id, **kwargs)
    if of_task:
        variants = ", ".join(dict.fromkeys(str(spec.kwargs.get("variant")) for spec in of_task))
        raise ValueError(f"task {task!r} has no variant {variant!r} (valid choices: {variants})")
    raise ValueError(f"unknown task {task!r} (see `abil-bench list`)")
