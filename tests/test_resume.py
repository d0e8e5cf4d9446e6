"""Resumption: a run killed by a real signal resumes without recomputing finished jobs or losing/duplicating rows;
a corrupted cache file is detected and recomputed, never silently used.

Each test drives ``python -m minibehavior_abil run`` in a subprocess (its own session, so the signal reaches
the whole process group like a Ctrl-C in a terminal, or the parent alone like ``kill PID``).
"""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from signals import default_sigint

from minibehavior_abil.cli.common import parse_set_options
from minibehavior_abil.reporting.rows import KEY_COLUMNS, read_rows
from minibehavior_abil.runner.cache import read_record, verified_file
from minibehavior_abil.runner.jobs import Job
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs

REPO = Path(__file__).resolve().parents[1]
TINY = ("bc.max_epochs=1", "abil-bc.max_epochs=1", "abil-bc.perception_max_epochs=1", "abil-bc.rounds=1")
ROWS = 12  # smoke preset, bc + abil-bc: 6 jobs, 12 (split, task, eval variant, method, seed) rows


def command(out: Path, cache: Path, *extra: str, jobs: int = 1) -> list[str]:
    sets = [arg for item in TINY for arg in ("--set", item)]
    run_smoke = [
        sys.executable,
        "-m",
        "minibehavior_abil",
        "run",
        "--preset",
        "smoke",
        "--methods",
        "bc,abil-bc",
    ]
    return [*run_smoke, "--jobs", str(jobs), *sets, "--out", str(out), "--cache", str(cache), *extra]


def run(cmd: list[str]) -> subprocess.CompletedProcess:
    result = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Traceback" not in result.stderr, result.stderr[-3000:]
    return result


def csv_keys(path: Path) -> list[tuple[str, ...]]:
    """The key of every data line of the CSV as written (duplicates kept)."""
    with path.open(newline="", encoding="utf-8") as handle:
        return [tuple(record[name] for name in KEY_COLUMNS) for record in csv.DictReader(handle)]


def valid_artefacts(cache: Path) -> dict[Path, tuple[int, bytes]]:
    """Sealed checkpoints (with their seal) and checksummed results -> (mtime_ns, bytes)."""
    files = [p for p in (cache / "checkpoints").glob("*.pt") if verified_file(p)]
    files += [p.with_name(p.name + ".sha256.json") for p in files]
    files += [p for p in (cache / "results").glob("*.json") if read_record(p) is not None]
    return {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in files}


def children(pid: int) -> set[int]:
    """Pids of every descendant of ``pid`` (from /proc)."""
    parents = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents[int(stat.parent.name)] = int(fields[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def interrupt_after_first_row(out: Path, cache: Path, sig: signal.Signals, target: str) -> set[int]:
    """Start the run, send ``sig`` to its process group or its parent once a row is written, and wait for it to
    stop with the resume hint; returns the pids of its workers."""
    csv_path = out / "minibehavior-smoke.csv"
    process = subprocess.Popen(
        command(out, cache),
        cwd=REPO,
        start_new_session=True,
        preexec_fn=default_sigint,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 180
    try:
        while not (csv_path.exists() and len(csv_path.read_text().splitlines()) > 1):
            assert process.poll() is None, process.stderr.read()
            assert time.monotonic() < deadline, "no row within 180 s"
            time.sleep(0.05)
        workers = children(process.pid)
        assert workers, "the run has no worker processes"
        if target == "group":
            os.killpg(process.pid, sig)
        else:
            os.kill(process.pid, sig)
        _, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    rows = len(csv_path.read_text().splitlines()) - 1
    assert process.returncode != 0, f"the run ended normally after the signal ({rows} of {ROWS} rows)"
    assert "Traceback" not in stderr and "rerun the same command to resume" in stderr, stderr
    return workers


def assert_all_exit(workers: set[int]) -> None:
    """The interrupted run's workers are gone within 10 s."""
    deadline = time.monotonic() + 10
    while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [pid for pid in workers if alive(pid)], "the interrupted run left processes behind"


@pytest.mark.skipif(not Path("/proc").is_dir() or os.name != "posix", reason="needs POSIX signals and /proc")
@pytest.mark.parametrize(
    "sig, target", [(signal.SIGINT, "group"), (signal.SIGTERM, "parent")], ids=["ctrl-c", "kill"]
)
def test_killed_run_resumes_without_recomputing_or_losing_rows(tmp_path, sig, target):
    out, cache = tmp_path / "lb", tmp_path / "cache"
    csv_path = out / "minibehavior-smoke.csv"
    assert_all_exit(interrupt_after_first_row(out, cache, sig, target))
    rows_before = {row.key: row for row in read_rows(csv_path)}
    assert 0 < len(rows_before) < ROWS, "the kill came too late to test resumption"
    kept = valid_artefacts(cache)
    trained_before = sum(p.suffix == ".pt" for p in kept)

    run(command(out, cache))

    keys = csv_keys(csv_path)
    assert len(keys) == len(set(keys)) == ROWS  # no row lost, none duplicated
    rows_after = {row.key: row for row in read_rows(csv_path)}
    for key, row in rows_before.items():
        assert rows_after[key] == row  # the finished jobs' rows, byte for byte (same date and commit)
    for path, (mtime, data) in kept.items():  # nothing finished was recomputed
        assert path.stat().st_mtime_ns == mtime and path.read_bytes() == data, path
    checkpoints = [p for p in (cache / "checkpoints").glob("*.pt") if verified_file(p)]
    assert len(checkpoints) == 6
    trained_now = [p for p in checkpoints if p not in kept]
    assert len(trained_now) == 6 - trained_before  # exactly the jobs that had not finished were trained


def printer_basic_jobs() -> dict[str, Job]:
    """The two jobs of the corrupted-cache run (bc and abil-bc, installing_a_printer, basic split), by method."""
    options = RunOptions(
        preset="smoke",
        tasks=("installing_a_printer",),
        methods=("bc", "abil-bc"),
        splits=("basic",),
        overrides=parse_set_options(list(TINY)),
    )
    return {job.method: job for job in plan_jobs(options)}


def test_corrupted_cache_files_are_detected_and_recomputed(tmp_path):
    out, cache = tmp_path / "lb", tmp_path / "cache"
    selection = ("--tasks", "installing_a_printer", "--splits", "basic")  # 2 jobs: bc, abil-bc
    cmd = command(out, cache, *selection, jobs=2)
    run(cmd)
    jobs = printer_basic_jobs()
    checkpoint = {m: cache / "checkpoints" / f"{job.train_key()}.pt" for m, job in jobs.items()}
    result = {m: cache / "results" / f"{job.eval_key(job.targets[0])}.json" for m, job in jobs.items()}
    assert all(p.is_file() for p in [*checkpoint.values(), *result.values()])
    rows = {row.method: row for row in read_rows(out / "minibehavior-smoke.csv")}
    good_result = result["bc"].read_bytes()

    # bc: a truncated checkpoint and a result whose number was edited (checksum no longer matches)
    data = checkpoint["bc"].read_bytes()
    checkpoint["bc"].write_bytes(data[: len(data) // 2])
    body = json.loads(good_result)
    body["payload"]["success_rate"] = 0.77
    result["bc"].write_text(json.dumps(body))
    # abil-bc: a result file cut off mid-JSON
    result["abil-bc"].write_bytes(result["abil-bc"].read_bytes()[:40])
    untouched = checkpoint["abil-bc"], checkpoint["abil-bc"].stat().st_mtime_ns
    time.sleep(0.01)

    run(cmd)

    assert verified_file(checkpoint["bc"]) and checkpoint["bc"].stat().st_size == len(data)  # retrained
    assert read_record(result["bc"]) is not None and read_record(result["abil-bc"]) is not None  # rewritten
    assert result["bc"].read_bytes() != json.dumps(body).encode()
    assert untouched[0].stat().st_mtime_ns == untouched[1]  # the intact checkpoint was reused
    after = {row.method: row for row in read_rows(out / "minibehavior-smoke.csv")}
    assert set(after) == {"bc", "abil-bc"} and len(csv_keys(out / "minibehavior-smoke.csv")) == 2
    assert after["bc"].success_rate != 0.77
    for method in ("bc", "abil-bc"):  # a job is a pure function of its config: the same numbers again
        for name in ("success_rate", "goal_fraction", "mean_steps"):
            assert getattr(after[method], name) == getattr(rows[method], name), (method, name)
