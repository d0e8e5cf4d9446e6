"""``abil-bench``: the command line. Thin: parse arguments, call one function, print the result.

Each group of commands lives in its own module (``cli.tasks``: list, validate; ``cli.view``: render, play;
``cli.learn``: demos, train, eval; ``cli.run``: run, leaderboard; ``cli.publish``: publish; ``cli.knowledge``:
check-knowledge, repair-knowledge; ``cli.horizon``: horizon; ``cli.compare``: compare; ``cli.docs``: docs build). Heavy imports stay inside the commands.
"""

from __future__ import annotations

import os

import typer

app = typer.Typer(
    name="abil-bench",
    help="Mini-BEHAVIOR household tasks, expert demonstrations, and BC / DT / ABIL learners.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _register_commands() -> None:
    from minibehavior_abil.cli import compare, docs, horizon, knowledge, learn, publish, run, tasks, view

    for group in (tasks, horizon, view, knowledge, learn, run, publish, compare, docs):
        group.register(app)


def main() -> None:
    """Entry point of the ``abil-bench`` console script."""
    # One OpenMP thread that sleeps when idle: spinning threads make small torch models 20x slower here.
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    _register_commands()
    from minibehavior_abil.spec.errors import SpecError

    try:
        app()
    except SpecError as exc:  # a data file went bad under a command: its one line, never a traceback
        typer.echo(f"error: {exc.format()}", err=True)
        raise SystemExit(2) from None


if __name__ == "__main__":
    main()
