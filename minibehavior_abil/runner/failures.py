"""Jobs that raised: recorded beside the leaderboard CSV so that one failing job never stops a run.

A worker turns the exception of a failing job into a :class:`JobFailure` (plain strings: it crosses process
and Ray boundaries whatever the exception's class), the parent records it in ``<csv stem>-failures.csv``, writes
the worker's traceback to ``<csv stem>-failures/<job>.txt`` (what a method author needs to fix the method) and
the run goes on. A later run that completes the job removes its line and its traceback, so both always describe
the jobs whose last attempt failed; a run with failures ends with their summary and a non-zero exit code.
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from minibehavior_abil.files import atomic_write_bytes
from minibehavior_abil.runner.jobs import Job

COLUMNS = ("suite", "preset", "task", "train_variant", "method", "seed", "error", "date")


@dataclass(frozen=True)
class JobFailure:
    """A job that raised: the job, ``error`` (``Type: message``, one line) and the worker's traceback text."""

    job: Job
    error: str
    details: str = ""

    @classmethod
    def from_exception(cls, job: Job, exc: BaseException, details: str = "") -> JobFailure:
        """The failure of ``job`` from the exception it raised."""
        message = " ".join(str(exc).split()) or "(no message)"
        return cls(job, f"{type(exc).__name__}: {message}", details)

    def summary(self) -> str:
        """One line: the job and its error."""
        return f"{self.job.label}: {self.error}"


def failures_path(csv_path: str | Path) -> Path:
    """``leaderboard/minibehavior-default.csv`` -> ``leaderboard/minibehavior-default-failures.csv``."""
    path = Path(csv_path)
    return path.with_name(f"{path.stem}-failures.csv")


def tracebacks_dir(failures_csv: str | Path) -> Path:
    """The folder beside the failures CSV, named like it: ``.../minibehavior-default-failures/``."""
    return Path(failures_csv).with_suffix("")


def traceback_path(failures_csv: str | Path, job: Job) -> Path:
    """Where the traceback of ``job``'s last failure is kept: one file per training (method, task, variant,
    demonstrations, seed, perturbation), named by them with every character but letters, digits, ``.`` and
    ``-`` replaced by ``_`` (plugin methods hold ``:``, perturbations ``KIND:SEVERITY:SEED``)."""
    parts = [job.method, job.task, job.train_variant, f"{job.demos}demos", f"s{job.seed}"]
    if job.perturbation:
        parts.append(f"kb-{job.perturbation}")
    name = re.sub(r"[^A-Za-z0-9.-]+", "_", "-".join(parts))
    return tracebacks_dir(failures_csv) / f"{name}.txt"


def _traceback_text(failure: JobFailure) -> str:
    """The job, its one-line error and the worker's traceback (absent when the worker died before sending one)."""
    details = failure.details.strip() or "(no traceback: the worker ended before reporting one)"
    return f"{failure.job.label}\n{failure.error}\n\n{details}\n"


def _key(record: dict[str, str]) -> tuple[str, ...]:
    return tuple(str(record[name]) for name in COLUMNS[:6])


def _record(job: Job, error: str = "") -> dict[str, str]:
    values = (job.suite, job.preset, job.task, job.train_variant, job.method, job.seed, error, job.date)
    return {name: str(value) for name, value in zip(COLUMNS, values, strict=True)}


def read_failures(path: str | Path) -> list[dict[str, str]]:
    """The recorded failures (``[]`` when there is no file or it is unreadable: it is a report, not data)."""
    try:
        with Path(path).open(newline="", encoding="utf-8") as handle:
            return [row for row in csv.DictReader(handle) if set(COLUMNS) <= set(row)]
    except (OSError, csv.Error, UnicodeDecodeError):
        return []


def update_failures(
    path: str | Path, failed: Iterable[JobFailure] = (), succeeded: Iterable[Job] = ()
) -> None:
    """Record ``failed`` jobs (a line and a traceback file each) and forget ``succeeded`` ones; the file and
    the traceback folder are removed when nothing is left."""
    path = Path(path)
    records = {_key(r): r for r in read_failures(path)}
    for job in succeeded:
        records.pop(_key(_record(job)), None)
        traceback_path(path, job).unlink(missing_ok=True)
    for failure in failed:
        record = _record(failure.job, failure.error)
        records[_key(record)] = record
        atomic_write_bytes(traceback_path(path, failure.job), _traceback_text(failure).encode("utf-8"))
    folder = tracebacks_dir(path)
    if folder.is_dir() and not any(folder.iterdir()):
        folder.rmdir()
    if not records:
        path.unlink(missing_ok=True)
        return
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(records[key] for key in sorted(records))
    atomic_write_bytes(path, text.getvalue().encode("utf-8"))
