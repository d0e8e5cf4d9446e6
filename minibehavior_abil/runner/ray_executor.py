"""Run benchmark jobs as Ray tasks on a cluster and bring every artefact home to the driver's cache.

A job runs on a node in a scratch cache of its own (a temporary directory on that node, removed when the job
ends). The driver sends it what the driver's cache already holds for it (a verified checkpoint, cached
evaluation results), so a rerun resumes instead of retraining; the task returns its rows and every file it
wrote except the demonstrations (checkpoints, training records and their digest sidecars, results), and the
driver writes them into its own ``--cache``: data files first and digest sidecars last, so a driver killed in
between leaves an unverified file that is recomputed, never trusted. Demonstrations are regenerated on the node
(they are deterministic), once per job. A job whose whole output is already in the driver's cache runs on the
driver, reading it, with no cluster work.

Before the first job, every node is checked (:mod:`minibehavior_abil.runner.ray_probe`): a node that cannot
import what a job needs is named through ``on_excluded`` and gets no jobs.

Faults: a task whose node or worker dies is retried by Ray (``NODE_FAILURE_RETRIES`` times, on any node); a
job that raises is reported to ``on_failure`` once and never retried, and the other jobs go on. If the driver
is interrupted, the queued jobs are never submitted and the running ones are cancelled (politely first, so a
job removes its scratch directory, then by force).
"""

from __future__ import annotations

import sys
import tempfile
import traceback
from collections import deque
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from minibehavior_abil.runner.cache import atomic_write_bytes, read_record, verified_file
from minibehavior_abil.runner.jobs import Job, checkpoint_path, result_path
from minibehavior_abil.runner.ray_cluster import ray_session
from minibehavior_abil.runner.ray_probe import job_placement
from minibehavior_abil.runner.stages import run_job

NODE_FAILURE_RETRIES = 3
"""Ray retries of a job whose node or worker process died (system failures only, never the job's errors)."""
CANCEL_GRACE_SECONDS = 5.0
"""How long cancelled jobs get to stop by themselves (and clean their scratch) before they are killed."""
SIDECAR_SUFFIX = ".sha256.json"
NODE_ONLY = ("datasets",)
"""Top-level cache folders that stay on the node (demonstrations, regenerated where they are needed)."""

Artefacts = dict[str, bytes]
"""Cache files by their POSIX path relative to the cache root."""
RowsCallback = Callable[[Job, list[dict[str, Any]]], None]
FailureCallback = Callable[[Job, BaseException, str], None]
"""``on_failure(job, error, details)``: the job's own exception (Ray's error when the job never finished, e.g.
its node died more often than retried) and the traceback text from where it ran."""
NoteCallback = Callable[[str], None]
"""``on_excluded(line)``: one node that failed the check before the first job, and why, in one line."""


def collect_artefacts(root: Path, skip: Artefacts | None = None) -> Artefacts:
    """Every finished file under ``root``, except node-only folders, temporary files and unchanged ``skip`` entries."""
    skip = skip or {}
    found: Artefacts = {}
    for path in sorted(root.rglob("*")):
        relative = path.relative_to(root)
        if not path.is_file() or relative.parts[0] in NODE_ONLY or path.name.startswith("."):
            continue
        data = path.read_bytes()
        if skip.get(relative.as_posix()) != data:
            found[relative.as_posix()] = data
    return found


def store_artefacts(root: Path, artefacts: Artefacts) -> None:
    """Write ``artefacts`` under ``root`` atomically, every digest sidecar after the file it describes."""
    for name in sorted(artefacts, key=lambda name: (name.endswith(SIDECAR_SUFFIX), name)):
        target = (root / name).resolve()
        if root.resolve() not in target.parents:  # a path from another process must stay inside the cache
            raise ValueError(f"artefact {name!r} would be written outside the cache {root}")
        atomic_write_bytes(target, artefacts[name])


def driver_inputs(job: Job, cache: Path) -> tuple[Artefacts, bool]:
    """What the driver's cache holds for ``job`` (verified files only), and whether that is all it needs."""
    inputs: Artefacts = {}
    checkpoint = checkpoint_path(job, cache)
    trained = verified_file(checkpoint)
    if trained:
        for path in (checkpoint, checkpoint.with_name(checkpoint.name + SIDECAR_SUFFIX)):
            inputs[path.relative_to(cache).as_posix()] = path.read_bytes()
    evaluated = True
    for target in job.targets:
        path = result_path(job, target, cache)
        if read_record(path) is None:
            evaluated = False
        else:
            inputs[path.relative_to(cache).as_posix()] = path.read_bytes()
    return inputs, trained and evaluated


def remote_job(job: Job, inputs: Artefacts) -> tuple[list[dict[str, Any]], Artefacts]:
    """The Ray task body: run ``job`` in a scratch cache seeded with ``inputs``; return its rows and new files."""
    import torch

    torch.set_num_threads(1)  # one job per CPU; the runtime_env sets OMP_NUM_THREADS=1 and a passive wait
    with tempfile.TemporaryDirectory(prefix="abil-job-") as scratch:
        root = Path(scratch)
        store_artefacts(root, inputs)
        rows = run_job(job, root)
        return rows, collect_artefacts(root, skip=inputs)


def _failure(error: BaseException) -> BaseException:
    """The job's own exception when Ray wraps one (``RayTaskError.cause``), else Ray's error itself."""
    import ray

    if isinstance(error, ray.exceptions.RayTaskError) and isinstance(error.cause, BaseException):
        return error.cause
    return error


def _cancel(refs: list[Any]) -> None:
    import ray

    for ref in refs:
        ray.cancel(ref)
    _, running = ray.wait(refs, num_returns=len(refs), timeout=CANCEL_GRACE_SECONDS)
    for ref in running:
        ray.cancel(ref, force=True)


def run_on_ray(
    jobs: Sequence[Job],
    cache: Path,
    concurrency: int,
    on_rows: RowsCallback,
    on_failure: FailureCallback,
    address: str | None = None,
    on_excluded: NoteCallback | None = None,
) -> None:
    """Run ``jobs`` with at most ``concurrency`` on the cluster at once; report each job's rows or failure.

    ``address`` is ``--ray-address`` (``None``: ``RAY_ADDRESS``, else a local instance with ``concurrency``
    CPUs). Rows reach ``on_rows`` in the driver only after the job's artefacts are in ``cache``. Each node that
    fails the check before the first job is one line to ``on_excluded`` (default: standard error); when no node
    passes, no job runs and the error is a ``ClusterError``.
    """
    import ray

    cache = Path(cache)
    with ray_session(address, concurrency) as task_options:
        task = None  # made for the first job the cluster runs: a rerun served by the cache checks no node
        methods = sorted({job.method for job in jobs})
        queued, running = deque(jobs), {}
        try:
            while queued or running:
                while queued and len(running) < concurrency:
                    job = queued.popleft()
                    inputs, complete = driver_inputs(job, cache)
                    if complete:  # resumed from the driver's cache: nothing to send anywhere
                        _run_on_driver(job, cache, on_rows, on_failure)
                    else:
                        if task is None:
                            task = _job_task(task_options, on_excluded or _to_stderr, methods)
                        running[task.remote(job, inputs)] = job
                if running:
                    done, _ = ray.wait(list(running), num_returns=1, timeout=1.0)
                    for ref in done:
                        _collect(ref, running.pop(ref), cache, on_rows, on_failure)
        except BaseException:
            if running:  # do not leave the cluster busy with jobs nobody collects
                _cancel(list(running))
            raise


def _job_task(task_options: dict[str, Any], on_excluded: NoteCallback, methods: list[str]) -> Any:
    """The Ray task that runs the jobs of ``methods``, placed on the nodes that pass the check (each other one
    is reported)."""
    import ray

    placement = job_placement(task_options, on_excluded, methods)
    return ray.remote(remote_job).options(
        num_cpus=1, max_retries=NODE_FAILURE_RETRIES, retry_exceptions=False, **task_options, **placement
    )


def _to_stderr(line: str) -> None:
    print(f"warning: {line}", file=sys.stderr)


def _run_on_driver(job: Job, cache: Path, on_rows: RowsCallback, on_failure: FailureCallback) -> None:
    try:
        rows = run_job(job, cache)
    except Exception as error:  # a job's own failure is recorded like a remote one, the others go on
        on_failure(job, error, traceback.format_exc())
        return
    on_rows(job, rows)


def _collect(ref: Any, job: Job, cache: Path, on_rows: RowsCallback, on_failure: FailureCallback) -> None:
    import ray

    try:
        rows, artefacts = ray.get(ref)
    except ray.exceptions.RayError as error:
        on_failure(job, _failure(error), str(error))  # a RayTaskError's text is the remote traceback
        return
    store_artefacts(cache, artefacts)
    on_rows(job, rows)
