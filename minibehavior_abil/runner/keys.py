"""What a job's cache key and row hashes are made of: its learner config, the data files it reads, the code.

A job's key covers exactly what it reads (issue 9.4): its task file, its knowledge base and the shared domain,
the catalog entries of the categories its task uses, its config and the code (the package's Python sources).
Adding a task or a category changes no other task's key, and category ids are append-only, so no other task's
observations change either.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
from functools import lru_cache
from pathlib import Path
from typing import Any

from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.task import load_task


def learner_config(config: Any) -> str:
    """Canonical JSON of a learner config dataclass, without ``seed`` (a row column) and ``device``."""
    values = {k: v for k, v in dataclasses.asdict(config).items() if k not in ("seed", "device")}
    return json.dumps(values, sort_keys=True, default=str)


MINIBEHAVIOR_TASKS = "minibehavior_abil.spec.task"


@lru_cache(maxsize=256)
def job_inputs(task: str, tasks_module: str = MINIBEHAVIOR_TASKS) -> dict[str, Any]:
    """The data a job of ``task`` reads: its task file, its knowledge base (and the shared domain), and the
    catalog entries of the categories its variants use; nothing of any other task.

    Adding a task or a category changes no other task's inputs (category ids are append-only). A task of
    another suite's task module (``tasks_module``, e.g. BabyAI's, which has no catalog) reads its task file,
    ``tasks_module.task_path(task)``, and its knowledge base and domain (``knowledge/<suite>/``), if any.
    """
    from minibehavior_abil.files import sha256_file
    from minibehavior_abil.resources import knowledge_file

    if tasks_module != MINIBEHAVIOR_TASKS:
        kb = knowledge_file(task)
        files = {"knowledge": kb, "domain": kb.parent / "_domain.yaml"}
        digests = {name: sha256_file(path) if path.is_file() else "" for name, path in files.items()}
        return {"task": sha256_file(importlib.import_module(tasks_module).task_path(task)), **digests}
    from minibehavior_abil.spec.catalog import load_catalog
    from minibehavior_abil.spec.task import variant_names

    catalog = load_catalog()
    categories = sorted({c for v in variant_names(task) for c, _ in load_task(task, v).objects})
    files = {
        "task": tasks_dir() / f"{task}.yaml",
        "knowledge": knowledge_dir() / f"{task}.yaml",
        "domain": knowledge_dir() / "_domain.yaml",
    }
    digests = {name: sha256_file(path) if path.is_file() else "" for name, path in files.items()}
    return {**digests, "catalog": {c: dataclasses.asdict(catalog[c]) for c in categories}}


@lru_cache(maxsize=1)
def code_hash() -> str:
    """Hash of the package's Python sources: the code column of every row and part of every cache key.

    Data files are not in it (each job's key names the files it reads, :func:`job_inputs`), so adding a task
    re-runs nothing else; a change to a learner or the simulator re-runs everything.
    """
    package = Path(__file__).resolve().parents[1]  # the whole minibehavior_abil package
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(str(path.relative_to(package)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def demos_source(task: str, tasks_module: str = MINIBEHAVIOR_TASKS) -> str:
    """What a task's demonstrations are made from: the code and the task's input files (:func:`job_inputs`).

    Stored in a dataset's manifest, so that demonstrations cached by other code (a changed expert or
    simulator at the same task version) are regenerated instead of silently reused.
    """
    payload = json.dumps({"code": code_hash(), "inputs": job_inputs(task, tasks_module)}, sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()[:16]
