"""Runs that can be trusted (issue 9): budgets never mix, a failing job is isolated, cache keys cover exactly
what a job reads, tasks outside the suite can be run, and the run says what it is about to do.

Commands run in subprocesses (``python -m minibehavior_abil``) with the smallest budgets that still exercise
the path under test; copies of ``tasks/`` and ``knowledge/`` (``ABIL_BENCH_ROOT``) stand in for a user's edits.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import add_lamp_task

import minibehavior_abil
from minibehavior_abil.cli.run import leaderboard_files
from minibehavior_abil.reporting.rows import read_rows
from minibehavior_abil.runner.failures import read_failures

REPO = Path(minibehavior_abil.__file__).resolve().parents[1]
TINY = ("--set", "bc.max_epochs=1")
SMOKE = ("run", "--preset", "smoke")
SMOKE_BC = (*SMOKE, "--methods", "bc", *TINY)
"""A smoke run of bc trained for one epoch: the cheapest run that writes rows."""
FAILING = "failing_method:FailingLearner"


def abil_bench(*args: str | Path, root: Path | None = None, code: str | None = None, timeout: int = 600):
    """Run the command line (or ``python -c code``); never a traceback."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(REPO / "tests" / "methods")])}
    if root is not None:
        env["ABIL_BENCH_ROOT"] = str(root)
    command = (
        [sys.executable, "-c", code] if code else [sys.executable, "-m", "minibehavior_abil", *map(str, args)]
    )
    result = subprocess.run(command, cwd=REPO, env=env, capture_output=True, text=True, timeout=timeout)
    assert "Traceback" not in result.stdout + result.stderr, result.stderr[-3000:]
    return result


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


# ----------------------------------------------------------------------------------------------- 9.2 budgets
def test_a_smoke_run_into_the_committed_leaderboard_changes_no_committed_number(tmp_path):
    out = tmp_path / "leaderboard"
    shutil.copytree(REPO / "leaderboard", out)
    before = _files(out)
    where = ("--out", out, "--cache", tmp_path / "cache")
    result = abil_bench(
        *SMOKE_BC, "--tasks", "installing_a_printer", "--splits", "basic", "--jobs", "1", *where
    )
    assert result.returncode == 0, result.stderr[-3000:]
    after = _files(out)
    assert {name: after[name] for name in before} == before  # every committed file byte for byte
    (row,) = read_rows(out / "minibehavior-smoke.csv")
    assert (row.preset, row.method, row.demos) == ("smoke", "bc", 4)
    assert row.learner_config_hash and row.code_hash and row.config_hash != row.code_hash


def test_the_committed_rows_are_labelled_with_their_preset():
    # the records the runner writes beside a leaderboard are not rows
    paths = leaderboard_files(REPO / "leaderboard", "minibehavior")
    assert paths
    for path in paths:
        rows = read_rows(path)
        expected = "paper" if path.stem == "minibehavior" else path.stem.removeprefix("minibehavior-")
        assert rows and {row.preset for row in rows} == {expected}, path


# ----------------------------------------------------------------------------------------------- 9.3 failures
def test_a_method_that_raises_on_one_task_is_recorded_and_the_run_goes_on(tmp_path):
    out, cache = tmp_path / "lb", tmp_path / "cache"
    args = ("run", "--preset", "smoke", "--methods", FAILING, "--jobs", "2", "--out", out, "--cache", cache)
    result = abil_bench(*args)
    assert result.returncode == 1, result.stderr[-3000:]
    rows = read_rows(out / "minibehavior-smoke.csv")
    assert {row.task for row in rows} == {"installing_a_printer"}  # the healthy task's jobs finished
    failures = read_failures(out / "minibehavior-smoke-failures.csv")
    assert {(f["task"], f["train_variant"]) for f in failures} == {
        ("opening_packages", "base"),
        ("opening_packages", "n1"),
    }
    for failure in failures:  # the SpecError crossed the process boundary with its whole message
        assert (
            failure["error"].startswith("SpecError: ")
            and "opening_packages.yaml:7: objects: deliberate" in failure["error"]
        )
        assert "(valid choices: a)" in failure["error"]
    assert "2 of 3 jobs failed" in result.stderr and result.stderr.count("deliberate failure") == 2
    fixed = abil_bench(*args, "--set", f"{FAILING}.fail_on=none")
    assert fixed.returncode == 0, fixed.stderr[-3000:]
    assert not (out / "minibehavior-smoke-failures.csv").exists()


# ----------------------------------------------------------------------------------------------- 9.4 cache keys
KEYS = """
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs
for job in plan_jobs(RunOptions(preset="smoke")):
    print(job.label, job.train_key(), *(job.eval_key(t) for t in job.targets))
"""


def test_a_new_task_and_category_leave_every_other_jobs_cache_key_unchanged(data_copy):
    before = abil_bench(root=data_copy, code=KEYS)
    assert before.returncode == 0 and len(before.stdout.splitlines()) == 12, before.stderr
    add_lamp_task(data_copy)
    assert abil_bench(root=data_copy, code=KEYS).stdout == before.stdout
    edit = data_copy / "knowledge" / "opening_packages.yaml"
    edit.write_text(edit.read_text() + "\n# an edit of this task's knowledge base\n")
    changed = abil_bench(root=data_copy, code=KEYS).stdout.splitlines()
    for old, new in zip(before.stdout.splitlines(), changed, strict=True):
        assert (old == new) == ("opening_packages" not in old), old  # only that task's jobs re-run


# ----------------------------------------------------------------------------------------------- 9.6 other tasks
def _add_task_outside_the_suite(root: Path, with_knowledge: bool) -> None:
    text = (
        (root / "tasks" / "sorting_books.yaml")
        .read_text()
        .replace("key: sorting_books", "key: shelving_books")
    )
    (root / "tasks" / "shelving_books.yaml").write_text(
        text.replace("name: SortingBooks", "name: ShelvingBooks")
    )
    if with_knowledge:
        kb = (root / "knowledge" / "sorting_books.yaml").read_text()
        (root / "knowledge" / "shelving_books.yaml").write_text(
            kb.replace("task: sorting_books", "task: shelving_books")
        )


def test_a_registered_task_outside_the_suite_can_be_run(data_copy, tmp_path):
    _add_task_outside_the_suite(data_copy, with_knowledge=True)
    where = ("--out", tmp_path / "lb", "--cache", tmp_path / "c")
    chosen = ("--tasks", "shelving_books", "--splits", "basic,gen", "--jobs", "1")
    result = abil_bench(*SMOKE_BC, *chosen, *where, root=data_copy)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "note: shelving_books is not part of suite minibehavior" in result.stderr
    rows = read_rows(tmp_path / "lb" / "minibehavior-smoke.csv")
    assert {(row.split, row.eval_variant) for row in rows} == {("basic", "base"), ("gen", "gen")}


def test_a_task_without_knowledge_says_how_to_add_it(data_copy, tmp_path):
    _add_task_outside_the_suite(data_copy, with_knowledge=False)
    where = ("--out", tmp_path / "lb", "--cache", tmp_path / "c")
    result = abil_bench(*SMOKE, "--tasks", "shelving_books", *where, root=data_copy)
    assert result.returncode == 2
    line = result.stderr.strip()
    assert "\n" not in line and "task 'shelving_books' has no knowledge base: write" in line
    assert "knowledge/shelving_books.yaml" in line and "list it under tasks:" in line


# ----------------------------------------------------------------------------------------------- 9.7 newcomer
def test_the_run_announces_its_size_and_time_then_its_cache_hits(tmp_path):
    where = ("--out", tmp_path / "lb", "--cache", tmp_path / "c")
    args = (*SMOKE_BC, "--tasks", "installing_a_printer", "--splits", "basic", "--jobs", "1", *where)
    first = abil_bench(*args)
    assert first.returncode == 0, first.stderr[-3000:]
    assert "1 jobs (minibehavior, preset smoke)" in first.stderr and "on 1 worker(s)" in first.stderr
    marker_dir = tmp_path / "c" / "running"
    assert marker_dir.is_dir() and not any(marker_dir.iterdir())  # no job left marked as running
    again = abil_bench(*args)
    assert "1 found in the cache; nothing to run" in again.stderr
    (marker_dir / next(iter(_job_markers(tmp_path / "c", args)))).write_text("interrupted")
    resumed = abil_bench(*args)
    assert "1 job(s) were running when the last run was interrupted; they restart" in resumed.stderr


def _job_markers(cache: Path, args: tuple) -> list[str]:
    code = (
        "from minibehavior_abil.runner.options import RunOptions\n"
        "from minibehavior_abil.runner.plan import plan_jobs\n"
        "from minibehavior_abil.runner.jobs import running_marker\n"
        "opts = RunOptions(preset='smoke', methods=('bc',), tasks=('installing_a_printer',), splits=('basic',),"
        " overrides=(('bc', 'max_epochs', 1),))\n"
        f"print(*(running_marker(j, {str(cache)!r}).name for j in plan_jobs(opts)))\n"
    )
    return abil_bench(code=code).stdout.split()


def test_demos_and_render_demo_share_one_cache_root(tmp_path):
    env_free = {k: v for k, v in os.environ.items() if k != "ABIL_BENCH_CACHE"}
    pythonpath = os.pathsep.join([str(REPO)])
    env = {**env_free, "PYTHONPATH": pythonpath}
    common = {"cwd": tmp_path, "capture_output": True, "text": True, "timeout": 300, "env": env}
    made = subprocess.run(
        [sys.executable, "-m", "minibehavior_abil", "demos", "installing_a_printer", "-n", "2"], **common
    )
    assert made.returncode == 0, made.stderr
    dataset = "minibehavior/installing_a_printer-base-n2-s0-v0"
    replay = [sys.executable, "-m", "minibehavior_abil", "render", "--demo", dataset, "--out", "replay.gif"]
    shown = subprocess.run(replay, **common)
    assert shown.returncode == 0, shown.stderr
    assert (tmp_path / "replay.gif").stat().st_size > 0 and (tmp_path / ".abil-cache" / "datasets").is_dir()
    code = (
        "import minari\n"
        "from minibehavior_abil.data.demos import load_minari_dataset\n"
        "did = 'minibehavior/installing_a_printer-base-n2-s0-v0'\n"
        "print(load_minari_dataset(did).total_episodes, minari.load_dataset(did).total_episodes)\n"
    )
    env = {**common["env"], "MINARI_DATASETS_PATH": str(tmp_path / ".abil-cache" / "datasets")}
    loaded = subprocess.run([sys.executable, "-c", code], **{**common, "env": env})
    assert loaded.returncode == 0 and loaded.stdout.split() == ["2", "2"], loaded.stderr
