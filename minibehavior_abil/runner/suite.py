"""Running a suite: the announcement before any work, :func:`run_suite` and :func:`prepare_suite`.

Running a suite writes its results: it executes the jobs, upserts each job's rows into the preset's CSV,
records failed jobs and writes the markdown and figures, so the runner sits above ``reporting/`` (the one
place in the runner that uses it is this module). ``abil-bench run`` and the public API
(``minibehavior_abil.run_suite``) both run suites through here. Messages go to stderr, as the progress bars do.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from minibehavior_abil.runner.failures import JobFailure
    from minibehavior_abil.runner.jobs import Job
    from minibehavior_abil.runner.options import RunOptions
    from minibehavior_abil.spec.suite import Suite

PRESET_MINUTES_WORKERS = 2
"""The worker count a preset's ``minutes`` were measured with (``tasks/suites/*.yaml``: every ``minutes`` is
the wall time of the whole preset with ``--jobs 2`` on a 2-core machine); with it the preset's minutes become
worker seconds per job, which the estimate then spreads over the run's own workers (``RunOptions.jobs``)."""


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def leaderboard_csv(options: RunOptions) -> Path:
    """``<out>/<suite>.csv`` for the suite's protocol preset, ``<out>/<suite>-<preset>.csv`` for the others."""
    from minibehavior_abil.spec.suite import load_suite

    return Path(options.out) / f"{load_suite(options.suite).leaderboard_stem(options.preset)}.csv"


def announce(options: RunOptions, planned: list[Job]) -> None:
    """Before any work: how many jobs, how many are cached or restart, roughly how long, tasks outside the suite."""
    from minibehavior_abil.runner.jobs import is_cached, running_marker
    from minibehavior_abil.runner.plan import outside_suite
    from minibehavior_abil.spec.suite import load_suite

    suite = load_suite(options.suite)
    for task in outside_suite(sorted({job.task for job in planned}), suite):
        _say(
            f"note: {task} is not part of suite {suite.name}; it runs with the splits' common train/eval variants"
            f" (list it under tasks: in {suite.path} to make it part of the suite)"
        )
    remaining = [job for job in planned if not is_cached(job, options.cache)]
    restarted = sum(running_marker(job, options.cache).exists() for job in planned)
    parts = [f"{len(planned)} jobs ({suite.name}, preset {options.preset})"]
    if len(remaining) < len(planned):
        parts.append(f"{len(planned) - len(remaining)} found in the cache")
    parts.append(_estimate(options, remaining))
    _say("; ".join(parts) + f"; results in {leaderboard_csv(options)}")
    if restarted:
        _say(
            f"{restarted} job(s) were running when the last run was interrupted; they restart (their finished"
            " steps, such as demonstrations and checkpoints, are reused)"
        )


def _estimate(options: RunOptions, remaining: list[Job]) -> str:
    """The announcement's words for :func:`estimated_seconds`."""
    if not remaining:
        return "nothing to run"
    seconds, from_rows = estimated_seconds(options, remaining)
    if seconds is None:
        return "no time estimate for this preset"
    workers = max(1, min(options.jobs, len(remaining)))
    basis = " (from the finished jobs' measured CPU times, for a quiet machine)" if from_rows else ""
    if seconds < 60:
        return f"under a minute on {workers} worker(s){basis}"
    return f"roughly {seconds / 60:.0f} min on {workers} worker(s){basis}"


def estimated_seconds(options: RunOptions, remaining: list[Job]) -> tuple[float | None, int]:
    """Rough wall seconds of the jobs left, and how many of them were timed by the CSV's rows.

    Each job's (method, demos) as measured by the rows already in the preset's CSV, else its share of the
    preset's measured ``minutes``; spread over the run's workers (``options.jobs``, at most one per job). None
    when a job has neither.
    """
    from minibehavior_abil.spec.suite import load_suite

    if not remaining:
        return 0.0, 0
    measured = _measured_job_seconds(options)
    unmeasured = [job for job in remaining if (job.method, job.demos) not in measured]
    seconds = sum(measured.get((job.method, job.demos), 0.0) for job in remaining)
    if unmeasured:  # planning the whole preset only when some job has no measured time
        preset_job = _preset_job_seconds(options, load_suite(options.suite))
        if preset_job is None:
            return None, len(remaining) - len(unmeasured)
        seconds += preset_job * len(unmeasured)
    workers = max(1, min(options.jobs, len(remaining)))
    return seconds / workers, len(remaining) - len(unmeasured)


def _measured_job_seconds(options: RunOptions) -> dict[tuple[str, int], float]:
    """Seconds per job by (method, demos) from the rows of the preset's CSV (none when it does not exist)."""
    from minibehavior_abil.reporting.rows import read_rows
    from minibehavior_abil.reporting.timing import job_seconds

    csv_path = leaderboard_csv(options)
    return job_seconds(read_rows(csv_path)) if csv_path.exists() else {}


def _preset_job_seconds(options: RunOptions, suite: Suite) -> float | None:
    """One job's worker seconds by the preset's measured ``minutes`` (wall time on
    :data:`PRESET_MINUTES_WORKERS` workers), or None."""
    from minibehavior_abil.runner.options import RunOptions
    from minibehavior_abil.runner.plan import plan_jobs

    minutes = suite.preset(options.preset).minutes
    if minutes is None:
        return None
    full = len(plan_jobs(RunOptions(suite=options.suite, preset=options.preset)))
    return minutes * 60 * PRESET_MINUTES_WORKERS / max(1, full)


def run_suite(
    options: RunOptions, jobs: list[Job] | None = None
) -> tuple[list[dict[str, Any]], list[JobFailure]]:
    """Run ``jobs`` (default: :func:`~minibehavior_abil.runner.plan.plan_jobs` of ``options``; cached ones cost
    nothing) and write the preset's leaderboard CSV, markdown and figures into ``options.out``, and
    ``<stem>-kb_perturbations.csv`` beside the CSV (the record of every knowledge perturbation the splits ask for).

    Rows are upserted into the CSV as each job finishes, so an interrupted run loses nothing; a job that raises
    is recorded in ``<csv stem>-failures.csv`` and the others go on. The markdown and figures are regenerated
    at the end. Returns the rows and the failures.
    """
    from minibehavior_abil.reporting.leaderboard import perturbation_log_path, write_leaderboard
    from minibehavior_abil.runner.executors import execute
    from minibehavior_abil.runner.perturbations import write_perturbation_log
    from minibehavior_abil.runner.plan import plan_jobs, planned_perturbations

    if jobs is None:
        jobs = plan_jobs(options)
    csv_path = leaderboard_csv(options)
    write_perturbation_log(perturbation_log_path(csv_path), planned_perturbations(options))
    recorder = _Recorder(csv_path)
    rows = execute(
        jobs,
        executor=options.executor,
        workers=options.jobs,
        cache=options.cache,
        on_rows=recorder.on_rows,
        on_failure=recorder.on_failure,
        title=f"{options.suite} ({options.preset})",
        ray_address=options.ray_address,
    )
    if csv_path.exists():
        write_leaderboard(csv_path, Path(options.out), options.suite)
    return rows, recorder.failures


def prepare_suite(
    options: RunOptions, jobs: list[Job] | None = None
) -> tuple[list[dict[str, Any]], list[JobFailure]]:
    """Make (or reuse) every demonstration set ``jobs`` (default: the plan of ``options``) train on, each once,
    on the local executor; write no row. Returns one record per set (``dataset``, ``episodes``, ``generated``)
    and the sets that failed."""
    from minibehavior_abil.runner.executors import execute
    from minibehavior_abil.runner.plan import plan_jobs
    from minibehavior_abil.runner.stages import demonstration_jobs, prepare_demonstrations

    if jobs is None:
        jobs = plan_jobs(options)
    sets = demonstration_jobs(jobs)
    _say(f"{len(sets)} demonstration set(s) for {len(jobs)} jobs ({options.suite}, preset {options.preset})")
    failures: list[JobFailure] = []
    made = execute(
        sets,
        workers=options.jobs,
        cache=options.cache,
        on_rows=lambda job, records: None,
        on_failure=failures.append,
        title=f"{options.suite} ({options.preset}) demonstrations",
        work=prepare_demonstrations,
    )
    return made, failures


class _Recorder:
    """Files each finished job as it comes: its rows upserted into the CSV, its failure (or success) recorded."""

    def __init__(self, csv_path: Path) -> None:
        from minibehavior_abil.runner.failures import failures_path

        self.csv_path = csv_path
        self.failed_file = failures_path(csv_path)
        self.failures: list[JobFailure] = []

    def on_rows(self, job: Job, job_rows: list[dict[str, Any]]) -> None:
        """Upsert the job's rows and clear an earlier failure of it."""
        from minibehavior_abil.reporting.rows import ResultRow, upsert_rows
        from minibehavior_abil.runner.failures import update_failures

        upsert_rows(self.csv_path, [ResultRow(**row) for row in job_rows])
        update_failures(self.failed_file, succeeded=[job])

    def on_failure(self, failure: JobFailure) -> None:
        """Keep the failure for the report and record it beside the CSV."""
        from minibehavior_abil.runner.failures import update_failures

        self.failures.append(failure)
        update_failures(self.failed_file, failed=[failure])
