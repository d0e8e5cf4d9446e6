"""Leaderboard rows: the CSV schema, reading it, atomic upserts, and the constants every report shares.

``leaderboard/<suite>.csv`` (the suite's protocol preset) and ``leaderboard/<suite>-<preset>.csv`` (every other
preset, see :meth:`minibehavior_abil.spec.suite_model.Suite.leaderboard_stem`) hold one :class:`ResultRow` per key
(:data:`KEY_COLUMNS`). A rerun replaces its own
rows (:func:`upsert_rows`). The markdown (``markdown.py``) and figures (``plots.py``) read rows through here;
``leaderboard.py`` puts them together.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import numbers
import operator
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from minibehavior_abil.files import atomic_write_bytes

METHOD_ORDER: tuple[str, ...] = ("bc", "dt", "abil-bc", "abil-dt", "abil-oracle", "expert")
"""Column order of methods in every table; other methods follow alphabetically."""
MAIN_SPLITS: tuple[tuple[str, str], ...] = (("basic", "Basic"), ("gen", "Gen"))
"""The splits of the paper's main table, with their column labels."""
DATA_EFFICIENCY_SPLIT = "data_efficiency"


class LeaderboardError(Exception):
    """A leaderboard file is missing, malformed or inconsistent; the message names the file and the problem."""


@dataclasses.dataclass(frozen=True)
class ResultRow:
    """One evaluated run: a method trained once (seed) and evaluated on one (split, task, variant).

    Key (see :data:`KEY_COLUMNS`): ``suite, suite_version, preset, split, task, task_version, train_variant,
    eval_variant, method, learner_config_hash, seed, demos, perturbation, severity, perturbation_seed``.
    ``preset`` names the budget the row was run with and ``learner_config_hash`` the learner's effective config
    (seed excluded), so rows of different budgets or ``--set`` overrides never replace, nor get averaged with,
    each other. ``demos`` (demonstrations per task used for training) is part of the key so that a
    ``data_efficiency`` split can hold several budgets for one seed. ``perturbation`` (a kind of
    ``knowledge/_perturbations.yaml``, or ``none``), ``severity`` (0 when none) and ``perturbation_seed`` name the
    knowledge base the learner used (the ``kb_robustness`` split).

    Values: ``episodes`` evaluated; ``success_rate`` and ``goal_fraction`` (mean over episodes, in [0, 1]);
    ``mean_steps``; ``seconds_per_episode`` (wall clock per evaluated episode); ``train_seconds``;
    ``grounding_accuracy`` (ABIL: perception vs true atoms; NaN where not applicable); ``config_hash`` (what was
    computed: task, variants, method, learner config, seed, demonstration and evaluation seeds; equal hashes are
    the same experiment); ``code_hash`` (with which code: the package's Python sources); ``package_version``;
    ``git_commit``; ``date`` (ISO 8601); ``kb_fit_explained`` and ``kb_fit_mean_cost`` (ABIL: share of the
    training demonstrations its KB explains at zero abduction cost on the true atoms, and the mean cost; NaN
    where not applicable); ``cpu_model``, ``torch_version`` and ``torch_threads`` (where the job ran: across CPUs
    floating point can move a cell; empty, and 0 threads, in rows written before these columns; the machine that
    trained the policy); ``train_cpu_seconds`` and ``eval_cpu_seconds`` (CPU time of the worker process that
    trained the policy and evaluated this variant: unlike wall seconds, hardly moved by other load on the
    machine); ``paper_horizon_success`` (the share of the same episodes whose goal held within the paper's
    ``MAX_STEPS``, :func:`minibehavior_abil.paper.horizons.paper_horizon`; NaN where the paper has no horizon
    for the task, where ours is shorter than the paper's, and in rows written before the column); ``abduction_starts`` and ``abduction_unexplained`` (ABIL:
    perception starts tried, one unless the first failed, and the evidenced operators or bindings the kept start's abduction still leaves unexplained:
    above 0, a training that is going to fail says so from its training data alone; 0 and 0 without abduction,
    and in rows written before these columns).
    Time and step values may be NaN when unknown.

    Values are coerced on construction (numpy scalars become ``int``/``float``); a wrong type raises
    ``TypeError`` and a value out of range raises ``ValueError``.
    """

    suite: str
    suite_version: int
    preset: str
    split: str
    task: str
    task_version: int
    train_variant: str
    eval_variant: str
    method: str
    learner_config_hash: str
    seed: int
    demos: int
    perturbation: str = dataclasses.field(default="none", kw_only=True)
    severity: int = dataclasses.field(default=0, kw_only=True)
    perturbation_seed: int = dataclasses.field(default=0, kw_only=True)
    episodes: int
    success_rate: float
    goal_fraction: float
    mean_steps: float
    seconds_per_episode: float
    train_seconds: float
    grounding_accuracy: float
    config_hash: str
    code_hash: str
    package_version: str
    git_commit: str
    date: str
    kb_fit_explained: float = dataclasses.field(default=math.nan, kw_only=True)
    kb_fit_mean_cost: float = dataclasses.field(default=math.nan, kw_only=True)
    train_cpu_seconds: float = dataclasses.field(default=math.nan, kw_only=True)
    eval_cpu_seconds: float = dataclasses.field(default=math.nan, kw_only=True)
    paper_horizon_success: float = dataclasses.field(default=math.nan, kw_only=True)
    abduction_starts: int = dataclasses.field(default=0, kw_only=True)
    abduction_unexplained: int = dataclasses.field(default=0, kw_only=True)
    cpu_model: str = dataclasses.field(default="", kw_only=True)
    torch_version: str = dataclasses.field(default="", kw_only=True)
    torch_threads: int = dataclasses.field(default=0, kw_only=True)

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            object.__setattr__(self, field.name, _coerce(field.name, field.type, getattr(self, field.name)))
        for name in KEY_COLUMNS:
            if getattr(self, name) == "":
                raise ValueError(f"{name} must not be empty")
        _check_range("episodes", self.episodes, low=1)
        _check_range("demos", self.demos, low=0)
        for name in ("success_rate", "goal_fraction"):
            _check_range(name, getattr(self, name), low=0.0, high=1.0)
        _check_range("grounding_accuracy", self.grounding_accuracy, low=0.0, high=1.0, nan_ok=True)
        _check_range("severity", self.severity, low=0)
        _check_range("kb_fit_explained", self.kb_fit_explained, low=0.0, high=1.0, nan_ok=True)
        _check_range("paper_horizon_success", self.paper_horizon_success, low=0.0, high=1.0, nan_ok=True)
        _check_range("kb_fit_mean_cost", self.kb_fit_mean_cost, low=0.0, nan_ok=True)
        _check_range("torch_threads", self.torch_threads, low=0)
        _check_range("abduction_starts", self.abduction_starts, low=0)
        _check_range("abduction_unexplained", self.abduction_unexplained, low=0)
        for name in (
            "mean_steps",
            "seconds_per_episode",
            "train_seconds",
            "train_cpu_seconds",
            "eval_cpu_seconds",
        ):
            _check_range(name, getattr(self, name), low=0.0, nan_ok=True)

    @property
    def key(self) -> tuple[Any, ...]:
        """The values of :data:`KEY_COLUMNS`; rows with equal keys replace each other."""
        return tuple(getattr(self, name) for name in KEY_COLUMNS)

    def to_record(self) -> dict[str, str]:
        """The CSV cells: floats as ``repr`` (exact round trip), NaN as an empty cell."""
        return {name: _format_cell(getattr(self, name)) for name in COLUMNS}

    @classmethod
    def from_record(cls, record: Mapping[str, str]) -> ResultRow:
        """Parse CSV cells (as written by :meth:`to_record`); raises ``ValueError`` naming the bad column."""
        values: dict[str, Any] = {}
        for field in dataclasses.fields(cls):
            if field.name not in record and field.name in OPTIONAL_COLUMNS:
                continue  # a CSV written before the column existed: its default
            text = record[field.name]
            if field.name in OPTIONAL_COLUMNS and field.name not in KEY_COLUMNS and not text.strip():
                continue  # an empty value cell of a column added later: its default (a key is never empty)
            try:
                if field.type == "int":
                    values[field.name] = int(text)
                elif field.type == "float":
                    values[field.name] = float(text) if text.strip() else math.nan
                else:
                    values[field.name] = text
            except ValueError:
                raise ValueError(f"column {field.name}: {text!r} is not a valid {field.type}") from None
        return cls(**values)


COLUMNS: tuple[str, ...] = tuple(field.name for field in dataclasses.fields(ResultRow))
KEY_COLUMNS: tuple[str, ...] = COLUMNS[: COLUMNS.index("perturbation_seed") + 1]
VALUE_COLUMNS: tuple[str, ...] = COLUMNS[len(KEY_COLUMNS) :]
OPTIONAL_COLUMNS: frozenset[str] = frozenset(f.name for f in dataclasses.fields(ResultRow) if f.kw_only)
"""Columns added after the first leaderboards: a CSV without them reads with their defaults."""


def _coerce(name: str, kind: Any, value: Any) -> Any:
    if kind == "str":
        if not isinstance(value, str):
            raise TypeError(f"{name} must be a str, got {value!r}")
        return value
    if isinstance(value, bool):
        raise TypeError(f"{name} must be a number, got {value!r}")
    if kind == "int":
        try:
            return operator.index(value)
        except TypeError:
            raise TypeError(f"{name} must be an int, got {value!r}") from None
    if not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a float, got {value!r}")
    return float(value)


def _check_range(name: str, value: float, low: float, high: float = math.inf, nan_ok: bool = False) -> None:
    if isinstance(value, float) and math.isnan(value):
        if not nan_ok:
            raise ValueError(f"{name} must not be NaN")
    elif not low <= value <= high:
        raise ValueError(f"{name} = {value!r} is outside [{low}, {high}]")


def _format_cell(value: Any) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return str(value)


def _describe_key(key: tuple[Any, ...]) -> str:
    return ", ".join(f"{name}={value}" for name, value in zip(KEY_COLUMNS, key, strict=True))


def read_rows(csv_path: str | os.PathLike[str]) -> list[ResultRow]:
    """Read and validate a leaderboard CSV.

    Raises:
        LeaderboardError: the file is missing, unreadable, not UTF-8, has a header other than :data:`COLUMNS`
            (any order), a row with the wrong number of cells or a bad value, or a repeated key.
    """
    path = Path(csv_path)
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:
            return _parse_rows(path, csv.reader(handle))
    except FileNotFoundError:
        raise LeaderboardError(f"{path}: no such leaderboard file") from None
    except OSError as exc:
        raise LeaderboardError(f"{path}: cannot read ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise LeaderboardError(f"{path}: not UTF-8 text (bad byte at offset {exc.start})") from None
    except csv.Error as exc:
        raise LeaderboardError(f"{path}: malformed CSV ({exc})") from None


def _parse_rows(path: Path, reader: Any) -> list[ResultRow]:
    header = next(reader, None)
    if header is None:
        raise LeaderboardError(f"{path}: empty file, expected the header {','.join(COLUMNS)}")
    missing = [name for name in COLUMNS if name not in header and name not in OPTIONAL_COLUMNS]
    unexpected = sorted(set(header) - set(COLUMNS))
    if missing or unexpected or len(set(header)) != len(header):
        raise LeaderboardError(
            f"{path}, line 1: the header does not match the leaderboard schema "
            f"(missing: {', '.join(missing) or '-'}; unexpected: {', '.join(unexpected) or '-'}; "
            f"{len(header) - len(set(header))} repeated)"
        )
    rows: list[ResultRow] = []
    first_line: dict[tuple[Any, ...], int] = {}
    for cells in reader:
        if not cells:
            continue
        line = reader.line_num
        if len(cells) != len(header):
            raise LeaderboardError(f"{path}, line {line}: {len(cells)} cells, expected {len(header)}")
        try:
            row = ResultRow.from_record(dict(zip(header, cells, strict=True)))
        except (TypeError, ValueError) as exc:
            raise LeaderboardError(f"{path}, line {line}: {exc}") from None
        if row.key in first_line:
            raise LeaderboardError(
                f"{path}, line {line}: repeats the key of line {first_line[row.key]} ({_describe_key(row.key)})"
            )
        first_line[row.key] = line
        rows.append(row)
    return rows


def format_csv(rows: Iterable[ResultRow]) -> str:
    """The CSV text for ``rows``: the header, then the rows sorted by key, ``\\n`` line endings."""
    lines = [",".join(COLUMNS)]
    for row in sorted(rows, key=lambda r: r.key):
        record = row.to_record()
        lines.append(_csv_line([record[name] for name in COLUMNS]))
    return "\n".join(lines) + "\n"


def _csv_line(cells: list[str]) -> str:
    # csv.writer leaves a lone "\r" unquoted when lineterminator is "\n"; quote it (and "," '"' "\n") here.
    special = ',"\r\n'
    return ",".join('"' + c.replace('"', '""') + '"' if any(ch in c for ch in special) else c for c in cells)


def upsert_rows(csv_path: str | os.PathLike[str], rows: Iterable[ResultRow]) -> None:
    """Insert ``rows`` into the leaderboard CSV, replacing existing rows with the same key.

    The file is rewritten atomically (a temporary file in the same directory, then ``os.replace``), sorted by
    key, so the same rows always give the same bytes. Not safe for concurrent writers: call it from one process
    (the runner's parent), not from every worker.

    Raises:
        LeaderboardError: the existing file is malformed (see :func:`read_rows`), or ``rows`` repeats a key.
        TypeError: an element of ``rows`` is not a :class:`ResultRow`.
    """
    path = Path(csv_path)
    batch: dict[tuple[Any, ...], ResultRow] = {}
    for row in rows:
        if not isinstance(row, ResultRow):
            raise TypeError(f"upsert_rows expects ResultRow objects, got {type(row).__name__}")
        if row.key in batch:
            raise LeaderboardError(f"{path}: the new rows repeat the key ({_describe_key(row.key)})")
        batch[row.key] = row
    merged = {row.key: row for row in read_rows(path)} if path.exists() else {}
    merged.update(batch)
    atomic_write(path, format_csv(merged.values()).encode("utf-8"))


def atomic_write(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see :func:`minibehavior_abil.files.atomic_write_bytes`)."""
    atomic_write_bytes(path, data)
