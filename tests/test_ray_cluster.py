"""``--executor ray`` on a real multi-node Ray cluster (``ray.cluster_utils.Cluster`` on this machine).

Each node is a separate set of processes with its own temporary directory and no ``PYTHONPATH``, so the jobs
run the package the driver ships. The run is the smoke preset cut to two cheap jobs (bc on
installing_a_printer, seeds 0 and 1, 2 epochs), so that both nodes of a head + worker cluster
are busy at once; its rows are compared with a run of the local process pool.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import pytest
from ray_local_cluster import local_cluster
from signals import default_sigint
from typer.testing import CliRunner

from minibehavior_abil import cli
from minibehavior_abil.reporting.rows import read_rows
from minibehavior_abil.runner.cache import verified_file
from minibehavior_abil.runner.cluster import ray_session, run_on_ray
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs

ray = pytest.importorskip("ray")

RUN = (
    "--preset",
    "smoke",
    "--tasks",
    "installing_a_printer",
    "--methods",
    "bc",
    "--seeds",
    "0,1",
    "--set",
    "bc.max_epochs=2",
    "--jobs",
    "2",
)
METRICS = ("config_hash", "episodes", "success_rate", "goal_fraction", "mean_steps", "grounding_accuracy")


def invoke(out: Path, cache: Path, *extra: str, env: dict[str, str] | None = None, code: int = 0):
    """The real ``abil-bench run`` in-process; ``code`` is the expected exit code."""
    if not cli.app.registered_commands:
        cli._register_commands()
    args = ["run", *RUN, "--out", str(out), "--cache", str(cache), *extra]
    result = CliRunner().invoke(cli.app, args, env=env)
    assert "Traceback" not in result.output, result.output
    assert result.exit_code == code, result.output
    return result


def rows_by_key(out: Path) -> dict:
    return {row.key: row for row in read_rows(out / "minibehavior-smoke.csv")}


def assert_same_rows(out: Path, reference: Path) -> None:
    """The same keys, config hashes and numbers as the reference run (a job is a pure function of its config)."""
    mine, theirs = rows_by_key(out), rows_by_key(reference)
    assert set(mine) == set(theirs) and len(mine) == 4
    for key, row in mine.items():
        for name in METRICS:
            a, b = getattr(row, name), getattr(theirs[key], name)
            assert a == b or (math.isnan(a) and math.isnan(b)), (key, name, a, b)


def snapshot(cache: Path) -> dict[str, tuple[int, int]]:
    return {
        str(p.relative_to(cache)): (p.stat().st_mtime_ns, p.stat().st_size)
        for p in cache.rglob("*")
        if p.is_file()
    }


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """The same run on the local process pool: its leaderboard directory."""
    root = tmp_path_factory.mktemp("reference")
    invoke(root / "lb", root / "cache")
    return root / "lb"


@pytest.fixture(scope="module")
def cluster():
    """A head and one worker node, one CPU each."""
    with local_cluster() as handle:
        yield handle


@pytest.fixture(scope="module")
def cluster_run(cluster, tmp_path_factory) -> tuple[Path, Path]:
    """The run on the cluster, joined through ``RAY_ADDRESS``: (leaderboard dir, driver cache)."""
    root = tmp_path_factory.mktemp("cluster-run")
    invoke(root / "lb", root / "cache", "--executor", "ray", env={"RAY_ADDRESS": cluster.address})
    return root / "lb", root / "cache"


def test_nodes_run_the_package_and_tasks_the_driver_ships(cluster):
    @ray.remote(num_cpus=1)
    def where() -> tuple[str, str, str, dict]:
        import minibehavior_abil
        from minibehavior_abil.resources import data_root
        from minibehavior_abil.runner.keys import code_hash, job_inputs

        return minibehavior_abil.__file__, str(data_root()), code_hash(), job_inputs("installing_a_printer")

    from minibehavior_abil.runner.keys import code_hash, job_inputs

    with ray_session(cluster.address, 1) as options:
        found = ray.get([where.options(**options).remote() for _ in range(4)])
    checkout = str(Path(__file__).resolve().parents[1])
    for package, data, code, inputs in found:
        assert not package.startswith(checkout) and "working_dir_files" in package, package
        assert data.startswith(str(cluster.root)) and data.endswith("_data"), data
        # the same cache keys as the driver's: the same code and the same task, knowledge and catalog inputs
        assert (code, inputs) == (code_hash(), job_inputs("installing_a_printer"))


def test_smoke_run_on_a_two_node_cluster_matches_a_local_run(cluster, cluster_run, reference):
    out, cache = cluster_run
    assert_same_rows(out, reference)
    assert "minibehavior-smoke-success_by_task.png" in (out / "minibehavior-smoke.md").read_text(
        encoding="utf-8"
    )
    checkpoints = sorted((cache / "checkpoints").glob("*.pt"))
    assert len(checkpoints) == 2 and all(verified_file(path) for path in checkpoints)
    assert len(list((cache / "results").glob("*.json"))) == 4
    assert not (cache / "datasets").exists()  # demonstrations stay on the node that needed them
    assert not cluster.busy_nodes()  # every job removed its scratch cache


def test_a_job_that_raises_is_recorded_once_and_the_others_finish(cluster, tmp_path):
    good, bad = plan_jobs(
        RunOptions(
            preset="smoke",
            tasks=("installing_a_printer",),
            methods=("bc",),
            seeds=(0, 1),
            overrides=(("bc", "max_epochs", 2),),
        )
    )
    bad = dataclasses.replace(bad, overrides=(("no_such_field", 1),))  # passes planning, fails in the job
    rows, failures = [], []
    run_on_ray(
        [good, bad],
        tmp_path,
        2,
        lambda job, r: rows.append((job, r)),
        lambda job, error, details: failures.append((job, error, details)),
        address=cluster.address,
    )
    assert [job for job, _ in rows] == [good] and len(rows[0][1]) == 2
    assert len(failures) == 1 and failures[0][0] == bad
    assert isinstance(failures[0][1], ValueError) and "no_such_field" in str(failures[0][1])
    assert "make_config" in failures[0][2]  # the traceback from the node, where the job raised


def test_a_lost_node_is_retried_and_the_rows_match_a_local_run(cluster, reference, tmp_path):
    cluster.add_worker("worker2")
    removed = []

    def remove_worker_when_busy() -> None:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not removed:
            for name in cluster.busy_nodes():
                if name != "head":
                    cluster.remove_worker(name)  # mid-job: its scratch cache is there
                    removed.append(name)
                    return
            time.sleep(0.05)

    watcher = threading.Thread(target=remove_worker_when_busy, daemon=True)
    watcher.start()
    invoke(tmp_path / "lb", tmp_path / "cache", "--executor", "ray", env={"RAY_ADDRESS": cluster.address})
    watcher.join(timeout=5)
    assert removed, "no job ran on a worker node"
    assert_same_rows(tmp_path / "lb", reference)


def test_interrupting_the_driver_cancels_the_clusters_jobs(cluster, tmp_path):
    env = {**os.environ, "RAY_ADDRESS": cluster.address}
    args = [
        "run",
        *RUN,
        "--set",
        "bc.max_epochs=100000",
        "--set",
        "bc.patience=100000",
        "--executor",
        "ray",
        "--out",
        str(tmp_path / "lb"),
        "--cache",
        str(tmp_path / "cache"),
    ]
    driver = subprocess.Popen(
        [sys.executable, "-m", "minibehavior_abil", *args],
        env=env,
        preexec_fn=default_sigint,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        deadline = time.monotonic() + 300  # a loaded machine starts Ray workers slowly
        while not cluster.busy_nodes():
            if driver.poll() is not None or time.monotonic() > deadline:
                driver.kill()  # before reading its output: this driver's jobs never end by themselves
                pytest.fail(f"no job started on the cluster:\n{driver.communicate(timeout=60)[0]}")
            time.sleep(0.1)
        time.sleep(1.0)
        driver.send_signal(signal.SIGINT)
        output, _ = driver.communicate(timeout=180)  # Ray's shutdown is slow on an oversubscribed machine
    finally:
        driver.kill()
    assert driver.returncode == 130, output
    assert "Traceback" not in output and "interrupted" in output
    deadline = time.monotonic() + 30
    while cluster.busy_workers() and time.monotonic() < deadline:
        time.sleep(0.5)
    assert cluster.busy_workers() == []
    assert not cluster.busy_nodes()  # cancelled politely: the jobs removed their scratch caches


def test_busy_workers_are_this_clusters_only(cluster):
    """A job of another cluster on this machine (another test's under ``pytest -n 2``, another user's) is
    not counted: here a process titled as Ray titles a worker running a job, outside the cluster."""

    @ray.remote(num_cpus=1)
    def remote_job(seconds: float) -> None:  # named like the executor's task, so its worker is titled alike
        time.sleep(seconds)

    decoy = subprocess.Popen(["bash", "-c", "exec -a ray::remote_job sleep 120"])
    try:
        titles = subprocess.run(["ps", "-eo", "args"], capture_output=True, text=True, check=True).stdout
        assert any(line.startswith("ray::remote_job") for line in titles.splitlines())  # the machine's view
        assert cluster.busy_workers() == []
        with ray_session(cluster.address, 1) as options:
            ref = remote_job.options(**options).remote(60.0)
            deadline = time.monotonic() + 120
            while not cluster.busy_workers() and time.monotonic() < deadline:
                time.sleep(0.2)
            assert len(cluster.busy_workers()) == 1  # its own job, and not the decoy
            ray.cancel(ref, force=True)
        assert decoy.pid not in cluster.process_titles()
    finally:
        decoy.kill()
        decoy.wait()


def test_the_ray_extras_install_the_ray_client():
    """``ray://`` addresses need ``ray[client]`` (grpcio), which plain ``ray`` does not install."""
    extras = tomllib.loads(Path(__file__).resolve().parents[1].joinpath("pyproject.toml").read_text())
    for name in ("ray", "dev"):
        ray_requirements = [
            r for r in extras["project"]["optional-dependencies"][name] if r.startswith("ray")
        ]
        assert len(ray_requirements) == 1 and ray_requirements[0].startswith("ray[client]"), (
            name,
            ray_requirements,
        )
    assert importlib.util.find_spec("grpc") is not None  # the installed extra (CI installs .[dev])


@pytest.mark.slow
def test_a_ray_client_address_runs_the_jobs(tmp_path):
    """``ray://`` (Ray Client, the ``[ray]`` extra's ``ray[client]``): the jobs run on the cluster. Slow (about
    two minutes here, with the cluster's start): Ray Client starts a server process per connection."""
    if not cli.app.registered_commands:
        cli._register_commands()
    with socket.socket() as probe:  # a free port for the head's client server
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    args = [
        "run",
        "--preset",
        "smoke",
        "--tasks",
        "installing_a_printer",
        "--methods",
        "expert",
        "--seeds",
        "0",
    ]
    out, cache = tmp_path / "lb", tmp_path / "cache"
    with local_cluster(workers=0, client_port=port) as head_only:
        extra = ["--executor", "ray", "--ray-address", head_only.client_address]
        where = ["--out", str(out), "--cache", str(cache)]
        result = CliRunner().invoke(cli.app, [*args, *extra, *where], env={"RAY_ADDRESS": ""})
    assert result.exit_code == 0 and "Traceback" not in result.output, result.output
    assert len(read_rows(out / "minibehavior-smoke.csv")) == 2
    assert len(list((cache / "results").glob("*.json"))) == 2  # brought home from the node


@pytest.mark.parametrize(
    "address",
    ["127.0.0.1:1", "no-port", "ray://127.0.0.1:1", "127.0.0.1:99999"],
)
def test_a_wrong_address_is_a_one_line_error(address, tmp_path):
    for extra, env in ((("--ray-address", address), None), ((), {"RAY_ADDRESS": address})):
        result = invoke(tmp_path / "lb", tmp_path / "cache", "--executor", "ray", *extra, env=env, code=2)
        error = [line for line in result.output.splitlines() if line.startswith("error:")]
        assert len(error) == 1 and address in error[0], result.output
        assert ("--ray-address" if extra else "RAY_ADDRESS") in error[0]
    assert not ray.is_initialized()


@pytest.mark.slow
def test_the_whole_smoke_preset_on_a_three_node_cluster_matches_the_local_pool(tmp_path):
    """Every method of the smoke preset (12 jobs) on a head and two workers, against the local pool."""
    if not cli.app.registered_commands:
        cli._register_commands()
    smoke = ["run", "--preset", "smoke", "--jobs", "3"]
    for name, env in (("local", {"RAY_ADDRESS": ""}), ("ray", None)):
        out, cache = tmp_path / name / "lb", tmp_path / name / "cache"
        args = [*smoke, "--out", str(out), "--cache", str(cache)]
        if env is None:
            with local_cluster(workers=2) as three_nodes:
                result = CliRunner().invoke(
                    cli.app, [*args, "--executor", "ray"], env={"RAY_ADDRESS": three_nodes.address}
                )
                assert not three_nodes.busy_nodes()
        else:
            result = CliRunner().invoke(cli.app, args, env=env)
        assert result.exit_code == 0 and "Traceback" not in result.output, result.output
    local, remote = rows_by_key(tmp_path / "local" / "lb"), rows_by_key(tmp_path / "ray" / "lb")
    assert set(local) == set(remote) and len(local) == 24
    for key, row in remote.items():
        for name in METRICS:
            a, b = getattr(row, name), getattr(local[key], name)
            assert a == b or (math.isnan(a) and math.isnan(b)), (key, name, a, b)


def test_resume_from_the_driver_cache_after_the_cluster_is_gone(cluster, cluster_run, reference):
    """Last in this module: it shuts the cluster down."""
    out, cache = cluster_run
    address = cluster.address
    cluster.shutdown()
    before, csv_before = snapshot(cache), (out / "minibehavior-smoke.csv").read_bytes()
    result = invoke(out, cache, "--executor", "ray", env={"RAY_ADDRESS": address}, code=2)
    assert f"cannot reach a Ray cluster at {address!r}" in result.output
    for executor in ("local", "ray"):  # the local pool, then a fresh local Ray instance
        invoke(out, cache, "--executor", executor, env={"RAY_ADDRESS": ""})
        assert snapshot(cache) == before  # nothing retrained, re-evaluated or rewritten
        assert (out / "minibehavior-smoke.csv").read_bytes() == csv_before
