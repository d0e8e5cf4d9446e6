"""``abil-bench publish``: copy a run's rows from the results folder into a leaderboard, on purpose."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from minibehavior_abil.cli.common import fail


def publish(
    results: Annotated[
        Path,
        typer.Argument(
            help="A results CSV written by `abil-bench run`, e.g. results/minibehavior-default.csv."
        ),
    ],
    out: Annotated[Path, typer.Option(help="Leaderboard directory to publish into.")] = Path("leaderboard"),
    allow_mixed: Annotated[
        bool,
        typer.Option(
            "--allow-mixed", help="Publish even when the file would then hold rows of several code versions."
        ),
    ] = False,
) -> None:
    """Upsert the rows of a results CSV into the leaderboard file of their suite and preset, then regenerate its
    markdown and figures.

    The leaderboard file is <suite>.csv for the suite's protocol preset and <suite>-<preset>.csv for the others.
    It is refused (one line, exit 2) when the file would hold rows of more than one code version (code_hash):
    the message counts the rows per commit; --allow-mixed publishes anyway. Smoke rows are never published.
    Example:

        abil-bench run --preset default --tasks installing_a_printer

        abil-bench publish results/minibehavior-default.csv
    """
    from minibehavior_abil.reporting.leaderboard import write_leaderboard
    from minibehavior_abil.reporting.publish import publish_rows
    from minibehavior_abil.reporting.rows import LeaderboardError

    try:
        done = publish_rows(results, out, allow_mixed=allow_mixed)
        write_leaderboard(done.csv_path, out, done.suite)
    except LeaderboardError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"--out: cannot write to {out}: {exc.strerror or exc}")
    typer.echo(
        f"published {done.added + done.replaced} rows ({done.added} new, {done.replaced} replaced) into"
        f" {done.csv_path}; regenerated {done.csv_path.with_suffix('.md')}"
    )


def register(app: typer.Typer) -> None:
    """Add the command to the ``abil-bench`` app."""
    app.command()(publish)
