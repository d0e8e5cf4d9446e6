"""Cache keys follow the code a job runs (issue 27.1): a plug-in's edit re-trains it, a comment in ``reporting/``
re-runs nothing, a change in ``env/`` regenerates demonstrations and re-runs their jobs, a learner's change
re-trains that learner only, an evaluation change re-evaluates without re-training.

The edits are made to a copy of the package (``PYTHONPATH`` puts it first; the data stay the checkout's through
``ABIL_BENCH_ROOT``), and the keys of the smoke preset's jobs are printed by a subprocess before and after.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import minibehavior_abil
from minibehavior_abil.learners import LEARNERS
from minibehavior_abil.runner.keys import factory_code
from minibehavior_abil.runner.sources import PACKAGE, imported_modules, package_graph, scan_tree

REPO = Path(minibehavior_abil.__file__).resolve().parents[1]
KEYS = """
from minibehavior_abil.runner.keys import demos_source
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs
for job in plan_jobs(RunOptions(preset="smoke", methods=("bc", "dt", "abil-bc", "expert"))):
    print(job.method, job.task, job.train_variant, demos_source(job.task, job.domain), job.train_key(),
          *(job.eval_key(t) for t in job.targets))
"""


def job_keys(pythonpath: Path) -> list[dict[str, object]]:
    """The smoke preset's jobs with their demonstrations' source, training key and evaluation keys."""
    env = {**os.environ, "PYTHONPATH": str(pythonpath), "ABIL_BENCH_ROOT": str(REPO)}
    result = subprocess.run(
        [sys.executable, "-c", KEYS], cwd=pythonpath, env=env, capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stderr[-3000:]
    jobs = []
    for line in result.stdout.splitlines():
        method, task, variant, source, train, *evals = line.split()
        jobs.append({"job": (method, task, variant), "source": source, "train": train, "eval": tuple(evals)})
    assert len(jobs) >= 8 and {job["job"][0] for job in jobs} == {"bc", "dt", "abil-bc", "expert"}
    return jobs


@pytest.fixture(scope="module")
def package_copy(tmp_path_factory) -> Path:
    """An import root holding a copy of the package (edited by each test, restored after it)."""
    root = tmp_path_factory.mktemp("src")
    shutil.copytree(REPO / PACKAGE, root / PACKAGE, ignore=shutil.ignore_patterns("__pycache__"))
    return root


@pytest.fixture(scope="module")
def unedited(package_copy) -> list[dict[str, object]]:
    return job_keys(package_copy)


def edited(package_copy: Path, module: str) -> list[dict[str, object]]:
    """The job keys with one comment line appended to ``module`` of the copy (restored afterwards)."""
    path = package_copy / PACKAGE / module
    text = path.read_text(encoding="utf-8")
    path.write_text(text + "\n# an edit that changes this file's bytes\n", encoding="utf-8")
    try:
        return job_keys(package_copy)
    finally:
        path.write_text(text, encoding="utf-8")


@pytest.mark.parametrize("module", ["reporting/plots.py", "cli/run.py", "runner/executors.py"])
def test_a_change_to_reporting_the_cli_or_the_runner_re_runs_nothing(package_copy, unedited, module):
    assert edited(package_copy, module) == unedited


def test_a_change_to_the_simulator_regenerates_demonstrations_and_re_runs_their_jobs(package_copy, unedited):
    after = edited(package_copy, "env/world.py")
    for old, new in zip(unedited, after, strict=True):
        assert old["source"] != new["source"], old["job"]
        assert old["train"] != new["train"] and set(old["eval"]).isdisjoint(new["eval"]), old["job"]


def test_a_change_to_one_learner_re_trains_the_methods_whose_code_imports_it_only(package_copy, unedited):
    after = edited(package_copy, "learners/dt.py")
    uses_dt = {m for m in ("bc", "dt", "abil-bc", "expert") if f"{PACKAGE}.learners.dt" in method_closure(m)}
    assert uses_dt == {"dt", "abil-bc"}  # ABIL's agent module holds ABIL-DT too, so it imports the DT head
    for old, new in zip(unedited, after, strict=True):
        assert old["source"] == new["source"], old["job"]  # the demonstrations are kept
        assert (old["train"] == new["train"]) == (old["job"][0] not in uses_dt), old["job"]
        assert (old["eval"] == new["eval"]) == (old["job"][0] not in uses_dt), old["job"]


def method_closure(method: str) -> frozenset[str]:
    """The package modules a built-in method's code runs."""
    return package_graph().closure([LEARNERS[method].partition(":")[0]])


def test_a_change_to_the_evaluation_re_evaluates_without_re_training(package_copy, unedited):
    after = edited(package_copy, "evaluation.py")
    for old, new in zip(unedited, after, strict=True):
        assert (old["source"], old["train"]) == (new["source"], new["train"]), old["job"]
        assert set(old["eval"]).isdisjoint(new["eval"]), old["job"]


# ------------------------------------------------------------------------------------------- the import graph
def test_the_closure_follows_imports_in_function_bodies_and_relative_imports():
    known = {"p", "p.a", "p.b", "p.c", "p.sub", "p.sub.d"}
    source = "import p.a\nfrom . import b\ndef f():\n    from .sub import d\n    import os\n"
    assert imported_modules(source, "p.x", False, known) == {"p", "p.a", "p.b", "p.sub", "p.sub.d"}
    assert imported_modules("from .. import c", "p.sub", True, known) == {"p", "p.c"}


def test_the_closure_skips_imports_that_only_type_checkers_see():
    known = {"p", "p.a", "p.b", "p.c"}
    source = (
        "import typing\nfrom typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from p import a\n"
        "else:\n    import p.b\nif typing.TYPE_CHECKING:\n    import p.c\n"
    )
    assert imported_modules(source, "p.x", False, known) == {"p.b"}


def test_no_job_code_imports_reporting_or_the_cli():
    graph = package_graph()
    roots = [name for name in graph.files if name.startswith(f"{PACKAGE}.learners.")]
    roots += [f"{PACKAGE}.evaluation", f"{PACKAGE}.data.expert_episodes", f"{PACKAGE}.env.household"]
    used = graph.closure(roots)
    assert not {
        n for n in used if n.startswith((f"{PACKAGE}.reporting", f"{PACKAGE}.cli", f"{PACKAGE}.runner"))
    }


# ------------------------------------------------------------------------------------------------- plug-ins
PLUGIN = """
from dataclasses import dataclass


@dataclass(frozen=True)
class Config:
    seed: int = 0


class Policy:
    def reset(self, task=None):
        pass

    def act(self, obs, info=None):
        return {action}


class Learner:
    name = "edited"
    config_cls = Config
    needs_demos = False

    def fit(self, episodes, config, progress=None, task=None):
        return Policy()

    def save(self, policy, path, meta):
        open(path, "wb").write(b"policy")

    def load(self, path):
        return Policy()
"""


def test_a_plugins_key_follows_its_source_or_its_declared_version(tmp_path, monkeypatch):
    package = tmp_path / "keyplug"
    package.mkdir()
    (package / "__init__.py").write_text("")
    method = package / "method.py"
    method.write_text(PLUGIN.format(action=0))
    helper = package / "helper.py"
    helper.write_text("VALUE = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    from keyplug.method import Learner  # type: ignore[import-not-found]

    first = factory_code(Learner)
    method.write_text(PLUGIN.format(action=1))
    second = factory_code(Learner)
    helper.write_text("VALUE = 2\n")  # another module of the plug-in's package counts too
    third = factory_code(Learner)
    assert len({first, second, third}) == 3
    Learner.version = "1"  # a declared version replaces the source digest: edits without a bump keep the key
    declared = factory_code(Learner)
    method.write_text(PLUGIN.format(action=2))
    assert factory_code(Learner) == declared
    Learner.version = "2"
    assert factory_code(Learner) != declared


def test_a_plugin_edit_re_trains_on_the_next_run(tmp_path):
    plugin = tmp_path / "plug" / "edited_method.py"
    plugin.parent.mkdir()
    plugin.write_text(PLUGIN.format(action=0))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(plugin.parent)])}
    args = [
        "run",
        "--preset",
        "smoke",
        "--methods",
        "edited_method:Learner",
        "--tasks",
        "installing_a_printer",
    ]
    args += ["--splits", "basic", "--seeds", "0", "--jobs", "1"]
    args += ["--out", str(tmp_path / "out"), "--cache", str(tmp_path / "cache")]

    def run() -> subprocess.CompletedProcess:
        return subprocess.run(
            [sys.executable, "-m", PACKAGE, *args],
            cwd=REPO,
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )

    first = run()
    assert first.returncode == 0, first.stderr[-3000:]
    assert run().returncode == 0  # unchanged: served from the cache
    plugin.write_text(PLUGIN.format(action="1 // 0  # broken by the author"))
    broken = run()
    assert broken.returncode == 1, broken.stderr[-3000:]  # re-trained and re-evaluated: the edit shows
    assert "ZeroDivisionError" in broken.stdout + broken.stderr
    assert "nothing to run" not in broken.stdout + broken.stderr


def test_scan_tree_reads_a_copy_without_importing_it(tmp_path):
    top = tmp_path / "pkgx"
    top.mkdir()
    (top / "__init__.py").write_text(textwrap.dedent("from pkgx import a\n"))
    (top / "a.py").write_text("raise RuntimeError('never imported')\nimport pkgx.b\n")
    (top / "b.py").write_text("")
    graph = scan_tree(tmp_path, "pkgx")
    assert graph.closure(["pkgx.b"]) == {"pkgx", "pkgx.a", "pkgx.b"}
    assert graph.digest(["pkgx.a", "pkgx.b"]) == graph.digest(["pkgx.b", "pkgx.a"])


def test_a_new_public_api_name_changes_no_key(package_copy, unedited):
    """The package ``__init__`` is in every closure, but its API lists (``__all__``, ``_API``, the
    ``TYPE_CHECKING`` imports) are not code a job runs: naming one more public function re-runs nothing, while
    an edit to what the ``__init__`` executes (its registration) changes every key."""
    path = package_copy / PACKAGE / "__init__.py"
    text = path.read_text(encoding="utf-8")
    listed = (
        text.replace("__all__ = [\n", '__all__ = [\n    "one_more_name",\n', 1)
        .replace("_API: dict[str, str] = {\n", '_API: dict[str, str] = {\n    "one_more_name": "x.y",\n', 1)
        .replace("if TYPE_CHECKING:", "if TYPE_CHECKING:\n    import os", 1)
    )
    assert listed.count("one_more_name") == 2 and "import os" in listed
    try:
        path.write_text(listed, encoding="utf-8")
        assert job_keys(package_copy) == unedited
        path.write_text(text.replace("def _register() -> None:\n", "def _register() -> None:\n    pass\n", 1))
        after = job_keys(package_copy)
    finally:
        path.write_text(text, encoding="utf-8")
    for old, new in zip(unedited, after, strict=True):
        assert old["source"] != new["source"] and old["train"] != new["train"], old["job"]
