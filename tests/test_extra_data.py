"""``ABIL_BENCH_EXTRA`` adds folders of tasks and knowledge to the shipped ones (``minibehavior_abil.resources``).

Run in subprocesses: importing the package registers every task, so the variable must be set before import.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import minibehavior_abil
from minibehavior_abil.resources import knowledge_file, task_file
from minibehavior_abil.spec.task import all_specs, task_keys

PACKAGE_PARENT = Path(minibehavior_abil.__file__).resolve().parents[1]
NEW = "printing_elsewhere"


def run(extra: Path, *args: str, code: str | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "ABIL_BENCH_EXTRA": str(extra), "PYTHONPATH": str(PACKAGE_PARENT)}
    env.pop("ABIL_BENCH_ROOT", None)
    command = [sys.executable, "-c", code] if code else [sys.executable, "-m", "minibehavior_abil", *args]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in result.stdout + result.stderr, result.stdout + result.stderr
    return result


@pytest.fixture
def extra(tmp_path: Path) -> Path:
    """A folder with one task of its own and its knowledge base (a renamed printer task)."""
    folder = tmp_path / "mine"
    (folder / "tasks").mkdir(parents=True)
    (folder / "knowledge").mkdir()
    task = task_file("installing_a_printer").read_text().replace("key: installing_a_printer", f"key: {NEW}")
    (folder / "tasks" / f"{NEW}.yaml").write_text(task)
    kb = knowledge_file("installing_a_printer").read_text()
    (folder / "knowledge" / f"{NEW}.yaml").write_text(kb.replace("installing_a_printer", NEW))
    return folder


def test_an_extra_folder_registers_its_task_beside_every_shipped_one(extra):
    listed = run(extra, "list", "--json")
    assert listed.returncode == 0, listed.stderr
    rows = json.loads(listed.stdout)
    assert {row["task"] for row in rows} == {*task_keys(), NEW}
    assert len(rows) == len(all_specs()) + 2  # the new task's base and gen
    code = (
        "import gymnasium as gym, minibehavior_abil\n"
        "from minibehavior_abil.resources import task_file, knowledge_file\n"
        f"print(task_file('{NEW}'), knowledge_file('{NEW}'))\n"
        "env = gym.make('MiniBehavior/PrintingElsewhere-v0'); env.reset(seed=0)\n"
        "gym.make('MiniBehavior/SortingBooks-v1').reset(seed=0)\n"
    )
    made = run(extra, code=code)
    assert made.returncode == 0, made.stderr
    assert made.stdout.split() == [
        str(extra / "tasks" / f"{NEW}.yaml"),
        str(extra / "knowledge" / f"{NEW}.yaml"),
    ]
    checked = run(extra, "validate", str(extra / "tasks"), str(extra / "knowledge"))
    assert checked.returncode == 0, checked.stdout
    assert "warning" not in checked.stdout  # its knowledge base was found in the extra folder
    measured = run(extra, "horizon", NEW, "--seeds", "2", "--variant", "base")
    assert measured.returncode == 0 and "| base | 2/2 |" in measured.stdout, measured.stdout + measured.stderr


def test_a_key_defined_twice_is_an_error_naming_both_files(extra):
    shipped = task_file("sorting_books")
    (extra / "tasks" / "sorting_books.yaml").write_text(shipped.read_text())
    checked = run(extra, "validate", str(extra / "tasks"))
    assert checked.returncode == 2
    line = next(line for line in checked.stdout.splitlines() if "defined twice" in line)
    assert str(shipped) in line and str(extra / "tasks" / "sorting_books.yaml") in line
    listed = run(extra, "list")
    assert listed.returncode == 0 and "defined twice" in listed.stderr
    refused = run(extra, "horizon", "sorting_books", "--seeds", "1")
    assert refused.returncode == 2 and "defined twice" in refused.stderr


def test_validate_checks_the_extra_folders_by_default(extra, monkeypatch):
    from minibehavior_abil.spec.checks import default_paths

    monkeypatch.setenv("ABIL_BENCH_EXTRA", f"{extra}{os.pathsep}{extra.parent / 'absent'}")
    paths = default_paths()
    assert extra / "tasks" / f"{NEW}.yaml" in paths and extra / "knowledge" / f"{NEW}.yaml" in paths
    assert task_file("sorting_books") in paths and not any("absent" in str(p) for p in paths)


def test_ray_nodes_get_the_extra_folders_with_the_shipped_package(extra, monkeypatch):
    """The package shipped to Ray nodes carries the extra folders, and the nodes' environment names them."""
    from minibehavior_abil.runner.cluster import runtime_env, shipped_package

    monkeypatch.setenv("ABIL_BENCH_EXTRA", str(extra))
    code = "from minibehavior_abil.resources import task_file; print(task_file('" + NEW + "'))"
    with shipped_package() as stage:
        env_vars = runtime_env(stage)["env_vars"]
        node_env = {**os.environ, **env_vars, "PYTHONPATH": str(stage)}  # a worker runs in its working_dir
        node = subprocess.run(
            [sys.executable, "-c", code], cwd=stage, env=node_env, capture_output=True, text=True, timeout=120
        )
        assert node.returncode == 0, node.stderr
        found = Path(stage) / node.stdout.strip()
        assert found.is_file() and found.is_relative_to(stage), node.stdout
        assert found.read_text() == (extra / "tasks" / f"{NEW}.yaml").read_text()
