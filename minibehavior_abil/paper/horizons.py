"""The paper's evaluation horizons (``MAX_STEPS``) per task and variant, from ``paper_horizons.csv``.

The file is package data taken from the reference study of the paper's code (its BC/DT and ABIL scripts):
``paper_horizon`` is the BC/DT scripts' cap, ``abil_paper_horizon`` the ABIL scripts' (the same except
boxing_books_up_for_storage, 110 against 100). BabyAI's rows are the paper's 30-step cap on every level. Tasks
the paper did not run (the five Mini-BEHAVIOR tasks beyond its fifteen) have no row.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from types import MappingProxyType

HORIZONS_CSV = "paper_horizons.csv"
ABIL_SCRIPT_METHODS = frozenset({"abil-bc", "abil-dt", "abil-oracle"})
"""Methods evaluated at the ABIL scripts' horizon (abil-oracle is ABIL on true atoms); every other method at
the BC/DT scripts'."""


@lru_cache(maxsize=1)
def _table() -> Mapping[tuple[str, str], tuple[int, int]]:
    text = (resources.files("minibehavior_abil.paper") / HORIZONS_CSV).read_text(encoding="utf-8")
    return MappingProxyType(
        {
            (row["task"], row["variant"]): (int(row["paper_horizon"]), int(row["abil_paper_horizon"]))
            for row in csv.DictReader(text.splitlines())
        }
    )


def paper_horizon(task: str, variant: str, method: str) -> int | None:
    """The paper's ``MAX_STEPS`` for ``method`` on ``(task, variant)``, or ``None`` where the paper has none.

    >>> paper_horizon("sorting_books", "gen", "bc"), paper_horizon("boxing_books_up_for_storage", "base", "abil-bc")
    (80, 110)
    >>> paper_horizon("storing_food", "base", "bc") is None
    True
    """
    horizons = _table().get((task, variant))
    if horizons is None:
        return None
    return horizons[1] if method in ABIL_SCRIPT_METHODS else horizons[0]
