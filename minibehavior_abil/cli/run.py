"""``abil-bench run`` (the benchmark) and ``abil-bench leaderboard`` (tables and figures from the CSV)."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from minibehavior_abil import prepare_suite, run_suite
from minibehavior_abil.cli.common import CACHE, RESULTS, check_writable, fail, parse_set_options, split_list
from minibehavior_abil.runner.suite import announce, leaderboard_csv

if TYPE_CHECKING:
    from minibehavior_abil.runner.failures import JobFailure
    from minibehavior_abil.runner.jobs import Job
    from minibehavior_abil.runner.options import RunOptions


SuiteOption = Annotated[str, typer.Option(help="Suite name: tasks/suites/<name>.yaml.")]
PresetOption = Annotated[
    str, typer.Option(help="Budget preset of the suite: default (~30 min), paper, smoke.")
]
TasksOption = Annotated[str | None, typer.Option(help="Comma-separated task keys (default: the preset's).")]
MethodsOption = Annotated[
    str | None, typer.Option(help="Comma-separated methods, e.g. bc,abil-bc or pkg.mod:factory.")
]
SplitsOption = Annotated[str | None, typer.Option(help="Comma-separated splits: basic, gen, compositional.")]
SeedsOption = Annotated[
    str | None,
    typer.Option(
        help="Comma-separated learner seeds (default: the preset's); one whose demonstrations would reach the "
        "evaluation seeds (1000 with the shipped scheme) is refused before any work."
    ),
]
MethodSetOption = Annotated[
    list[str] | None, typer.Option("--set", help="Override a learner field: METHOD.FIELD=VALUE (repeatable).")
]
JobsOption = Annotated[int, typer.Option(help="Parallel worker processes (default: CPU count).", min=1)]
ExecutorOption = Annotated[
    str,
    typer.Option(
        help="local (process pool) or ray (optional extra). With ray, every node is checked before the first "
        "job: a node that cannot import what a job needs (or has other versions than this machine) is named in "
        "one line and gets no jobs; if no node passes, the run stops (exit 2). docs/cluster.md."
    ),
]
RayAddressOption = Annotated[
    str | None,
    typer.Option(
        help="Ray cluster to join with --executor ray: auto, host:port, ray://host:port (Ray Client) "
        "(default: $RAY_ADDRESS, else start a local instance)."
    ),
]
DemosOnlyOption = Annotated[
    bool,
    typer.Option(
        "--demos-only",
        help="Only make (or reuse) the demonstration sets the planned jobs train on, each once, then stop; "
        "the same command without it trains on them.",
    ),
]
VerboseOption = Annotated[
    bool,
    typer.Option(
        "--verbose",
        help="When jobs fail, print each one's traceback at the end of the run (without it, the summary names "
        "the file beside the failures CSV that holds it: <out>/<suite>-<preset>-failures/<job>.txt).",
    ),
]
LeaderboardOut = Annotated[
    Path,
    typer.Option(
        help="Results directory (CSV, markdown, figures), never the committed leaderboard/: "
        "`abil-bench publish` copies rows into it."
    ),
]
RunCache = Annotated[Path, typer.Option(help="Cache for datasets, checkpoints and results.")]
CPU_COUNT = os.cpu_count() or 1


def run(
    suite: SuiteOption = "minibehavior",
    preset: PresetOption = "default",
    tasks: TasksOption = None,
    methods: MethodsOption = None,
    splits: SplitsOption = None,
    seeds: SeedsOption = None,
    set_: MethodSetOption = None,
    jobs: JobsOption = CPU_COUNT,
    executor: ExecutorOption = "local",
    ray_address: RayAddressOption = None,
    demos_only: DemosOnlyOption = False,
    verbose: VerboseOption = False,
    out: LeaderboardOut = RESULTS,
    cache: RunCache = CACHE,
) -> None:
    """Run a benchmark suite end to end: demonstrations, training, evaluation, a leaderboard in results/.

    The CSV, markdown and figures go to --out (default results/ in the current directory, beside .abil-cache/),
    never into the committed leaderboard/: `abil-bench publish results/<suite>.csv` is the one way there.

    Every job (task x split x method x seed) is cached under the hash of its config: an interrupted run resumes
    where it stopped, and a repeated run recomputes nothing. Example:

        abil-bench run --suite minibehavior --preset smoke --jobs 2

    With --demos-only it makes the demonstrations and stops: the expert's share of a long run, checked up front.

    A job that raises does not stop the others: it is listed in <out>/<suite>-<preset>-failures.csv, its
    traceback kept in <out>/<suite>-<preset>-failures/<job>.txt, and the run ends with a summary naming each
    file (--verbose prints the tracebacks themselves) and exit code 1.
    """
    if demos_only and executor != "local":
        fail("--demos-only: demonstrations are made by the local executor (--executor local)")
    _check_executor(executor, ray_address)
    lists = {"tasks": tasks, "methods": methods, "splits": splits, "seeds": seeds}
    options = _run_options(
        lists,
        set_,
        suite=suite,
        preset=preset,
        jobs=jobs,
        executor=executor,
        ray_address=ray_address,
        out=out,
        cache=cache,
    )
    planned = _checked_plan(options)
    if demos_only:
        _prepare_planned(options, planned)
    else:
        _run_planned(options, planned, verbose)


def _run_options(lists: dict[str, str | None], set_: list[str] | None, **values: Any) -> RunOptions:
    """The run's options from the command line: comma-separated lists and ``--set`` parsed, all checked."""
    from minibehavior_abil.runner.options import InvalidOptions, RunOptions

    parsed = {
        name: split_list(text, f"--{name}", int if name == "seeds" else str) for name, text in lists.items()
    }
    try:
        return RunOptions(**parsed, overrides=parse_set_options(set_), **values)
    except InvalidOptions as exc:
        fail(str(exc))


def _run_planned(options: RunOptions, planned: list[Job], verbose: bool = False) -> None:
    """Announce, run and report the planned jobs; exit 130 when interrupted, 1 when a job failed (each failure
    with the file holding its traceback, or the traceback itself when ``verbose``)."""
    csv_path = leaderboard_csv(options)
    announce(options, planned)
    from minibehavior_abil.runner.cluster import ClusterError

    try:
        rows, failures = run_suite(options, planned)
    except ClusterError as exc:  # the cluster went away since the check, or none of its nodes can run a job
        fail(str(exc))
    except KeyboardInterrupt:
        message = f"interrupted: finished jobs are cached and their rows are in {csv_path}"
        typer.echo(f"{message}; rerun the same command to resume", err=True)
        raise typer.Exit(130) from None
    if rows:
        typer.echo(f"wrote {len(rows)} rows to {csv_path} and {csv_path.with_suffix('.md')}")
        from minibehavior_abil.reporting.publish import SMOKE_PRESET

        if options.preset != SMOKE_PRESET:
            typer.echo(
                f"to put them into the committed leaderboard/: abil-bench publish {csv_path}", err=True
            )
    if failures:
        _report_failures(failures, len(planned), csv_path, verbose)


def _report_failures(failures: list[JobFailure], planned: int, csv_path: Path, verbose: bool) -> None:
    """The failed jobs on stderr, each with its traceback's file (or, ``verbose``, the traceback); exit 1."""
    from minibehavior_abil.runner.failures import failures_path, traceback_path

    listing = failures_path(csv_path)
    typer.echo(f"{len(failures)} of {planned} jobs failed (listed in {listing}):", err=True)
    for failure in failures:
        typer.echo(f"  {failure.summary()}", err=True)
        if verbose:
            typer.echo(
                failure.details.rstrip() or "  (no traceback: the worker ended before reporting one)",
                err=True,
            )
        else:
            typer.echo(f"    traceback: {traceback_path(listing, failure.job)}", err=True)
    if not verbose:
        typer.echo("the files hold the tracebacks; with --verbose a run prints them here", err=True)
    raise typer.Exit(1)


def _prepare_planned(options: RunOptions, planned: list[Job]) -> None:
    """Make the planned jobs' demonstration sets and say what was made; exit 130 when interrupted, 1 when the
    expert failed on a set."""
    try:
        made, failures = prepare_suite(options, planned)
    except KeyboardInterrupt:
        typer.echo(
            "interrupted: finished demonstration sets are cached; rerun the same command to resume", err=True
        )
        raise typer.Exit(130) from None
    generated = sum(bool(record["generated"]) for record in made)
    episodes = sum(int(record["episodes"]) for record in made)
    typer.echo(
        f"{len(made)} demonstration set(s) ready ({episodes} episodes): {generated} generated now,"
        f" {len(made) - generated} found in the cache, under {Path(options.cache) / 'datasets'}"
    )
    if failures:
        typer.echo(f"{len(failures)} demonstration set(s) failed:", err=True)
        for failure in failures:
            job = failure.job
            typer.echo(
                f"  {job.task}/{job.train_variant}, {job.demos} demonstrations from seed {job.demo_seed}:"
                f" {failure.error}",
                err=True,
            )
        raise typer.Exit(1)


def _checked_plan(options: RunOptions) -> list[Job]:
    """Plan the jobs and check every choice, the folders and the existing CSV; one line and exit 2 if bad."""
    from minibehavior_abil.reporting.rows import LeaderboardError, read_rows
    from minibehavior_abil.runner.configs import check_overrides
    from minibehavior_abil.runner.plan import plan_jobs
    from minibehavior_abil.spec.errors import SpecError

    _check_not_committed(options.out)
    check_writable(options.out, "--out")
    check_writable(options.cache, "--cache")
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


def _check_executor(executor: str, ray_address: str | None) -> None:
    """The executor exists, Ray is installed for it and its cluster answers; else one line and exit 2."""
    from minibehavior_abil.runner.options import EXECUTORS

    if executor not in EXECUTORS:
        fail(f"--executor: unknown executor {executor!r} (valid choices: {', '.join(EXECUTORS)})")
    if ray_address is not None and executor != "ray":
        fail("--ray-address: only used with --executor ray")
    if executor != "ray":
        return
    if importlib.util.find_spec("ray") is None:
        fail("--executor ray needs the optional extra: pip install 'minibehavior-abil[ray]'")
    from minibehavior_abil.runner.cluster import ClusterError, check_address

    try:  # before planning: an unreachable cluster is one line, not a progress bar
        check_address(ray_address)
    except ClusterError as exc:
        fail(str(exc))


def _check_not_committed(out: Path) -> None:
    """A run never writes into the committed leaderboard/ (its rows would mix with the committed ones)."""
    from minibehavior_abil.resources import committed_leaderboard

    committed = committed_leaderboard()
    if committed is not None and out.resolve() == committed.resolve():
        fail(
            f"--out: {out} is the committed leaderboard; run into another folder (default {RESULTS}/) and"
            f" publish its rows with `abil-bench publish {RESULTS}/<file>.csv`"
        )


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

    files = leaderboard_files(out, suite)
    if not files:
        fail(f"{out}: no leaderboard CSV of suite {suite!r}; run `abil-bench run --suite {suite}` first")
    for csv_path in files:
        try:
            write_leaderboard(csv_path, out, suite)
        except LeaderboardError as exc:
            fail(str(exc))
        typer.echo(f"wrote {csv_path.with_suffix('.md')}")


def leaderboard_files(out: Path, suite: str) -> list[Path]:
    """The suite's leaderboard CSVs in ``out``: ``<suite>.csv`` and ``<suite>-<preset>.csv``, without the
    records a run writes beside them (its failures, its knowledge perturbations)."""
    from minibehavior_abil.reporting.leaderboard import perturbation_log_path
    from minibehavior_abil.runner.failures import failures_path

    found = sorted(out.glob(f"{suite}*.csv"))
    sidecars = {record(path) for path in found for record in (failures_path, perturbation_log_path)}
    return [
        path
        for path in found
        if path not in sidecars
        and (path.stem == suite or path.stem.startswith(f"{suite}-"))
        and not path.stem.endswith("-failures")
    ]


def register(app: typer.Typer) -> None:
    """Add the commands to the ``abil-bench`` app."""
    app.command()(run)
    app.command()(leaderboard)
