"""Helpers shared by the command modules: one-line errors with exit code 2, option parsing, shared options.

The options and arguments that several commands take are ``Annotated`` aliases here, so each command's
signature stays one line per parameter and one help text serves them all.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

TaskKey = Annotated[str, typer.Argument(help="Task key, e.g. installing_a_printer (see `abil-bench list`).")]
"""A task's key (``demos``, ``train``, ``eval``)."""
TaskName = Annotated[str, typer.Argument(help="Task key (sorting_books), gym name or gym id.")]
"""A task's key, gym name or gym id (``play``, ``check-knowledge``)."""
VariantOption = Annotated[str | None, typer.Option(help="Variant (base, gen, n3, ...).")]
"""A task variant; ``None``: the one a gym id names, else ``base`` (``render``, ``play``)."""
TileSize = Annotated[int, typer.Option(help="Pixels per cell.")]
"""Pixels per grid cell of a drawn frame (``render``, ``play``)."""
CACHE = Path(".abil-cache")
"""The default cache root of datasets, checkpoints and results."""
RESULTS = Path("results")
"""The default folder of ``abil-bench run``'s CSV, markdown and figures (git-ignored; never ``leaderboard/``)."""


def fail(message: str, code: int = 2) -> NoReturn:
    """Print ``error: message`` on stderr and exit with ``code`` (bad input: 2)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def check_writable(folder: Path, option: str) -> None:
    """Create ``folder`` and write a probe file in it, before any work: a folder that cannot be written (a path
    under a file, a read-only mount) is one line naming ``option`` and exit 2, not a traceback after the work."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        fail(f"{option}: cannot write to {folder}: {exc.strerror or exc}")


def split_list(text: str | None, option: str = "", kind: Callable[[str], Any] = str) -> tuple | None:
    """``"a,b"`` -> ``("a", "b")``; ``None`` stays ``None``. Empty entries and bad values exit 2 naming the option.

    ``--seeds ,`` or ``--tasks ""`` are mistakes, not "use the default": they are refused.
    """
    if text is None:
        return None
    items = [part.strip() for part in text.split(",")]
    if not all(items):
        fail(f"{option}: expected a comma-separated list without empty entries, got {text!r}")
    try:
        return tuple(kind(item) for item in items)
    except ValueError:
        fail(f"{option}: expected a comma-separated list of {kind.__name__}, got {text!r}")


def parse_set_options(items: list[str] | None, methods: bool = True) -> tuple[tuple[str, str, Any], ...]:
    """``["abil-bc.rounds=3"]`` -> ``(("abil-bc", "rounds", 3),)``; malformed entries exit 2."""
    from minibehavior_abil.runner.configs import parse_value

    out = []
    for item in items or ():
        key, sep, value = item.partition("=")
        method, dot, field = key.rpartition(".") if methods else ("", "", key)
        if not sep or not field or (methods and not dot) or not value:
            form = "METHOD.FIELD=VALUE" if methods else "FIELD=VALUE"
            fail(f"--set: expected {form}, got {item!r}")
        out.append((method, field, parse_value(value)))
    return tuple(out)


def resolve_task(task: str, variant: str | None) -> tuple[str, str]:
    """A task key, gym name (``SortingBooks``) or gym id plus an optional variant -> ``(key, variant)``.

    Raises:
        typer.Exit: (code 2) unknown task or variant, after printing the valid choices.
    """
    from minibehavior_abil.spec.gym_ids import BASE
    from minibehavior_abil.spec.registry import scan_tasks

    scan = scan_tasks()
    specs = scan.specs
    by_id = {spec.gym_id: spec for spec in specs}
    by_name = {spec.name: spec.key for spec in specs if spec.variant == BASE}
    broken = next((b for b in scan.broken if task in (b.key, *(i for i, _ in b.gym_ids))), None)
    if broken is not None:
        fail(broken.error.format())
    if task in by_id:
        key, variant = by_id[task].key, variant or by_id[task].variant
    elif task in scan.task_keys() or task in by_name:
        key = by_name.get(task, task)
    else:
        fail(f"unknown task {task!r} (valid choices: {', '.join(scan.task_keys())})")
    variants = [spec.variant for spec in specs if spec.key == key]
    variant = variant or BASE
    if variant not in variants:
        fail(f"unknown variant {variant!r} of {key} (valid choices: {', '.join(variants)})")
    return key, variant
