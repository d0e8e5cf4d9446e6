"""Helpers shared by the command modules: one-line errors with exit code 2, option parsing."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any, NoReturn

import typer


def fail(message: str, code: int = 2) -> NoReturn:
    """Print ``error: message`` on stderr and exit with ``code`` (bad input: 2)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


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


def parse_value(text: str) -> Any:
    """A ``--set`` value: JSON when it parses (numbers, booleans, lists), else the string itself."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def parse_set_options(items: list[str] | None, methods: bool = True) -> tuple[tuple[str, str, Any], ...]:
    """``["abil-bc.rounds=3"]`` -> ``(("abil-bc", "rounds", 3),)``; malformed entries exit 2."""
    out = []
    for item in items or ():
        key, sep, value = item.partition("=")
        method, dot, field = key.rpartition(".") if methods else ("", "", key)
        if not sep or not field or (methods and not dot) or not value:
            form = "METHOD.FIELD=VALUE" if methods else "FIELD=VALUE"
            fail(f"--set: expected {form}, got {item!r}")
        out.append((method, field, parse_value(value)))
    return tuple(out)
