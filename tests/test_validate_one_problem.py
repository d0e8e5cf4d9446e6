"""``abil-bench validate`` reports one problem per file per pass, and says so in its help and in docs/add_a_task.md."""

from __future__ import annotations

from pathlib import Path

import typer
from typer.testing import CliRunner

from minibehavior_abil.cli import tasks as cli_tasks

ROOT = Path(__file__).resolve().parents[1]
TWO_PROBLEMS = (
    "key: two_problems\nversion: 0\ndescription: test\nroom: {size: 8}\nmax_steps: 30\ncolour: red\n"
    "objects: {table: 1, printer: 1, spaceship: 1}\ninit:\n  - (onfloor printer_0)\ngoal: (ontop printer_0 table_0)\n"
)
"""A task file with an unknown key and an unknown object category."""


def validate(*args: str | Path):
    app = typer.Typer()
    cli_tasks.register(app)
    result = CliRunner().invoke(app, ["validate", *map(str, args)])
    assert "Traceback" not in result.output, result.output
    return result


def test_a_file_with_two_problems_reports_the_first_and_the_help_says_so(tmp_path) -> None:
    path = tmp_path / "two_problems.yaml"
    path.write_text(TWO_PROBLEMS)
    result = validate(path)
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if "two_problems.yaml" in line]
    assert len(lines) == 1 and "1 errors" in result.output, result.output
    path.write_text(TWO_PROBLEMS.replace("colour: red\n", ""))  # the first fixed: the next one shows
    assert "spaceship" in validate(path).output
    help_text = " ".join(validate("--help").output.split())
    assert "first problem only" in help_text and "run again" in help_text, help_text


def test_the_readme_does_not_promise_every_problem_of_a_file_in_one_pass() -> None:
    readme = ROOT / "docs" / "add_a_task.md"  # the README's "Add a task", moved
    if readme.is_file():
        text = " ".join(readme.read_text(encoding="utf-8").split())
        assert "reports every problem in one pass" not in text
        assert (
            "`abil-bench validate` checks every file in one pass and reports each file's first problem"
            in text
        )
