"""A Ray node that cannot run a job is named before the run and gets no jobs (``runner/cluster.py``).

The cluster (``ray.cluster_utils.Cluster`` on this machine) has a head with no CPU, so every job runs on a
worker, and a worker whose Python cannot import gymnasium: it starts with a ``PYTHONPATH`` holding a
``gymnasium.py`` that raises the error a node without gymnasium raises. Before the check, that node failed
every job it was given with ``No module named 'gymnasium'``. The run is the smoke preset's expert on one task,
two seeds (two jobs, so that with one good worker both CPUs would be used at once).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from ray_local_cluster import local_cluster
from typer.testing import CliRunner

from minibehavior_abil import cli
from minibehavior_abil.reporting.rows import read_rows
from minibehavior_abil.runner.cluster import (
    CODE,
    JOB_MODULES,
    PROBE_SECONDS,
    ClusterError,
    NodeCheck,
    check_nodes,
    environment_probe,
    method_modules,
    problems,
)
from minibehavior_abil.runner.failures import failures_path

ray = pytest.importorskip("ray")

MISSING = "No module named 'gymnasium'"
RUN = (
    "run",
    "--preset",
    "smoke",
    "--tasks",
    "installing_a_printer",
    "--methods",
    "expert",
    "--seeds",
    "0,1",
    "--jobs",
    "2",
    "--executor",
    "ray",
)


def invoke(address: str, root: Path, code: int):
    """``abil-bench run`` on the cluster at ``address``, in-process; ``code`` is the expected exit code."""
    if not cli.app.registered_commands:
        cli._register_commands()
    args = [*RUN, "--out", str(root / "lb"), "--cache", str(root / "cache")]
    result = CliRunner().invoke(cli.app, args, env={"RAY_ADDRESS": address})
    assert "Traceback" not in result.output, result.output
    assert result.exit_code == code, result.output
    return result


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A head with no CPU and the worker ``broken``, whose Python cannot import gymnasium."""
    stub = tmp_path_factory.mktemp("no-gymnasium")
    (stub / "gymnasium.py").write_text(f'raise ModuleNotFoundError("{MISSING}", name="gymnasium")\n')
    with local_cluster(workers=0, head_cpus=0) as handle:
        handle.add_worker("broken", env={"PYTHONPATH": str(stub)})
        yield handle


def test_a_cluster_whose_only_node_cannot_run_jobs_stops_the_run_in_one_line(cluster, tmp_path):
    if "good" in cluster.nodes:  # the other test of this module ran first in this process
        cluster.remove_worker("good")
    result = invoke(cluster.address, tmp_path, code=2)
    errors = [line for line in result.output.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, result.output
    assert cluster.node_id("broken") in errors[0] and MISSING in errors[0], errors[0]
    assert not (tmp_path / "lb" / "minibehavior-smoke.csv").exists()  # no job ran
    assert not cluster.busy_workers()


def test_a_node_missing_a_dependency_is_named_and_the_jobs_run_on_the_others(cluster, tmp_path):
    if "good" not in cluster.nodes:
        cluster.add_worker("good")
    result = invoke(cluster.address, tmp_path, code=0)
    warnings = [line for line in result.output.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1, result.output  # the broken node, once; the good one is not named
    assert cluster.node_id("broken") in warnings[0] and MISSING in warnings[0], warnings[0]
    assert "gets no jobs" in warnings[0] and cluster.node_id("good") not in result.output
    csv_path = tmp_path / "lb" / "minibehavior-smoke.csv"
    assert len(read_rows(csv_path)) == 4  # two jobs, two evaluation splits each
    failed = failures_path(csv_path)
    assert not failed.exists() or "No module named" not in failed.read_text(encoding="utf-8")


def test_the_probe_runs_where_the_package_cannot_be_imported(tmp_path):
    """Ray pickles the probe by value, so it runs (and reports) on a node that cannot import this package."""
    probe = tmp_path / "probe.pkl"
    probe.write_bytes(ray.cloudpickle.dumps(environment_probe()))
    script = (
        "import json, pickle, sys\n"
        "sys.modules['minibehavior_abil'] = None\n"  # as on a node whose Python cannot import it
        f"probe = pickle.loads(open({str(probe)!r}, 'rb').read())\n"
        f"print(json.dumps(probe({JOB_MODULES!r})))\n"
    )
    found = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    versions, errors = json.loads(found.stdout)
    assert set(errors) == {"minibehavior_abil"} and CODE not in versions
    assert set(versions) == set(JOB_MODULES) - {"minibehavior_abil"}


def test_differing_versions_and_code_are_problems_and_an_error_is_said_once():
    reference = {"torch": "2.13.0", "numpy": "2.4.6", CODE: "abc"}
    assert problems(reference, dict(reference), {}) == ()
    found = problems(reference, {"torch": "2.12.0", "numpy": "2.4.6", CODE: "def"}, {})
    assert found == ("torch 2.12.0 (the driver has 2.13.0)", "runs package code def, not the driver's abc")
    missing = {"gymnasium": MISSING, "minigrid": MISSING, "minibehavior_abil": MISSING}
    assert problems(reference, {"torch": "2.13.0"}, missing) == (MISSING,)
    line = NodeCheck("ab12", "10.0.0.7", (MISSING,)).line()
    assert line == f"Ray node ab12 at 10.0.0.7: {MISSING}"


def test_the_nodes_must_import_the_methods_from_outside_the_package():
    """Only this package is shipped: a plugin's module is checked on every node like a dependency."""
    assert method_modules(["bc", "abil-dt", "expert"]) == ()
    plugins = ["my_methods.freq:FrequencyLearner", "bc", "my_methods.freq:Other", "lab.dt:make"]
    assert method_modules(plugins) == ("my_methods.freq", "lab.dt")


def test_the_readme_cluster_section_matches_the_code():
    """docs/cluster.md (the README's "Running on a cluster", moved) shows the probe's line as the code writes it,
    and its timeout."""
    page = Path(__file__).resolve().parents[1] / "docs" / "cluster.md"
    if not page.exists():
        pytest.skip("docs/cluster.md is not part of this checkout")
    section = page.read_text(encoding="utf-8")
    for needed in (
        "--executor ray",
        "--ray-address",
        "RAY_ADDRESS",
        "ray://",
        "ray[client]",
        "RAY_AUTH_MODE",
    ):
        assert needed in section, needed
    (shown,) = [line for line in section.splitlines() if line.startswith("warning: Ray node")]
    node_id, address = shown.split()[3], shown.split()[5].rstrip(":")
    assert shown == f"warning: {NodeCheck(node_id, address, (MISSING,)).line()}; it gets no jobs"
    assert PROBE_SECONDS == 120 and "within two minutes" in section


def test_a_ray_without_label_selectors_is_a_one_line_error(monkeypatch):
    monkeypatch.setattr(ray, "__version__", "2.48.1")
    with pytest.raises(ClusterError, match=r"needs Ray 2\.49 or newer \(found 2\.48\.1\)"):
        check_nodes({})
