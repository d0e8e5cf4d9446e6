"""``abil-bench horizon TASK``: the expert's episode lengths on a task and the horizon the project's rule gives.

A task author sets ``max_steps`` by this rule (1.1 x the expert's worst case, rounded up to ten:
:mod:`minibehavior_abil.experts.report`) without writing Python.
"""

from __future__ import annotations

from typing import Annotated

import typer

from minibehavior_abil.cli.common import TaskName, fail, resolve_task


def horizon_command(
    task: TaskName,
    variant: Annotated[str | None, typer.Option(help="Only this variant (default: every variant).")] = None,
    seeds: Annotated[int, typer.Option(help="How many seeds per variant.")] = 100,
    start: Annotated[int, typer.Option(help="The first seed (seeds START..START+N-1).")] = 0,
) -> None:
    """Run the expert on a task's variants and print its lengths and the horizon the rule gives.

    For each variant: how many seeds the expert solved, the min / mean / max episode length, the seed of the
    worst case, the rule's horizon (1.1 x the worst case, rounded up to a multiple of ten) and whether the task
    file's max_steps meets it. Episodes may run past max_steps (up to 5x), so a horizon that is too short shows.
    Exit code 0 when every variant's max_steps meets the rule, 1 when one does not, 2 on bad input.

    Examples: `abil-bench horizon installing_a_printer --seeds 20`, `abil-bench horizon making_tea --variant gen`.
    """
    from minibehavior_abil.experts.report import ROUND_TO, measure
    from minibehavior_abil.spec.task import load_task, variant_names

    if seeds < 1 or start < 0:
        fail(f"--seeds must be >= 1 and --start >= 0, got {seeds} and {start}")
    key, chosen = resolve_task(task, variant)
    variants = [chosen] if variant is not None else variant_names(key)
    rows = [measure(load_task(key, v), range(start, start + seeds)) for v in variants]
    typer.echo(f"{key}: the knowledge expert on seeds {start}..{start + seeds - 1}")
    typer.echo("")
    typer.echo(
        "| variant | solved | min | mean | max | worst seed | rule horizon | max_steps | meets the rule |"
    )
    typer.echo("|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        solved = row.solved
        worst = row.worst
        low, mean = (min(solved), f"{sum(solved) / len(solved):.1f}") if solved else ("–", "–")
        seed, high = worst if worst is not None else ("–", "–")
        verdict = "yes" if row.meets_rule else "no"
        typer.echo(
            f"| {row.variant} | {len(solved)}/{len(row.lengths)} | {low} | {mean} | {high} | {seed} | "
            f"{row.horizon or '–'} | {row.max_steps} | {verdict} |"
        )
    typer.echo("")
    typer.echo(f"rule: max_steps >= 1.1 x the expert's worst case, rounded up to a multiple of {ROUND_TO}")
    for row in rows:
        for seed, reason in row.failures:
            typer.echo(f"unsolved: {row.variant} seed {seed}: {reason}")
        if row.horizon is not None and row.max_steps < row.horizon:
            typer.echo(f"too short: {row.variant}: max_steps {row.max_steps} < {row.horizon}; raise it")
    raise typer.Exit(0 if all(row.meets_rule for row in rows) else 1)


def register(app: typer.Typer) -> None:
    """Add ``horizon`` to the ``abil-bench`` app."""
    app.command("horizon")(horizon_command)
