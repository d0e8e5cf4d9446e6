"""``abil-bench run`` (the benchmark) and ``abil-bench leaderboard`` (tables and figures from the CSV)."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from minibehavior_abil.cli.common import fail, parse_set_options, split_list

if TYPE_CHECKING:
    from minibehavior_abil.runner.jobs import Job
    from minibehavior_abil.runner.plan import RunOptions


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
    from minibehavior_abil.runner.plan import RunOptions

    if executor not in ("local", "ray"):
        fail(f"--executor: unknown executor {executor!r} (valid choices: local, ray)")
    if executor == "ray" and importlib.util.find_spec("ray") is None:
        fail("--executor ray needs the optional extra: pip install 'minibehavior-abil[ray]'")
    options = RunOptions(
        suite=suite,
        preset=preset,
        tasks=split_list(tasks),
        methods=split_list(methods),
        splits=split_list(splits),
        seeds=tuple(int(s) for s in split_list(seeds, "--seeds", int) or ()) or None,
        overrides=parse_set_options(set_),
        jobs=jobs,
        executor=executor,
        out=out,
        cache=cache,
    )
    planned = _checked_plan(options)
    csv_path = out / f"{suite}.csv"
    typer.echo(f"{len(planned)} jobs ({suite}, preset {preset}); results in {out}/", err=True)
    try:
        rows = run_suite(options, planned)
    except KeyboardInterrupt:
        message = f"interrupted: finished jobs are cached and their rows are in {csv_path}"
        typer.echo(f"{message}; rerun the same command to resume", err=True)
        raise typer.Exit(130) from None
    typer.echo(f"wrote {len(rows)} rows to {csv_path} and {out / (suite + '.md')}")


def _checked_plan(options: RunOptions) -> list[Job]:
    """Plan the jobs and check every choice, the folders and the existing CSV; one line and exit 2 if bad."""
    from minibehavior_abil.reporting.rows import LeaderboardError, read_rows
    from minibehavior_abil.runner.plan import check_overrides, plan_jobs
    from minibehavior_abil.spec.errors import SpecError

    _check_writable(options.out, "--out")
    _check_writable(options.cache, "--cache")
    try:
        planned = plan_jobs(options)
        check_overrides(planned)
    except SpecError as exc:
        fail(exc.format())
    csv_path = options.out / f"{options.suite}.csv"
    if csv_path.exists():  # rows are upserted into it: refuse a damaged file now, not after the first job
        try:
            read_rows(csv_path)
        except LeaderboardError as exc:
            fail(f"--out: {exc}")
    return planned


def run_suite(options: RunOptions, jobs: list[Job]) -> list[dict[str, Any]]:
    """Run ``jobs`` (cached ones cost nothing) and write ``<out>/<suite>.{csv,md,png}``.

    Rows are upserted into ``<out>/<suite>.csv`` as each job finishes, so an interrupted run loses nothing; the
    markdown and figures are regenerated at the end.
    """
    from minibehavior_abil.reporting.leaderboard import write_leaderboard
    from minibehavior_abil.reporting.rows import ResultRow, upsert_rows
    from minibehavior_abil.runner.executors import execute

    csv_path = Path(options.out) / f"{options.suite}.csv"
    rows = execute(
        jobs,
        executor=options.executor,
        workers=options.jobs,
        cache=options.cache,
        on_rows=lambda job_rows: upsert_rows(csv_path, [ResultRow(**row) for row in job_rows]),
        title=f"{options.suite} ({options.preset})",
    )
    write_leaderboard(csv_path, Path(options.out), options.suite)
    return rows


def _check_writable(path: Path, option: str) -> None:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        fail(f"{option}: cannot write to {path}: {exc.strerror or exc}")


def leaderboard(
    suite: Annotated[str, typer.Option(help="Suite whose CSV to render.")] = "minibehavior",
    out: Annotated[Path, typer.Option(help="Leaderboard directory holding <suite>.csv.")] = Path(
        "leaderboard"
    ),
) -> None:
    """Regenerate <suite>.md and the figures from <out>/<suite>.csv (with the paper's numbers beside ours)."""
    from minibehavior_abil.reporting.leaderboard import write_leaderboard
    from minibehavior_abil.reporting.rows import LeaderboardError

    csv_path = out / f"{suite}.csv"
    if not csv_path.is_file():
        fail(f"{csv_path}: no such leaderboard CSV; run `abil-bench run --suite {suite}` first")
    try:
        write_leaderboard(csv_path, out, suite)
    except LeaderboardError as exc:
        fail(str(exc))
    typer.echo(f"wrote {out / (suite + '.md')}")


def register(app: typer.Typer) -> None:
    """Add the commands to the ``abil-bench`` app."""
    app.command()(run)
    app.command()(leaderboard)
