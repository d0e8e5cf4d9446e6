"""Executors for benchmark jobs: a local process pool (default) or Ray, with progress (:mod:`.progress`).

Both run :func:`minibehavior_abil.runner.stages.run_job` in worker processes set up here (one torch thread each).
The parent receives each finished job's rows and hands them to the caller's ``on_rows`` callback at once (the
command line upserts them into the leaderboard CSV), so an interrupted run loses nothing. A job that raises
becomes a :class:`~minibehavior_abil.runner.failures.JobFailure` handed to ``on_failure``, and the other jobs go
on: the worker catches the exception itself and sends back plain strings, so nothing depends on the exception
surviving a pickle round trip, and a worker that dies is recorded the same way.

The local executor runs a job whose results are all cached in this process instead: it only reads records, so
a repeated run starts no worker and loads no checkpoint.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import queue as queue_module
import signal
import threading
import traceback
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rich.console import Console

from minibehavior_abil.runner.failures import JobFailure
from minibehavior_abil.runner.jobs import Job, is_cached
from minibehavior_abil.runner.options import EXECUTORS
from minibehavior_abil.runner.progress import RunProgress
from minibehavior_abil.runner.stages import Report, run_job

Rows = list[dict[str, Any]]
Work = Callable[[Job, str, Report], Rows]
"""What a worker runs for one job: ``work(job, cache, report) -> rows`` (a module-level function, so that it pickles)."""
RowsCallback = Callable[[Job, Rows], None]
FailureCallback = Callable[[JobFailure], None]


def _worker_init() -> None:
    # One OpenMP thread per worker that sleeps when idle: oversubscription makes small models ~20x slower.
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    import torch

    torch.set_num_threads(1)


def _pool_worker_init() -> None:
    # Ctrl-C reaches the whole process group: the parent alone handles it (it terminates the workers).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _worker_init()


def _run_in_worker(work: Work, job: Job, cache: str, queue: Any) -> Rows | JobFailure:
    def report(stage: str, fraction: float) -> None:
        if queue is not None:
            queue.put((job.label, stage, fraction))

    try:
        return work(job, cache, report)
    except Exception as exc:  # recorded by the parent; the run goes on with the other jobs
        report("failed", 1.0)
        return JobFailure.from_exception(job, exc, traceback.format_exc())


def _drain(events: Any, progress: RunProgress) -> None:
    while True:
        try:
            label, stage, fraction = events.get_nowait()
        except (queue_module.Empty, EOFError, OSError):
            return
        progress.stage(label, stage, fraction)


@dataclass(frozen=True)
class _Run:
    """One call of :func:`execute`, as the two executors need it."""

    jobs: Sequence[Job]
    workers: int
    cache: str
    on_rows: RowsCallback
    on_failure: FailureCallback
    console: Console
    title: str
    ray_address: str | None = None
    work: Work = run_job


def _collect(
    run: _Run, rows: Rows, job: Job, outcome: Rows | JobFailure, progress: RunProgress | None
) -> None:
    """Hand a finished job's rows (or failure) to the caller; count it unless ``progress`` is None."""
    if isinstance(outcome, JobFailure):
        run.on_failure(outcome)
    else:
        run.on_rows(job, outcome)
        rows.extend(outcome)
    if progress is not None:
        progress.advance()


def _outcome(job: Job, get: Callable[[], Rows | JobFailure]) -> Rows | JobFailure:
    """The job's result, or its failure when collecting it raises (a worker that died, an unpicklable value)."""
    try:
        return get()
    except Exception as exc:
        return JobFailure.from_exception(job, exc)


def _run_local(run: _Run) -> Rows:
    rows: Rows = []
    with RunProgress(run.console, run.title, len(run.jobs)) as progress:
        to_run = []
        for job in run.jobs:
            if run.work is run_job and is_cached(job, run.cache):
                # Its rows are read from records, here: a worker would only add its start-up (torch) to that.
                _collect(run, rows, job, _run_in_worker(run.work, job, run.cache, None), None)
            else:
                to_run.append(job)
        if len(to_run) < len(run.jobs):
            progress.advance(len(run.jobs) - len(to_run))
        if to_run:
            _run_pool(run, to_run, rows, progress)
    return rows


def _run_pool(run: _Run, jobs: list[Job], rows: Rows, progress: RunProgress) -> None:
    context = mp.get_context("spawn")
    with context.Manager() as manager:
        events = manager.Queue()
        pool = ProcessPoolExecutor(max_workers=run.workers, mp_context=context, initializer=_pool_worker_init)
        try:
            pending = {pool.submit(_run_in_worker, run.work, job, run.cache, events): job for job in jobs}
            while pending:
                done, _ = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
                _drain(events, progress)
                for future in done:
                    job = pending.pop(future)
                    _collect(run, rows, job, _outcome(job, future.result), progress)
                progress.tick()
        except BaseException:
            # Interrupted (or the parent failed): stop now instead of running the queued jobs first. Everything
            # finished is already cached (atomic writes), so rerunning the command resumes from here.
            for process in list((getattr(pool, "_processes", None) or {}).values()):
                process.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
            raise
        pool.shutdown(wait=True)


def _run_ray(run: _Run) -> Rows:
    from minibehavior_abil.runner.cluster import run_on_ray

    rows: Rows = []
    with RunProgress(run.console, f"{run.title} on ray", len(run.jobs)) as progress:

        def on_rows(job: Job, job_rows: Rows) -> None:
            _collect(run, rows, job, job_rows, progress)

        def on_failure(job: Job, error: BaseException, details: str) -> None:
            _collect(run, rows, job, JobFailure.from_exception(job, error, details), progress)

        def on_excluded(line: str) -> None:
            progress.console.print(f"warning: {line}", markup=False, highlight=False, soft_wrap=True)

        run_on_ray(
            run.jobs,
            Path(run.cache),
            run.workers,
            on_rows,
            on_failure,
            address=run.ray_address,
            on_excluded=on_excluded,
        )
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
    jobs: Sequence[Job],
    *,
    executor: str = "local",
    workers: int = 1,
    cache: str | os.PathLike[str],
    on_rows: RowsCallback,
    on_failure: FailureCallback | None = None,
    console: Console | None = None,
    title: str = "jobs",
    ray_address: str | None = None,
    work: Work = run_job,
) -> Rows:
    """Run ``jobs`` on ``executor`` (``local`` or ``ray``) with ``workers`` processes; return every row.

    Args:
        jobs: the planned jobs (see :func:`minibehavior_abil.runner.plan.plan_jobs`).
        executor: ``local`` (a process pool) or ``ray``.
        workers: how many jobs run at once.
        cache: the cache folder every job reads and writes.
        on_rows: called in this process as ``on_rows(job, rows)`` as soon as a job finishes.
        on_failure: called with the :class:`JobFailure` of each job that raised (default: raise it as a
            ``RuntimeError`` once the other jobs are done, so no failure goes unnoticed).
        console: where the progress bars go (default: stderr).
        title: the label of the overall progress bar.
        ray_address: the Ray cluster to join (``None``: ``RAY_ADDRESS``, else a local instance); see
            :mod:`minibehavior_abil.runner.cluster`, whose ``ClusterError`` says when it cannot be used.
        work: what each job runs (default :func:`~minibehavior_abil.runner.stages.run_job`); another function
            runs on the local executor only.
    """
    if executor not in EXECUTORS:
        raise ValueError(f"unknown executor {executor!r}; valid choices: {', '.join(EXECUTORS)}")
    if executor == "ray" and work is not run_job:
        raise ValueError("the ray executor runs run_job only; use the local executor for other work")
    failures: list[JobFailure] = []
    report = on_failure or failures.append
    run = _Run(
        jobs, workers, str(cache), on_rows, report, console or Console(stderr=True), title, ray_address, work
    )
    with _sigterm_as_interrupt():
        rows = _run_ray(run) if executor == "ray" else _run_local(run)
    if failures:
        raise RuntimeError(f"{len(failures)} job(s) failed; first: {failures[0].summary()}")
    return rows
