"""The ABIL paper's numbers per suite, mapped onto our splits and variants.

The tables are data in ``minibehavior_abil/paper/``: the paper's results per suite (``abil_paper_minibehavior.csv``,
``abil_paper_babyai.csv``) and
which of our variants each compositional setting evaluates (``compositional_variants.csv``).
"""

from __future__ import annotations

import csv
import os
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING

from minibehavior_abil.reporting.rows import LeaderboardError

if TYPE_CHECKING:
    import pandas as pd

PAPER_COLUMNS = ("table", "task", "setting", "method", "success_mean", "success_std", "note")
PAPER_METHODS: tuple[str, ...] = ("bc", "dt", "abil-bc", "abil-dt")
"""The paper's methods that this suite re-runs, in the paper's order (PDSketch is in the paper only)."""
PAPER_CSV = "abil_paper_{suite}.csv"
COMPOSITIONAL_CSV = "compositional_variants.csv"


@lru_cache(maxsize=1)
def compositional_variants() -> Mapping[str, Mapping[int, str]]:
    """Task -> evaluated object count -> our variant name, from ``paper/compositional_variants.csv``.

    For example ``opening_packages`` evaluates 1, 2, 3 packages on ``n1``, ``base`` (two packages), ``n3``.
    """
    table: dict[str, dict[int, str]] = {}
    text = (resources.files("minibehavior_abil.paper") / COMPOSITIONAL_CSV).read_text(encoding="utf-8")
    for record in csv.DictReader(text.splitlines()):
        table.setdefault(record["task"], {})[int(record["objects"])] = record["variant"]
    return MappingProxyType({task: MappingProxyType(counts) for task, counts in table.items()})


def load_paper_results(
    path: str | os.PathLike[str] | None = None, suite: str = "minibehavior"
) -> pd.DataFrame:
    """The ABIL paper's numbers for ``suite``, mapped onto our splits and variants.

    Args:
        path: a CSV with columns ``table, task, setting, method, success_mean, success_std, note``; by default
            the suite's copy shipped in ``minibehavior_abil/paper/`` (none shipped: an empty table).
        suite: whose shipped copy to read when ``path`` is None.

    Returns:
        One row per paper cell (tables ``main``, ``compositional``, ``timing``) with the added columns
        ``split``, ``train_variant``, ``eval_variant`` and ``objects`` (evaluated object count, compositional
        only). ``basic`` -> split ``basic``, eval ``base``; ``gen`` -> split ``gen``, eval ``gen``;
        ``n<k>_train``/``n<k>_eval`` -> split ``compositional``, train ``n1``, eval per
        :func:`compositional_variants`; ``eval_<variant>`` -> split ``compositional``, train ``base``, eval
        ``<variant>`` (BabyAI). Unreadable means are NaN; ``note`` is ``""`` when absent.

    Raises:
        LeaderboardError: the file is unreadable or has unknown columns, numbers, settings or tasks.
    """
    if path is None:
        shipped = resources.files("minibehavior_abil.paper") / PAPER_CSV.format(suite=suite)
        if not shipped.is_file():
            return read_paper(None)
        with resources.as_file(shipped) as file:
            return read_paper(Path(file))
    return read_paper(Path(path))


def read_paper(path: Path | None) -> pd.DataFrame:
    """Load one paper CSV (see ``load_paper_results``); raises ``LeaderboardError`` naming the file.

    ``None`` gives the empty table (a suite the paper does not report).
    """
    import pandas as pd

    columns = list(PAPER_COLUMNS)
    order = ["table", "task", "setting", "method", "split", "train_variant", "eval_variant", "objects"]
    if path is None:
        return pd.DataFrame({name: pd.Series(dtype=object) for name in [*order, *columns[4:]]})
    try:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False)
        if list(frame.columns) != columns:
            raise ValueError(f"expected the columns {', '.join(columns)}, got {', '.join(frame.columns)}")
        for name in ("success_mean", "success_std"):
            cells = frame[name]
            frame[name] = pd.to_numeric(cells.mask(cells.str.strip() == ""), errors="raise").astype(float)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise LeaderboardError(f"{path}: cannot read the paper's results ({exc})") from None
    settings = frame[["table", "task", "setting"]].itertuples(index=False)
    mapped = [_map_setting(path, index + 2, *cells) for index, cells in enumerate(settings)]
    for position, name in enumerate(("split", "train_variant", "eval_variant")):
        frame[name] = [cells[position] for cells in mapped]
    frame["objects"] = pd.array([cells[3] for cells in mapped], dtype="Int64")
    return frame[[*order, "success_mean", "success_std", "note"]]


def _map_setting(
    path: Path, line: int, table: str, task: str, setting: str
) -> tuple[str, str, str, int | None]:
    if table in ("main", "timing") and setting in ("basic", "gen"):
        return setting, "base", "base" if setting == "basic" else "gen", None
    if table == "compositional" and setting.startswith("eval_"):
        return "compositional", "base", setting.removeprefix("eval_"), None
    if table == "compositional" and setting in ("n1_train", "n2_eval", "n3_eval"):
        count = int(setting[1])
        variants = compositional_variants().get(task)
        if variants is None:
            raise LeaderboardError(f"{path}, line {line}: no variant mapping for compositional task {task!r}")
        return "compositional", variants[1], variants[count], count
    raise LeaderboardError(f"{path}, line {line}: unknown setting {setting!r} in table {table!r}")
