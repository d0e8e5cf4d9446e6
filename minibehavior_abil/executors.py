"""Executors for benchmark jobs: a local process pool (default) or Ray, with rich progress bars.

Both run the same importable job function; the parent process alone writes the leaderboard CSV, upserting each
job's rows as soon as the job finishes.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import queue as queue_module
import signal
import threading
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from minibehavior_abil.jobs import Job


def _upsert(csv_path: Path, rows: list[dict[str, Any]]) -> None:
    from minibehavior_abil.leaderboard import ResultRow, upsert_rows

    upsert_rows(csv_path, [ResultRow(**row) for row in rows])


def _progress(console: Console) -> Progress:
    return Progress(
        TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
        console=console, transient=False,
    )  # fmt: skip


def _drain(events: Any, progress: Progress, bars: dict[str, int]) -> None:
    while True:
        try:
            label, stage, fraction = events.get_nowait()
        except (queue_module.Empty, EOFError, OSError):
            return
        if label not in bars:
            bars[label] = progress.add_task(f"  {label}", total=100)
        finished = stage == "done"
        progress.update(bars[label], completed=int(fraction * 100), description=f"  {label}: {stage}",
                        visible=not finished)  # fmt: skip


def _run_local(jobs: Sequence[Job], options: Any, csv_path: Path, console: Console) -> list[dict[str, Any]]:
    from minibehavior_abil.runner import _pool_worker_init, _run_in_worker

    rows: list[dict[str, Any]] = []
    context = mp.get_context("spawn")
    with context.Manager() as manager, _progress(console) as progress:
        events = manager.Queue()
        overall = progress.add_task(f"{options.suite} ({options.preset})", total=len(jobs))
        bars: dict[str, int] = {}
        pool = ProcessPoolExecutor(
            max_workers=options.jobs, mp_context=context, initializer=_pool_worker_init
        )
        try:
            pending = {}
            for job in jobs:
                pending[pool.submit(_run_in_worker, job, str(options.cache), events)] = job
            while pending:
                done, _ = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
                _drain(events, progress, bars)
                for future in done:
                    pending.pop(future)
                    job_rows = future.result()
                    _upsert(csv_path, job_rows)
                    rows.extend(job_rows)
                    progress.advance(overall)
        except BaseException:
            # Interrupted, or a job failed: stop now instead of running the queued jobs first. Everything
            # finished is already cached (atomic writes), so rerunning the command resumes from here.
            for process in list((getattr(pool, "_processes", None) or {}).values()):
                process.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
            raise
        pool.shutdown(wait=True)
    return rows


class JobsFailed(RuntimeError):
    """Some jobs raised; the others finished and their rows are written. ``failures``: (job label, error)."""

    def __init__(self, failures: Sequence[tuple[str, str]]) -> None:
        super().__init__(f"{len(failures)} job(s) failed")
        self.failures = list(failures)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.failures,))


def _run_ray(jobs: Sequence[Job], options: Any, csv_path: Path, console: Console) -> list[dict[str, Any]]:
    from minibehavior_abil.ray_executor import run_on_ray

    rows: list[dict[str, Any]] = []
    failures: list[tuple[str, str]] = []
    with _progress(console) as progress:
        overall = progress.add_task(f"{options.suite} ({options.preset}) on ray", total=len(jobs))

        def on_rows(job: Job, job_rows: list[dict[str, Any]]) -> None:
            _upsert(csv_path, job_rows)
            rows.extend(job_rows)
            progress.advance(overall)

        def on_failure(job: Job, error: BaseException) -> None:
            failures.append((job.label, f"{type(error).__name__}: {error}"))
            progress.advance(overall)

        run_on_ray(jobs, Path(options.cache), options.jobs, on_rows, on_failure,
                   address=getattr(options, "ray_address", None))  # fmt: skip
    if failures:
        raise JobsFailed(failures)
    return rows


@contextlib.contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """SIGTERM (``kill``, a scheduler's time limit) stops the run like Ctrl-C, so no worker is orphaned."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def execute(
    jobs: Sequence[Job], options: Any, csv_path: Path, console: Console | None = None
) -> list[dict[str, Any]]:
    """Run ``jobs`` with ``options.executor`` (``local`` or ``ray``) and upsert their rows into ``csv_path``."""
    console = console or Console(stderr=True)
    Path(csv_path).parent.mkdir(parents=True, exist_ok=True)
    if options.executor not in ("local", "ray"):
        raise ValueError(f"unknown executor {options.executor!r}; valid choices: local, ray")
    run = _run_ray if options.executor == "ray" else _run_local
    with _sigterm_as_interrupt():
        return run(jobs, options, Path(csv_path), console)
