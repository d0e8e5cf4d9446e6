"""Read the ABIL paper's Mini-BEHAVIOR results CSV and map its settings onto our splits and variants.

The public entry point is :func:`minibehavior_abil.leaderboard.load_paper_results`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from minibehavior_abil.leaderboard import PAPER_COMPOSITIONAL_VARIANTS, LeaderboardError

if TYPE_CHECKING:
    import pandas as pd

PAPER_COLUMNS = ("table", "task", "setting", "method", "success_mean", "success_std", "note")


def read_paper(path: Path | None) -> pd.DataFrame:
    """Load one paper CSV (see ``load_paper_results``); raises ``LeaderboardError`` naming the file.

    ``None`` gives the empty table (a suite the paper does not report).
    """
    import pandas as pd

    columns = list(PAPER_COLUMNS)
    if path is None:
        order = ["table", "task", "setting", "method", "split", "train_variant", "eval_variant", "objects"]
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
    order = ["table", "task", "setting", "method", "split", "train_variant", "eval_variant", "objects"]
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
        variants = PAPER_COMPOSITIONAL_VARIANTS.get(task)
        if variants is None:
            raise LeaderboardError(f"{path}, line {line}: no variant mapping for compositional task {task!r}")
        return "compositional", variants[1], variants[count], count
    raise LeaderboardError(f"{path}, line {line}: unknown setting {setting!r} in table {table!r}")
