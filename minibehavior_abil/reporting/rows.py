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
import typing
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Annotated, Any

from pydantic import (
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    ValidatorFunctionWrapHandler,
    WrapValidator,
)
from pydantic.dataclasses import dataclass as pydantic_dataclass

from minibehavior_abil.files import atomic_write_bytes

METHOD_ORDER: tuple[str, ...] = ("bc", "dt", "abil-bc", "abil-dt", "abil-oracle", "expert")
"""Column order of methods in every table; other methods follow alphabetically."""
MAIN_SPLITS: tuple[tuple[str, str], ...] = (("basic", "Basic"), ("gen", "Gen"))
"""The splits of the paper's main table, with their column labels."""
DATA_EFFICIENCY_SPLIT = "data_efficiency"


class LeaderboardError(Exception):
    """A leaderboard file is missing, malformed or inconsistent; the message names the file and the problem."""


def _integer(value: Any, info: ValidationInfo) -> int:
    """An ``int`` column's value: ints and numpy integers, never ``bool`` or a float (``1.0`` is refused)."""
    if isinstance(value, bool):
        raise TypeError(f"{info.field_name} must be an int, got {value!r}")
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{info.field_name} must be an int, got {value!r}") from None


def _real(value: Any, info: ValidationInfo) -> float:
    """A ``float`` column's value: any real number (numpy floats and ints included) but ``bool``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{info.field_name} must be a float, got {value!r}")
    return float(value)


def _text(value: Any, info: ValidationInfo) -> str:
    """A ``str`` column's value, as given (no conversion: ``3`` is a mistake, not ``"3"``)."""
    if not isinstance(value, str):
        raise TypeError(f"{info.field_name} must be a str, got {value!r}")
    return value


def _nan_passes(value: Any, handler: ValidatorFunctionWrapHandler) -> Any:
    """NaN skips the field's bounds (it means "not applicable" or "unknown"); any other value is checked."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isnan(value):
        return math.nan
    return handler(value)


AS_INT = BeforeValidator(_integer)
AS_FLOAT = BeforeValidator(_real)
AS_STR = BeforeValidator(_text)
NAN_OK = WrapValidator(_nan_passes)
"""On a float field, listed before its coercion (so it sees a float): NaN is allowed besides the bounds."""
# The coercion comes last in each Annotated (it runs first), so the bounds before it are pydantic's own checks.
Int = Annotated[int, AS_INT]
Text = Annotated[str, AS_STR]
Key = Annotated[str, Field(min_length=1), AS_STR]
"""A key column's text: never empty."""


@pydantic_dataclass(frozen=True, config=ConfigDict(extra="forbid"))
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
    and in rows written before these columns); ``config_label`` (the split's named learner-config variant the
    row was trained with, e.g. the ``paper_ledger`` split's ``inputs``; empty for the learners' own configs and
    in rows written before the column; the variant's config is also in ``learner_config_hash``).
    Time and step values may be NaN when unknown.

    A pydantic dataclass: each field declares its type and bounds (``Field(ge=..., le=...)``; ``NAN_OK`` where
    NaN means "not applicable" or "unknown"; key strings are never empty). Values are coerced on construction
    (numpy scalars become ``int``/``float``); a wrong type raises ``TypeError`` naming the field, a value out of
    bounds a ``ValueError`` (pydantic's ``ValidationError``) naming it and the bound.
    """

    suite: Key
    suite_version: Int
    preset: Key
    split: Key
    task: Key
    task_version: Int
    train_variant: Key
    eval_variant: Key
    method: Key
    learner_config_hash: Key
    seed: Int
    demos: Annotated[int, Field(ge=0), AS_INT]
    perturbation: Key = dataclasses.field(default="none", kw_only=True)
    severity: Annotated[int, Field(ge=0), AS_INT] = dataclasses.field(default=0, kw_only=True)
    perturbation_seed: Int = dataclasses.field(default=0, kw_only=True)
    episodes: Annotated[int, Field(ge=1), AS_INT]
    success_rate: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False), AS_FLOAT]
    goal_fraction: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False), AS_FLOAT]
    mean_steps: Annotated[float, Field(ge=0.0), NAN_OK, AS_FLOAT]
    seconds_per_episode: Annotated[float, Field(ge=0.0), NAN_OK, AS_FLOAT]
    train_seconds: Annotated[float, Field(ge=0.0), NAN_OK, AS_FLOAT]
    grounding_accuracy: Annotated[float, Field(ge=0.0, le=1.0), NAN_OK, AS_FLOAT]
    config_hash: Text
    code_hash: Text
    package_version: Text
    git_commit: Text
    date: Text
    kb_fit_explained: Annotated[float, Field(ge=0.0, le=1.0), NAN_OK, AS_FLOAT] = dataclasses.field(
        default=math.nan, kw_only=True
    )
    kb_fit_mean_cost: Annotated[float, Field(ge=0.0), NAN_OK, AS_FLOAT] = dataclasses.field(
        default=math.nan, kw_only=True
    )
    train_cpu_seconds: Annotated[float, Field(ge=0.0), NAN_OK, AS_FLOAT] = dataclasses.field(
        default=math.nan, kw_only=True
    )
    eval_cpu_seconds: Annotated[float, Field(ge=0.0), NAN_OK, AS_FLOAT] = dataclasses.field(
        default=math.nan, kw_only=True
    )
    paper_horizon_success: Annotated[float, Field(ge=0.0, le=1.0), NAN_OK, AS_FLOAT] = dataclasses.field(
        default=math.nan, kw_only=True
    )
    abduction_starts: Annotated[int, Field(ge=0), AS_INT] = dataclasses.field(default=0, kw_only=True)
    abduction_unexplained: Annotated[int, Field(ge=0), AS_INT] = dataclasses.field(default=0, kw_only=True)
    cpu_model: Text = dataclasses.field(default="", kw_only=True)
    torch_version: Text = dataclasses.field(default="", kw_only=True)
    torch_threads: Annotated[int, Field(ge=0), AS_INT] = dataclasses.field(default=0, kw_only=True)
    config_label: Text = dataclasses.field(default="", kw_only=True)

    @property
    def key(self) -> tuple[Any, ...]:
        """The values of :data:`KEY_COLUMNS`; rows with equal keys replace each other."""
        return tuple(getattr(self, name) for name in KEY_COLUMNS)

    def to_record(self) -> dict[str, str]:
        """The CSV cells: floats as ``repr`` (exact round trip), NaN as an empty cell."""
        return {name: _format_cell(getattr(self, name)) for name in COLUMNS}

    @classmethod
    def from_record(cls, record: Mapping[str, str]) -> ResultRow:
        """Parse CSV cells (as written by :meth:`to_record`); raises ``ValueError`` naming the bad column and
        what it expects, in one line."""
        values: dict[str, Any] = {}
        for name in COLUMNS:
            if name not in record and name in OPTIONAL_COLUMNS:
                continue  # a CSV written before the column existed: its default
            text = record[name]
            if name in OPTIONAL_COLUMNS and name not in KEY_COLUMNS and not text.strip():
                continue  # an empty value cell of a column added later: its default (a key is never empty)
            kind = COLUMN_TYPES[name]
            try:
                if kind is int:
                    values[name] = int(text)
                elif kind is float:
                    values[name] = float(text) if text.strip() else math.nan
                else:
                    values[name] = text
            except ValueError:
                raise ValueError(f"column {name}: {text!r} is not a valid {kind.__name__}") from None
        try:
            return cls(**values)
        except ValidationError as exc:
            error = exc.errors()[0]
            name = ".".join(map(str, error["loc"]))
            raise ValueError(f"column {name}: {error['msg'].lower()}, got {record.get(name)!r}") from None


COLUMNS: tuple[str, ...] = tuple(field.name for field in dataclasses.fields(ResultRow))
KEY_COLUMNS: tuple[str, ...] = COLUMNS[: COLUMNS.index("perturbation_seed") + 1]
VALUE_COLUMNS: tuple[str, ...] = COLUMNS[len(KEY_COLUMNS) :]
OPTIONAL_COLUMNS: frozenset[str] = frozenset(f.name for f in dataclasses.fields(ResultRow) if f.kw_only)
"""Columns added after the first leaderboards: a CSV without them reads with their defaults."""
COLUMN_TYPES: dict[str, type] = typing.get_type_hints(ResultRow)
"""Each column's Python type (``int``, ``float`` or ``str``): how its CSV cells are parsed."""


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
