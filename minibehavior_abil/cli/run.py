"""``abil-bench run`` (the benchmark) and ``abil-bench leaderboard`` (tables and figures from the CSV)."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from minibehavior_abil.cli.common import fail, parse_set_options, split_list

if TYPE_CHECKING:
    from minibehavior_abil.runner.failures import JobFailure
    from minibehavior_abil.runner.jobs import Job
    from minibehavior_abil.runner.options import RunOptions


def run(
    suite: Annotated[str, typer.Option(help="Suite name: tasks/suites/<name>.yaml.")] = "minibehavior",
    preset: Annotated[
        str, typer.Option(help="Budget preset of the suite: default (~30 min), paper, smoke.")
    ] = "default",
    tasks: Annotated[
        str | None, typer.Option(help="Comma-separated task keys (default: the preset's).")
    ] = None,
    methods: Annotated[
        str | None, typer.Option(help="Comma-separated methods, e.g. bc,abil-bc or pkg.mod:factory.")
    ] = None,
    splits: Annotated[
        str | None, typer.Option(help="Comma-separated splits: basic, gen, compositional.")
    ] = None,
    seeds: Annotated[
        str | None, typer.Option(help="Comma-separated learner seeds (default: the preset's).")
    ] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="Override a learner field: METHOD.FIELD=VALUE (repeatable)."),
    ] = None,
    jobs: Annotated[
        int, typer.Option(help="Parallel worker processes (default: CPU count).", min=1)
    ] = os.cpu_count() or 1,
    executor: Annotated[str, typer.Option(help="local (process pool) or ray (optional extra).")] = "local",
    ray_address: Annotated[
        str | None,
        typer.Option(
            help="Ray cluster to join with --executor ray: auto, host:port, ray://host:port "
            "(default: $RAY_ADDRESS, else start a local instance)."
        ),
    ] = None,
    out: Annotated[Path, typer.Option(help="Leaderboard directory (CSV, markdown, figures).")] = Path(
        "leaderboard"
    ),
    cache: Annotated[Path, typer.Option(help="Cache for datasets, checkpoints and results.")] = Path(
        ".abil-cache"
    ),
) -> None:
    """Run a benchmark suite end to end: demonstrations, training, evaluation, leaderboard.

    Every job (task x split x method x seed) is cached under the hash of its config: an interrupted run resumes
    where it stopped, and a repeated run costs nothing. Example:

        abil-bench run --suite minibehavior --preset smoke --jobs 2
    """
    from minibehavior_abil.runner.options import InvalidOptions, RunOptions

    _check_executor(executor, ray_address)
    try:
        options = RunOptions(
            suite=suite,
            preset=preset,
            tasks=split_list(tasks, "--tasks"),
            methods=split_list(methods, "--methods"),
            splits=split_list(splits, "--splits"),
            seeds=split_list(seeds, "--seeds", int),
            overrides=parse_set_options(set_),
            jobs=jobs,
            executor=executor,
            ray_address=ray_address,
            out=out,
            cache=cache,
        )
    except InvalidOptions as exc:
        fail(str(exc))
    planned = _checked_plan(options)
    csv_path = leaderboard_csv(options)
    _announce(options, planned)
    from minibehavior_abil.runner.ray_cluster import ClusterError

    try:
        rows, failures = run_suite(options, planned)
    except ClusterError as exc:  # the cluster went away between the check and the connection
        fail(str(exc))
    except KeyboardInterrupt:
        message = f"interrupted: finished jobs are cached and their rows are in {csv_path}"
        typer.echo(f"{message}; rerun the same command to resume", err=True)
        raise typer.Exit(130) from None
    if rows:
        typer.echo(f"wrote {len(rows)} rows to {csv_path} and {csv_path.with_suffix('.md')}")
    if failures:
        from minibehavior_abil.runner.failures import failures_path

        typer.echo(
            f"{len(failures)} of {len(planned)} jobs failed (listed in {failures_path(csv_path)}):", err=True
        )
        for failure in failures:
            typer.echo(f"  {failure.summary()}", err=True)
        raise typer.Exit(1)


def leaderboard_csv(options: RunOptions) -> Path:
    """``<out>/<suite>.csv`` for the suite's protocol preset, ``<out>/<suite>-<preset>.csv`` for the others."""
    from minibehavior_abil.spec.suite import load_suite

    return Path(options.out) / f"{load_suite(options.suite).leaderboard_stem(options.preset)}.csv"


def _announce(options: RunOptions, planned: list[Job]) -> None:
    """Before any work: how many jobs, how many are cached or restart, roughly how long, tasks outside the suite."""
    from minibehavior_abil.runner.jobs import is_cached, running_marker
    from minibehavior_abil.runner.plan import outside_suite
    from minibehavior_abil.spec.suite import load_suite

    suite = load_suite(options.suite)
    for task in outside_suite(sorted({job.task for job in planned}), suite):
        typer.echo(
            f"note: {task} is not part of suite {suite.name}; it runs with the splits' common train/eval variants"
            f" (list it under tasks: in {suite.path} to make it part of the suite)",
            err=True,
        )
    cached = sum(is_cached(job, options.cache) for job in planned)
    restarted = sum(running_marker(job, options.cache).exists() for job in planned)
    parts = [f"{len(planned)} jobs ({suite.name}, preset {options.preset})"]
    if cached:
        parts.append(f"{cached} found in the cache")
    parts.append(_estimate(options, suite, len(planned) - cached))
    typer.echo("; ".join(parts) + f"; results in {leaderboard_csv(options)}", err=True)
    if restarted:
        typer.echo(
            f"{restarted} job(s) were running when the last run was interrupted; they restart (their finished"
            " steps, such as demonstrations and checkpoints, are reused)",
            err=True,
        )


def _estimate(options: RunOptions, suite: Any, to_run: int) -> str:
    """Rough wall time from the preset's measured minutes, scaled by the share of its jobs left and the workers."""
    from minibehavior_abil.runner.options import RunOptions
    from minibehavior_abil.runner.plan import plan_jobs

    minutes = suite.preset(options.preset).minutes
    if to_run == 0:
        return "nothing to run"
    if minutes is None:
        return "no time estimate for this preset"
    full = len(plan_jobs(RunOptions(suite=options.suite, preset=options.preset)))
    workers = max(1, min(options.jobs, to_run))
    left = minutes * to_run / max(1, full) * 2 / workers
    return (
        f"roughly {left:.0f} min on {workers} worker(s)"
        if left >= 1
        else f"under a minute on {workers} worker(s)"
    )


def _checked_plan(options: RunOptions) -> list[Job]:
    """Plan the jobs and check every choice, the folders and the existing CSV; one line and exit 2 if bad."""
    from minibehavior_abil.reporting.rows import LeaderboardError, read_rows
    from minibehavior_abil.runner.configs import check_overrides
    from minibehavior_abil.runner.plan import plan_jobs
    from minibehavior_abil.spec.errors import SpecError

    _check_writable(options.out, "--out")
    _check_writable(options.cache, "--cache")
    try:
        planned = plan_jobs(options)
        check_overrides(planned)
    except SpecError as exc:
        fail(exc.format())
    csv_path = leaderboard_csv(options)
    if csv_path.exists():  # rows are upserted into it: refuse a damaged file now, not after the first job
        try:
            read_rows(csv_path)
        except LeaderboardError as exc:
            fail(f"--out: {exc}")
    return planned


def run_suite(options: RunOptions, jobs: list[Job]) -> tuple[list[dict[str, Any]], list[JobFailure]]:
    """Run ``jobs`` (cached ones cost nothing) and write the preset's leaderboard CSV, markdown and figures, and
    ``<stem>-kb_perturbations.csv`` beside the CSV (the record of every knowledge perturbation the splits ask for).

    Rows are upserted into the CSV as each job finishes, so an interrupted run loses nothing; a job that raises
    is recorded in ``<csv stem>-failures.csv`` and the others go on. The markdown and figures are regenerated
    at the end. Returns the rows and the failures.
    """
    from minibehavior_abil.reporting.leaderboard import perturbation_log_path, write_leaderboard
    from minibehavior_abil.reporting.rows import ResultRow, upsert_rows
    from minibehavior_abil.runner.executors import execute
    from minibehavior_abil.runner.failures import failures_path, update_failures
    from minibehavior_abil.runner.perturbations import write_perturbation_log
    from minibehavior_abil.runner.plan import planned_perturbations

    csv_path = leaderboard_csv(options)
    write_perturbation_log(perturbation_log_path(csv_path), planned_perturbations(options))
    failed_file = failures_path(csv_path)
    failures: list[JobFailure] = []

    def on_rows(job: Job, job_rows: list[dict[str, Any]]) -> None:
        upsert_rows(csv_path, [ResultRow(**row) for row in job_rows])
        update_failures(failed_file, succeeded=[job])

    def on_failure(failure: JobFailure) -> None:
        failures.append(failure)
        update_failures(failed_file, failed=[failure])

    rows = execute(
        jobs,
        executor=options.executor,
        workers=options.jobs,
        cache=options.cache,
        on_rows=on_rows,
        on_failure=on_failure,
        title=f"{options.suite} ({options.preset})",
        ray_address=options.ray_address,
    )
    if csv_path.exists():
        write_leaderboard(csv_path, Path(options.out), options.suite)
    return rows, failures


def _check_executor(executor: str, ray_address: str | None) -> None:
    """The executor exists, Ray is installed for it and its cluster answers; else one line and exit 2."""
    if executor not in ("local", "ray"):
        fail(f"--executor: unknown executor {executor!r} (valid choices: local, ray)")
    if ray_address is not None and executor != "ray":
        fail("--ray-address: only used with --executor ray")
    if executor != "ray":
        return
    if importlib.util.find_spec("ray") is None:
        fail("--executor ray needs the optional extra: pip install 'minibehavior-abil[ray]'")
    from minibehavior_abil.runner.ray_cluster import ClusterError, check_address

    try:  # before planning: an unreachable cluster is one line, not a progress bar
        check_address(ray_address)
    except ClusterError as exc:
        fail(str(exc))


def _check_writable(path: Path, option: str) -> None:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        fail(f"{option}: cannot write to {path}: {exc.strerror or exc}")


def leaderboard(
    suite: Annotated[str, typer.Option(help="Suite whose CSV files to render.")] = "minibehavior",
    out: Annotated[Path, typer.Option(help="Leaderboard directory holding the suite's CSV files.")] = Path(
        "leaderboard"
    ),
) -> None:
    """Regenerate the markdown and figures of every leaderboard CSV of the suite in --out (one per preset).

    ``<suite>.csv`` holds the suite's protocol preset (the paper's), ``<suite>-<preset>.csv`` each other one.
    """
    from minibehavior_abil.reporting.leaderboard import write_leaderboard
    from minibehavior_abil.reporting.rows import LeaderboardError

    files = [p for p in sorted(out.glob(f"{suite}*.csv")) if _is_leaderboard(p.stem, suite)]
    if not files:
        fail(f"{out}: no leaderboard CSV of suite {suite!r}; run `abil-bench run --suite {suite}` first")
    for csv_path in files:
        try:
            write_leaderboard(csv_path, out, suite)
        except LeaderboardError as exc:
            fail(str(exc))
        typer.echo(f"wrote {csv_path.with_suffix('.md')}")


def _is_leaderboard(stem: str, suite: str) -> bool:
    return stem == suite or (stem.startswith(f"{suite}-") and not stem.endswith("-failures"))


def register(app: typer.Typer) -> None:
    """Add the commands to the ``abil-bench`` app."""
    app.command()(run)
    app.command()(leaderboard)
