"""``abil-bench list | validate``: browse and check the task files.

Neither command imports torch; both only read the YAML files (``validate`` also samples layouts with the engine).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from minibehavior_abil.cli.common import fail


def list_command(
    as_json: Annotated[
        bool, typer.Option("--json", help="Print one JSON object per (task, variant).")
    ] = False,
    suite: Annotated[
        str, typer.Option(help="List this suite's tasks (tasks/suites/<name>.yaml), e.g. babyai.")
    ] = "minibehavior",
) -> None:
    """List every task with its variants, gym ids, grid size, objects and horizon.

    Task files that do not load are named on stderr (exit code 0: the healthy tasks are listed).
    Examples: `abil-bench list`, `abil-bench list --suite babyai`, `abil-bench list --json | jq '.[].gym_id'`.
    """
    specs = _suite_specs(suite)
    if as_json:
        typer.echo(json.dumps([_json_row(s) for s in specs], indent=2))
    else:
        _print_table(suite, specs)


def _json_row(s: Any) -> dict[str, Any]:
    """One (task, variant) of ``list --json``."""
    return {
        "task": s.key,
        "variant": s.variant,
        "gym_id": s.gym_id,
        "width": s.width,
        "height": s.height,
        "rooms": [getattr(s, "rows", 1), getattr(s, "cols", 1)],
        "max_steps": s.max_steps,
        "objects": getattr(s, "layout_summary", None) or dict(s.objects),
        "description": s.description,
    }


def _print_table(suite: str, specs: list) -> None:
    """One row per task: its variants, gym ids, grid sizes, base objects and horizons."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{suite}: {len({s.key for s in specs})} tasks, {len(specs)} environments")
    for column in ("task", "variants", "gym ids", "grid", "objects (base)", "max_steps"):
        table.add_column(column, overflow="fold")
    for key in dict.fromkeys(s.key for s in specs):
        group = [s for s in specs if s.key == key]
        grids = dict.fromkeys(f"{s.width}x{s.height}" for s in group)
        steps = dict.fromkeys(str(s.max_steps) for s in group)
        table.add_row(
            key,
            ", ".join(s.variant for s in group),
            "\n".join(s.gym_id for s in group),
            " / ".join(grids),
            _objects_text(group[0]),
            " / ".join(steps),
        )
    Console(width=None if sys.stdout.isatty() else 200).print(table)


def _suite_specs(suite: str) -> list:
    """The specs to list: every Mini-BEHAVIOR task file (broken ones named on stderr), or the suite's tasks."""
    from minibehavior_abil.domains import suite_domain
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN
    from minibehavior_abil.spec.registry import scan_tasks
    from minibehavior_abil.spec.suite import load_suite

    try:
        loaded = load_suite(suite)
    except SpecError as error:
        if suite != "minibehavior":  # the default listing survives a broken task file (it names it below)
            fail(str(error))
        loaded = None
    if loaded is None or loaded.domain == DEFAULT_DOMAIN:  # every task file of the domain
        scan = scan_tasks()
        for broken in scan.broken:
            typer.echo(f"broken task file: {broken.error.format()}", err=True)
        if scan.broken:
            typer.echo(
                f"{len(scan.broken)} task file(s) not loaded; `abil-bench validate` lists every problem",
                err=True,
            )
        return list(scan.specs)
    tasks = suite_domain(loaded).tasks
    return [tasks.load_task(key, variant) for key in loaded.tasks for variant in tasks.variant_names(key)]


def _objects_text(spec: Any) -> str:
    """What a spec places: its own ``layout_summary`` (BabyAI), else the category counts (Mini-BEHAVIOR)."""
    summary = getattr(spec, "layout_summary", None)
    if summary is not None:
        return summary
    return " ".join(f"{cat}×{n}" if n > 1 else cat for cat, n in spec.objects)


# ------------------------------------------------------------------------------------------------ validate
def validate_command(
    paths: Annotated[
        list[Path] | None,
        typer.Argument(help="Files or folders to check (default: all of tasks/ and knowledge/)."),
    ] = None,
) -> None:
    """Check task, catalog, suite and knowledge YAML files; print one line per error.

    Every file is checked in one pass, and each reports its first problem only (a suite file one per task it
    names): fix it and run again to see the next one. Task files are also sampled (seeds 0-2 for every variant) to catch impossible placements. Exit code 2 when
    any file has errors, 0 otherwise.

    Examples: `abil-bench validate`, `abil-bench validate tasks/making_tea.yaml`, `abil-bench validate knowledge/`.
    """
    from minibehavior_abil.domains import validate_paths
    from minibehavior_abil.spec.checks import default_paths, expand_paths

    files = expand_paths(paths) if paths else default_paths()
    errors = validate_paths(
        files, note=lambda line: typer.echo(f"note: {line}"), warn=lambda line: typer.echo(f"warning: {line}")
    )
    for error in errors:
        typer.echo(error.format().replace("\n", " "))
    typer.echo(f"{len(files)} files checked, {len(errors)} errors")
    raise typer.Exit(2 if errors else 0)


def register(app: typer.Typer) -> None:
    """Add ``list`` and ``validate`` to the ``abil-bench`` app."""
    app.command("list")(list_command)
    app.command("validate")(validate_command)
