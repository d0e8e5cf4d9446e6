"""Run ``abil-bench`` commands in-process through typer's test runner (shared by the CLI tests)."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from minibehavior_abil import cli


def invoke(*args: str | Path):
    """The result of ``abil-bench ARGS``; a traceback in its output fails the test (bad input must not raise)."""
    if not cli.app.registered_commands:
        cli._register_commands()
    result = CliRunner().invoke(cli.app, [str(a) for a in args])
    assert "Traceback" not in result.output, result.output
    return result
