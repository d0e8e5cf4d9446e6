"""The primitive actions the paper's BC and DT scripts let each task choose from, from ``paper_actions.csv``.

The file is package data taken from the reference study of the paper's code (its per-task action lists,
``lturn``/``rturn`` named ``left``/``right`` as ours). ``paper_actions`` is the paper's subset; ``added`` lists
the actions our task needs beyond it because of a fix of the engine or the layout (``why_added`` says which:
the lemon must really be sliced, the cabinet really opened, items picked from level 2), so that the ``paper``
action set measures the restriction itself, not a task made unsolvable. Tasks the paper did not run have no row.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from types import MappingProxyType

ACTIONS_CSV = "paper_actions.csv"


@lru_cache(maxsize=1)
def _table() -> Mapping[str, tuple[str, ...]]:
    text = (resources.files("minibehavior_abil.paper") / ACTIONS_CSV).read_text(encoding="utf-8")
    return MappingProxyType(
        {
            row["task"]: tuple(row["paper_actions"].split()) + tuple(row["added"].split())
            for row in csv.DictReader(text.splitlines())
        }
    )


def paper_actions(task: str) -> tuple[str, ...] | None:
    """The action names the paper's BC/DT could choose on ``task`` (plus those our task adds), or ``None``.

    >>> paper_actions("opening_packages")
    ('forward', 'left', 'right', 'open')
    >>> paper_actions("storing_food") is None
    True
    """
    return _table().get(task)


def tasks_with_actions() -> tuple[str, ...]:
    """The tasks ``paper_actions.csv`` has a row for."""
    return tuple(_table())
