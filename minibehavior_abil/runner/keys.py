"""What a job's cache keys and row hashes are made of: its config, the data files it reads, the code it runs.

A job's keys cover exactly what its result depends on: its task file, its knowledge base and the shared domain,
the catalog entries of the categories its task uses (:func:`job_inputs`), its config, and the code that makes
its demonstrations, trains its method and evaluates it (:func:`demos_code`, :func:`learner_code`,
:func:`evaluation_code`: static import closures, :mod:`minibehavior_abil.runner.sources`). Adding a task or a
category changes no other task's key (category ids are append-only, so no other task's observations change);
a change to reporting, the CLI or the runner's bookkeeping changes no key at all. docs/architecture.md says
which code each key covers and why.
"""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import json
import sys
from functools import lru_cache
from pathlib import Path
from typing import Any

from minibehavior_abil.domains import DOMAINS, get_domain
from minibehavior_abil.resources import knowledge_dir, knowledge_file, task_file
from minibehavior_abil.runner.sources import PACKAGE, imported_modules, package_graph
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN
from minibehavior_abil.spec.task import load_task
from minibehavior_abil.spec.yamlio import load_yaml


def learner_config(config: Any) -> str:
    """Canonical JSON of a learner config dataclass, without ``seed`` (a row column) and ``device``, and
    without the paper switches left at their default (:func:`~minibehavior_abil.learners.switches.hashed_values`:
    a switch added later changes no key of a default config)."""
    from minibehavior_abil.learners.switches import hashed_values

    values = {k: v for k, v in dataclasses.asdict(config).items() if k not in ("seed", "device")}
    return json.dumps(hashed_values(values), sort_keys=True, default=str)


@lru_cache(maxsize=256)
def job_inputs(task: str, domain: str = DEFAULT_DOMAIN) -> dict[str, Any]:
    """The data a job of ``task`` reads: its task file, its knowledge base (and the shared domain), and the
    catalog entries of the categories its variants use; nothing of any other task.

    Adding a task or a category changes no other task's inputs (category ids are append-only). A task of
    another domain (``domain``, e.g. BabyAI's, which has no catalog) reads its task file,
    ``tasks.task_path(task)`` of the domain's task module, and its knowledge base and domain
    (``knowledge/<suite>/``), if any.
    """
    from minibehavior_abil.files import sha256_file

    files = _knowledge_files(task, domain)
    digests = {name: sha256_file(path) if path.is_file() else "" for name, path in files.items()}
    if domain != DEFAULT_DOMAIN:
        return {"task": sha256_file(get_domain(domain).tasks.task_path(task)), **digests}
    from minibehavior_abil.spec.catalog import load_catalog
    from minibehavior_abil.spec.task import variant_names

    catalog = load_catalog()
    categories = sorted({c for v in variant_names(task) for c, _ in load_task(task, v).objects})
    digests = {"task": sha256_file(task_file(task)), **digests}
    return {**digests, "catalog": {c: dataclasses.asdict(catalog[c]) for c in categories}}


def _knowledge_files(task: str, domain: str) -> dict[str, Path]:
    """A task's knowledge base and the domain beside it: ``knowledge/<task>.yaml`` and the shared domain for
    Mini-BEHAVIOR, ``knowledge/<suite>/`` for another domain."""
    kb = knowledge_file(task)
    folder = kb.parent if domain != DEFAULT_DOMAIN else knowledge_dir()  # Mini-BEHAVIOR's: the root's
    return {"knowledge": kb, "domain": folder / "_domain.yaml"}


@lru_cache(maxsize=1)
def code_hash() -> str:
    """Hash of all of the package's Python sources: the ``code_hash`` column of every row (provenance only).

    No cache key uses it: a key covers the code its result depends on (:func:`demos_code`,
    :func:`learner_code`, :func:`evaluation_code`), so a change to reporting or the CLI re-runs nothing.
    """
    package = Path(__file__).resolve().parents[1]  # the whole minibehavior_abil package
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(str(path.relative_to(package)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


DEMONSTRATION_STORAGE = "minibehavior_abil.data.demos"
"""How demonstrations are written and read back (the Minari layout): part of what a dataset is."""
EVALUATION = "minibehavior_abil.evaluation"
"""The rollout loop and its metrics."""


def _inside(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def code_digest(roots: list[str]) -> str:
    """The digest of the code that running ``roots`` executes (:func:`~minibehavior_abil.runner.sources.code_digest`),
    without the packages of the domains none of the roots is in.

    A domain's package (``minibehavior_abil.babyai``) is imported by no generic layer (an import-linter
    contract); the package ``__init__`` reaches it only to register its gym ids and symbols, which runs none of
    its code for another domain's task. So an edit to BabyAI changes no key of a Mini-BEHAVIOR job (nor of a
    learner), while every key of a BabyAI job, whose roots are in the package, covers it.
    """
    graph = package_graph()
    used = graph.closure(roots)
    packages = [d.package.__name__ for d in DOMAINS.values() if d.package is not None]
    foreign = [p for p in packages if not any(_inside(root, p) for root in roots)]
    return graph.digest(m for m in used if not any(_inside(m, p) for p in foreign))


def _symbols_module(task: str, domain: str) -> str:
    """The module of the symbols factory of the domain the task's knowledge domain file names (``domain:``; a
    key resolved at run time through the symbols registry, so named here as a root)."""
    path = _knowledge_files(task, domain)["domain"]
    data = load_yaml(path)[0] if path.is_file() else None
    key = data.get("domain", DEFAULT_DOMAIN) if isinstance(data, dict) else DEFAULT_DOMAIN
    return get_domain(str(key)).code_roots()["symbols"]


@lru_cache(maxsize=64)
def demos_code(task: str, domain: str = DEFAULT_DOMAIN) -> str:
    """Digest of the code that makes and stores a task's demonstrations: the domain's task module, simulator,
    expert and observation adapter, the knowledge domain's symbols, the dataset storage, and all they import."""
    roots = get_domain(domain).code_roots()
    modules = [roots["tasks"], roots["builder"], roots["expert"], roots["adapter"]]
    return code_digest([*modules, _symbols_module(task, domain), DEMONSTRATION_STORAGE])


@lru_cache(maxsize=64)
def evaluation_code(domain: str = DEFAULT_DOMAIN) -> str:
    """Digest of the code that evaluates a trained policy: the rollout loop, the simulator it builds and the
    task module it loads variants with (the policy's own code is in its training key)."""
    roots = get_domain(domain).code_roots()
    return code_digest([EVALUATION, roots["builder"], roots["adapter"], roots["tasks"]])


@lru_cache(maxsize=64)
def learner_code(method: str) -> str:
    """Digest of the code a method trains and acts with (see :func:`factory_code`)."""
    from minibehavior_abil.learners import learner_factory

    return factory_code(learner_factory(method))


def factory_code(factory: Any) -> str:
    """Digest of the code behind a learner factory.

    A factory of this package: the closure of its module. A plug-in's: the ``version`` it declares (the
    factory's or its module's ``__version__``/``version`` attribute: the author bumps it on every change that
    matters), else every Python file of the top-level package (or the single module) it is defined in; both
    with the closure of the package modules those files import.
    """
    module = inspect.getmodule(factory) or sys.modules[type(factory).__module__]
    name = module.__name__
    if name == PACKAGE or name.startswith(PACKAGE + "."):
        return code_digest([name])
    top = sys.modules.get(name.partition(".")[0], module)
    locations = list(getattr(getattr(top, "__spec__", None), "submodule_search_locations", None) or [])
    files = sorted(p for loc in locations for p in Path(loc).rglob("*.py")) or [Path(str(module.__file__))]
    graph = package_graph()
    used = set().union(
        *(imported_modules(p.read_text(encoding="utf-8"), "", False, graph.files) for p in files)
    )
    declared = getattr(factory, "version", None) or getattr(module, "__version__", None)
    if declared is not None:
        own = f"version {declared}"
    else:
        hasher = hashlib.sha256()
        for path in files:
            hasher.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
        own = hasher.hexdigest()[:16]
    payload = {"plugin": name, "own": own, "package": graph.digest(graph.closure(used))}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:16]


def demos_source(task: str, domain: str = DEFAULT_DOMAIN) -> str:
    """What a task's demonstrations are made from: their code (:func:`demos_code`) and the task's input files
    (:func:`job_inputs`).

    Stored in a dataset's manifest, so that demonstrations cached by other code (a changed expert or
    simulator at the same task version) are regenerated instead of silently reused; a change elsewhere (a
    learner, reporting) keeps them.
    """
    code = demos_code(task, domain)
    payload = json.dumps({"code": code, "inputs": job_inputs(task, domain)}, sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()[:16]
