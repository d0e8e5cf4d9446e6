"""Grounding on what the observation shows (``grounding="observed"``, a switch of :mod:`..switches`).

By default ABIL grounds its knowledge base on the task variant's declared instances (``spec.instances()``).
Observed grounding takes the instances and their categories from an observation instead: every row the
observation shows (``mask`` True) is an instance of the category in its category column, named
``<category>_<k>`` in row order, and nothing else exists.
The task's init and goal formulas
(what to achieve, how the sampler places things) are kept, grounded on the observed instances; an init atom
naming an instance that is not observed is dropped. Where the goal then needs nothing ABIL knows of (every goal
object hidden), the knowledge base cannot be grounded and the fit says so.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.task import TaskSpec

CATEGORY = 0
"""The category column of an observation's ``objects``."""


@dataclass(frozen=True)
class ObservedTask:
    """A task spec whose objects are the observed ones, and each observed instance's observation row."""

    spec: Any
    """The task spec with ``objects`` the observed categories and counts and the init atoms that name only
    observed instances (or categories)."""
    rows: Mapping[str, int]
    """Instance name -> its row in the observation."""
    labels: Mapping[str, str]
    """Instance name -> the environment's name of its row (privileged: for the init atoms, which name
    instances so, and for scoring perception against the true facts; never for acting)."""

    @property
    def key(self) -> tuple[tuple[str, int], ...]:
        """What was observed: (instance, row) pairs; equal for observations showing the same rows."""
        return tuple(sorted(self.rows.items(), key=lambda item: item[1]))


def observed_task(spec: Any, obs: Mapping[str, Any]) -> ObservedTask:
    """The instances ``obs`` (one unbatched observation dict) shows, as an :class:`ObservedTask` of ``spec``."""
    if not isinstance(spec, TaskSpec):
        raise ValueError(
            f"grounding='observed' reads Mini-BEHAVIOR's category ids and task init; {spec.key!r} is a "
            f"{type(spec).__name__} (use grounding='spec')"
        )
    catalog = load_catalog()
    objects, shown = np.asarray(obs["objects"]), np.asarray(obs["mask"]).astype(bool)
    counts: dict[str, int] = {}
    rows: dict[str, int] = {}
    for row in np.flatnonzero(shown):
        category = catalog.by_index(int(objects[row, CATEGORY])).name
        rows[f"{category}_{counts.get(category, 0)}"] = int(row)
        counts[category] = counts.get(category, 0) + 1
    # The environment's label of each shown row (privileged, like the facts): it translates the init atoms,
    # which name instances by label, and the facts the diagnostics score perception against.
    labels = {name: spec.instances()[row][0] for name, row in rows.items()}
    wrong = [
        (name, label) for name, label in labels.items() if name.rsplit("_", 1)[0] != label.rsplit("_", 1)[0]
    ]
    if wrong:
        raise ValueError(
            f"grounding='observed': row {rows[wrong[0][0]]} shows a {wrong[0][0]!r}, not {wrong[0][1]!r}"
        )
    renamed = {label: name for name, label in labels.items()}
    known = set(renamed) | set(counts)
    init = tuple(logic.substitute(expr, renamed) for expr in spec.init if _names_only(expr, known))
    return ObservedTask(replace(spec, objects=tuple(counts.items()), init=init), rows, labels)


def _names_only(expr: logic.Expr, known: set[str]) -> bool:
    """Whether every constant argument of ``expr`` (not a ``?variable``) is an observed instance or category."""
    return all(arg.startswith("?") or arg in known for fact in logic.atoms(expr) for arg in fact[1:])


def first_observation(episode: Any) -> dict[str, np.ndarray]:
    """The first observation of a demonstration (its ``observations`` arrays' row 0)."""
    return {k: np.asarray(v)[0] for k, v in episode.observations.items()}
