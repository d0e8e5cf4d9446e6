"""``abil-bench compare A.csv B.csv``: two leaderboard files cell by cell, as markdown and a figure."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from minibehavior_abil.cli.common import fail, split_list


def compare_command(
    a: Annotated[Path, typer.Argument(help="The first leaderboard CSV (A).")],
    b: Annotated[Path, typer.Argument(help="The second leaderboard CSV (B); differences are B − A.")],
    suite: Annotated[
        str | None, typer.Option(help="The suite to compare (default: the one suite both files have).")
    ] = None,
    out: Annotated[Path | None, typer.Option(help="Write the markdown here instead of printing it.")] = None,
    figure: Annotated[Path | None, typer.Option(help="Also draw Δ per cell with its interval (PNG).")] = None,
    ignore: Annotated[
        str | None,
        typer.Option(help="Cell columns to average over, e.g. demos (two presets of different budgets)."),
    ] = None,
) -> None:
    """Compare two leaderboard CSVs cell by cell: mean over seeds with a 95% t interval on each side, Δ = B − A.

    A cell is one method on one (split, task, train and eval variant, demonstrations, knowledge perturbation).
    Differences whose intervals do not overlap (larger than the seeds' spread) are marked; cells present in only
    one file are listed; macro rows average each split and method over the common cells.

    Examples: `abil-bench compare leaderboard/minibehavior.csv new.csv --out diff.md --figure diff.png`,
    `abil-bench compare leaderboard/minibehavior.csv leaderboard/minibehavior-default.csv --ignore demos`.
    """
    from minibehavior_abil.files import atomic_write_bytes
    from minibehavior_abil.reporting import compare as comparing
    from minibehavior_abil.reporting.rows import LeaderboardError

    try:
        comparison = comparing.compare(a, b, suite, split_list(ignore, "--ignore") or ())
        text = comparing.markdown(comparison)
        png = comparing.figure(comparison) if figure is not None else None
    except LeaderboardError as exc:
        fail(str(exc))
    if png is not None and figure is not None:
        atomic_write_bytes(figure, png)
        typer.echo(f"wrote {figure}", err=True)
    if out is None:
        typer.echo(text, nl=False)
    else:
        atomic_write_bytes(out, text.encode("utf-8"))
        typer.echo(f"wrote {out}", err=True)


def register(app: typer.Typer) -> None:
    """Add ``compare`` to the ``abil-bench`` app."""
    app.command("compare")(compare_command)
