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


def snapshot(directory: Path) -> dict[str, bytes]:
    """Every file under ``directory`` (relative path -> bytes): to check that a refused command wrote nothing."""
    return {str(p.relative_to(directory)): p.read_bytes() for p in directory.rglob("*") if p.is_file()}


def assert_one_line_error(result, *fragments: str) -> str:
    """The command failed with exit 2 and one ``error:`` line holding every fragment; that line."""
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]
