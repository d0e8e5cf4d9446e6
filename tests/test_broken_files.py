"""A broken data file never takes the package down, and ``validate`` reports each problem once (issue 9.1).

The command-line checks run the CLI in a subprocess on a copy of ``tasks/`` and ``knowledge/`` (through
``ABIL_BENCH_ROOT``), because importing the package registers every task: that import is what must survive.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import minibehavior_abil
from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import parse_task_file

PACKAGE_PARENT = Path(minibehavior_abil.__file__).resolve().parents[1]


@pytest.fixture
def root(tmp_path: Path) -> Path:
    """A writable copy of the data files."""
    shutil.copytree(tasks_dir(), tmp_path / "tasks")
    shutil.copytree(knowledge_dir(), tmp_path / "knowledge")
    return tmp_path


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))


def run(
    root: Path, *args: str, code: str | None = None, cwd: Path | None = None
) -> subprocess.CompletedProcess:
    """``python -m minibehavior_abil ARGS`` (or ``python -c CODE``) on the data under ``root``, from ``cwd``."""
    env = {**os.environ, "ABIL_BENCH_ROOT": str(root), "PYTHONPATH": str(PACKAGE_PARENT)}
    command = [sys.executable, "-c", code] if code else [sys.executable, "-m", "minibehavior_abil", *args]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120, cwd=cwd)
    assert "Traceback" not in result.stdout + result.stderr, result.stdout + result.stderr
    return result


def test_a_broken_task_file_beside_healthy_ones(root):
    edit(root / "tasks" / "making_tea.yaml", "\nmax_steps:", "\nmax_step:")
    assert run(root, "--help").returncode == 0
    listed = run(root, "list")
    assert listed.returncode == 0
    assert "sorting_books" in listed.stdout and "making_tea" not in listed.stdout
    assert "making_tea.yaml" in listed.stderr and "max_step" in listed.stderr
    checked = run(root, "validate")
    assert checked.returncode == 2
    assert "making_tea.yaml:" in checked.stdout
    assert "max_step: unknown key; did you mean the required key 'max_steps'?" in checked.stdout
    assert "valid choices:" in checked.stdout


def make_errors(root, healthy: str, broken: tuple[str, ...]) -> list[str]:
    """``gym.make`` of ``healthy`` (which must reset) and of each ``broken`` id in a fresh process on ``root``:
    one printed line per SpecError raised."""
    code = (
        "import gymnasium as gym, minibehavior_abil\n"
        f"gym.make({healthy!r}).reset(seed=0)\n"
        f"for env_id in {broken!r}:\n"
        "    try:\n"
        "        gym.make(env_id)\n"
        "    except minibehavior_abil.spec.errors.SpecError as exc:\n"
        "        print(type(exc).__name__, exc)\n"
    )
    result = run(root, code=code)
    assert result.returncode == 0, result.stderr
    return result.stdout.splitlines()


def test_gym_make_of_a_broken_task_raises_its_spec_error(root):
    edit(root / "tasks" / "making_tea.yaml", "\nmax_steps:", "\nmax_step:")
    broken = ("MiniBehavior/MakingTea-v1", "MiniBehavior/MakingTea-Gen-v1")
    lines = make_errors(root, "MiniBehavior/SortingBooks-v1", broken)
    assert len(lines) == 2 and all(line.startswith("SpecError ") and "max_step" in line for line in lines)


def test_gym_make_of_a_broken_babyai_task_raises_its_spec_error(root):
    # Registration reads only the declared ids, so a broken BabyAI file is registered like a Mini-BEHAVIOR one.
    edit(root / "tasks" / "babyai" / "goto.yaml", "mission: {verb: goto", "mission: {verb: fly")
    lines = make_errors(root, "AbilBabyAI/Pickup-v0", ("AbilBabyAI/GoTo-v0", "AbilBabyAI/GoTo-Gen-v0"))
    assert len(lines) == 2 and all(line.startswith("SpecError ") and "goto.yaml" in line for line in lines)
    assert all("mission.verb" in line for line in lines), lines


def test_validate_reports_every_broken_file_in_one_pass(root):
    edit(root / "tasks" / "making_tea.yaml", "\nmax_steps:", "\nmax_step:")
    edit(root / "tasks" / "sorting_books.yaml", "objects: {", "objects: {spaceship: 1, ")
    edit(root / "knowledge" / "_domain.yaml", "    pre: (handsfree)\n", "    pree: (handsfree)\n")
    result = run(root, "validate")
    assert result.returncode == 2
    errors = [line for line in result.stdout.splitlines() if ": " in line and not line.startswith("note")]
    assert len(errors) == 3, result.stdout
    assert "unknown category 'spaceship'" in result.stdout and "did you mean 'pre'?" in result.stdout


def test_a_task_error_is_printed_and_counted_once_however_its_file_is_named(root):
    """Named relatively (``tasks``) and reached again by absolute path (a suite or knowledge base loading the
    task, or the same file given twice), a task file's error is one line and one error."""
    edit(root / "tasks" / "making_tea.yaml", "\nmax_steps:", "\nmax_step:")
    result = run(root, "validate", "tasks", "knowledge", str(root / "tasks" / "making_tea.yaml"), cwd=root)
    assert result.returncode == 2
    assert result.stdout.count("max_step: unknown key") == 1, result.stdout
    assert result.stdout.rstrip().endswith(", 1 errors"), result.stdout


def test_a_domain_typo_is_reported_once(root):
    edit(root / "knowledge" / "_domain.yaml", "    pre: (handsfree)\n", "    pree: (handsfree)\n")
    result = run(root, "validate", str(root / "knowledge"))
    assert result.returncode == 2
    assert result.stdout.count("operators.pick.pree") == 1, result.stdout
    assert "valid choices: actions, add, del," in result.stdout  # the YAML key, not the field name del_


def test_a_catalog_typo_is_reported_once_and_list_survives(root):
    edit(root / "tasks" / "_objects.yaml", "    furniture: true\n", "    furnitur: true\n")
    result = run(root, "validate")
    assert result.returncode == 2
    assert result.stdout.count("furnitur:") == 1, result.stdout
    assert "did you mean 'furniture'?" in result.stdout
    listed = run(root, "list")
    assert listed.returncode == 0 and "furnitur" in listed.stderr


def test_validate_fails_a_suite_task_without_a_knowledge_base(root):
    (root / "knowledge" / "sorting_books.yaml").unlink()
    result = run(root, "validate")
    assert result.returncode == 2
    assert "minibehavior.yaml" in result.stdout
    assert "task 'sorting_books' has no knowledge base" in result.stdout


def test_a_task_without_a_knowledge_base_is_a_warning_unless_a_suite_needs_one(root):
    printer = (root / "tasks" / "installing_a_printer.yaml").read_text()
    (root / "tasks" / "printing_twice.yaml").write_text(
        printer.replace("key: installing_a_printer", "key: printing_twice")
    )
    alone = run(root, "validate", str(root / "tasks"), str(root / "knowledge"))
    assert alone.returncode == 0, alone.stdout
    warnings = [line for line in alone.stdout.splitlines() if line.startswith("warning: ")]
    assert (
        len(warnings) == 1
        and "printing_twice.yaml: task 'printing_twice' has no knowledge base" in warnings[0]
    )
    (root / "knowledge" / "sorting_books.yaml").unlink()  # listed by the minibehavior suites, which need one
    listed = run(root, "validate", str(root / "tasks" / "sorting_books.yaml"))
    assert listed.returncode == 2, listed.stdout
    assert "minibehavior.yaml" in listed.stdout and "suite 'minibehavior' needs one" in listed.stdout
    everything = run(root, "validate")
    assert everything.stdout.count("task 'sorting_books' has no knowledge base") == 2, (
        everything.stdout
    )  # 2 suites


def test_validate_fails_a_suite_task_whose_knowledge_base_does_not_fit(root):
    printer = (root / "knowledge" / "installing_a_printer.yaml").read_text()
    (root / "knowledge" / "sorting_books.yaml").write_text(
        printer.replace("task: installing_a_printer", "task: sorting_books")
    )
    result = run(root, "validate", str(root / "tasks" / "suites"))
    assert result.returncode == 2
    assert "task 'sorting_books': its knowledge base does not fit it" in result.stdout


def test_a_spec_error_under_any_command_is_one_line(root):
    edit(root / "tasks" / "making_tea.yaml", "\nmax_steps:", "\nmax_step:")
    result = run(root, "render", "making_tea", "--out", str(root / "x.png"))
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0 and "max_step" in result.stderr


# ----------------------------------------------------------------------------------------------- in-process
TASK = """\
key: demo
version: 0
description: a demo task
room: {size: 8, rows: 1, cols: 1}
max_steps: 30
objects: {table: 1, printer: 1, cabinet: 1}
init:
  - (onfloor printer_0)
goal: (and (ontop printer_0 table_0) (toggled_on printer_0))
"""


@pytest.mark.parametrize(
    ("text", "needles", "line"),
    [
        (TASK + "max_steps: 40\n", ["max_steps", "duplicate key 'max_steps' (first given at line 5)"], 10),
        (TASK.replace("room: {size: 8, rows: 1", "room: {size: 8, size: 9"), ["room.size", "duplicate"], 4),
        (
            TASK.replace("max_steps:", "max_step:"),
            ["max_step:", "did you mean the required key 'max_steps'?"],
            5,
        ),
        (TASK.replace("goal:", "gaol:"), ["gaol", "did you mean the required key 'goal'?"], 9),
        (TASK + "descripton: x\n", ["descripton", "did you mean 'description'?", "valid choices"], 10),
        (
            TASK.replace("(ontop printer_0 table_0)", "(inside printer_0 table_0)"),
            ["goal", "(inside printer_0 table_0): table cannot contain anything", "valid choices: cabinet"],
            9,
        ),
        (
            TASK.replace("(onfloor printer_0)", "(inside printer_0 table)"),
            ["init.0", "(inside printer_0 table): table cannot contain anything"],
            8,
        ),
        (
            TASK.replace("(ontop printer_0 table_0)", "(forall (?t - table) (inside printer_0 ?t))"),
            ["goal", "table cannot contain anything"],
            9,
        ),
        (
            TASK.replace("(ontop printer_0 table_0)", "(ontop cabinet_0 table_0)"),
            ["goal", "cabinet is furniture; only items are ontop something"],
            9,
        ),
        (
            TASK.replace("  - (onfloor printer_0)\n", "  - (onfloor printer_0)\n  - (soaked table_0)\n"),
            [
                "init.1",
                "(soaked table_0): category 'table' has no ability 'soaked'",
                "valid choices: dusty, stained",
            ],
            9,
        ),
        (
            TASK.replace("(toggled_on printer_0)", "(not (open printer_0))"),
            ["goal", "category 'printer' has no ability 'open'", "valid choices: dusty, toggled_on"],
            9,
        ),
        (
            TASK.replace("(toggled_on printer_0)", "(forall (?t - table cabinet) (open ?t))"),
            ["goal", "(open ?t): category 'table' has no ability 'open'"],
            9,
        ),
    ],
    ids=[
        "duplicate top key",
        "duplicate nested key",
        "misspelt required key",
        "misspelt goal",
        "misspelt optional key",
        "inside a table",
        "inside a category",
        "inside a quantified table",
        "furniture on top",
        "ability in init",
        "ability in goal",
        "ability of a quantified category",
    ],
)
def test_file_problems_are_named(tmp_path, text, needles, line):
    with pytest.raises(SpecError) as info:
        parse_task_file(tmp_path / "demo.yaml", text=text)
    message = info.value.format()
    for needle in needles:
        assert needle in message, f"{needle!r} not in {message!r}"
    assert info.value.line == line, message


def test_goal_inside_a_container_is_accepted(tmp_path):
    text = TASK.replace("(ontop printer_0 table_0)", "(inside printer_0 cabinet_0)")
    assert parse_task_file(tmp_path / "demo.yaml", text=text)[0].goal_text.startswith("(and (inside")
