"""Where the BabyAI task files live and the gymnasium ids they declare (namespace ``AbilBabyAI``).

Read without validating a file, like Mini-BEHAVIOR's (:mod:`minibehavior_abil.spec.gym_ids`), because the
package import registers these ids: this module imports no pydantic and parses no spec.
:class:`~minibehavior_abil.babyai.task.BabyTaskSpec` builds its ``gym_id`` with :func:`babyai_gym_id`.
"""

from __future__ import annotations

from pathlib import Path

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec.gym_ids import BASE, DeclaredIds, declared_fields, task_files_in

BABYAI_NAMESPACE = "AbilBabyAI"
"""The gymnasium namespace of the BabyAI suite (Mini-BEHAVIOR's is ``MiniBehavior``)."""


def babyai_gym_id(name: str, variant: str = BASE, version: int = 0) -> str:
    """A BabyAI id: ``AbilBabyAI/<Name>[-<Variant>]-v<version>`` (the variant capitalised, not camel-cased).

    >>> babyai_gym_id("GoTo", "gen")
    'AbilBabyAI/GoTo-Gen-v0'
    """
    suffix = "" if variant == BASE else "-" + variant.capitalize()
    return f"{BABYAI_NAMESPACE}/{name}{suffix}-v{version}"


def babyai_dir() -> Path:
    """``<root>/tasks/babyai``."""
    return tasks_dir() / "babyai"


def babyai_task_files() -> list[Path]:
    """Every BabyAI task file (``tasks/babyai/*.yaml``)."""
    return task_files_in(babyai_dir())


def declared_babyai_ids(path: Path) -> DeclaredIds:
    """The ids a BabyAI task file declares; none when it gives no ``name`` (the id has no default name)."""
    name, version, variants = declared_fields(path)
    if name is None:
        return ()
    return tuple((babyai_gym_id(name, v, version), v) for v in variants)
