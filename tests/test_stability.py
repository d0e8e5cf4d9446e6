"""Adding data changes nothing else; exceptions cross process boundaries; dependencies are declared (issue 9).

* category ids are append-only, so a new category (and a task using it) leaves every other task's observations
  and observation space unchanged (9.4);
* every exception class of the package survives a pickle round trip intact (9.3);
* every third-party package the code imports is declared in ``pyproject.toml``, and every declared runtime
  dependency is imported (9.8).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import os
import pickle
import pkgutil
import re
import subprocess
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

import gymnasium as gym
import pytest
from conftest import LAMP_CATEGORY, add_lamp_task

import minibehavior_abil
from minibehavior_abil.spec.catalog import MAX_CATEGORY_ID, load_catalog, parse_catalog
from minibehavior_abil.spec.errors import SpecError

PACKAGE = Path(minibehavior_abil.__file__).resolve().parent
REPO = PACKAGE.parent


# ----------------------------------------------------------------------------------------------- 9.4 stable ids
def test_category_ids_do_not_move_when_a_category_is_added():
    catalog = load_catalog()
    text = Path(catalog.path).read_text()
    first = catalog.names()[0]
    new_id = max(c.index for c in catalog.categories.values()) + 1
    grown = parse_catalog(
        "grown.yaml", text=text.replace(f"  {first}:\n", LAMP_CATEGORY.format(id=new_id) + f"  {first}:\n", 1)
    )
    assert grown.names()[0] == "aardvark_lamp" and grown["aardvark_lamp"].index == new_id
    assert all(grown[name].index == catalog[name].index for name in catalog.names())


def test_a_missing_or_reused_id_is_an_error():
    text = Path(load_catalog().path).read_text()
    with pytest.raises(SpecError, match="has no id; ids are append-only, so give it the next free one: id: "):
        parse_catalog("c.yaml", text=text + LAMP_CATEGORY.replace("    id: {id}\n", ""))
    with pytest.raises(SpecError, match=r"id 1 is already the id of 'ashcan'"):
        parse_catalog("c.yaml", text=text + LAMP_CATEGORY.format(id=1))


def test_observation_space_does_not_depend_on_the_catalog_size(env_id):
    space = gym.make(env_id).unwrapped.observation_space["objects"]
    assert (space.high[:, 0] == MAX_CATEGORY_ID).all()


SNAPSHOT = """
import hashlib, gymnasium as gym, numpy as np, minibehavior_abil
for env_id in sorted(i for i in gym.registry if i.startswith('MiniBehavior/') and 'Lamp' not in i):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=3)
    digest = hashlib.sha256(np.ascontiguousarray(obs['objects']).tobytes()).hexdigest()[:12]
    print(env_id, digest, env.observation_space['objects'].high.max())
"""


def test_a_new_category_and_task_leave_other_tasks_observations_unchanged(data_copy):
    def snapshot(root: Path) -> str:
        env = {**os.environ, "ABIL_BENCH_ROOT": str(root), "PYTHONPATH": str(REPO)}
        result = subprocess.run(
            [sys.executable, "-c", SNAPSHOT], env=env, capture_output=True, text=True, timeout=300
        )
        assert result.returncode == 0, result.stderr
        return result.stdout

    before = snapshot(data_copy)
    add_lamp_task(data_copy)
    assert before and snapshot(data_copy) == before


# ----------------------------------------------------------------------------------------------- 9.3 pickling
def _project_exceptions() -> list[type[BaseException]]:
    found = {}
    for info in pkgutil.walk_packages([str(PACKAGE)], prefix="minibehavior_abil."):
        if info.name.endswith("__main__"):  # runs the command line when imported
            continue
        try:
            module = importlib.import_module(info.name)
        except ImportError:  # an optional extra (ray) that is not installed
            continue
        for _, value in inspect.getmembers(module, inspect.isclass):
            if issubclass(value, BaseException) and value.__module__.startswith("minibehavior_abil"):
                found[f"{value.__module__}.{value.__qualname__}"] = value
    return [found[name] for name in sorted(found)]


EXCEPTIONS = _project_exceptions()


def test_spec_error_survives_pickling_with_every_field():
    error = SpecError(
        "tasks/x.yaml",
        "unknown category 'spaceship'",
        key="objects.spaceship",
        line=6,
        choices=["table", "printer"],
    )
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is SpecError and str(copy) == str(error) and copy.format() == error.format()
    fields = ("file", "key", "line", "choices", "message")
    assert [getattr(copy, name) for name in fields] == [getattr(error, name) for name in fields]


@pytest.mark.parametrize("cls", EXCEPTIONS, ids=[c.__name__ for c in EXCEPTIONS])
def test_every_project_exception_survives_pickling(cls):
    init = cls.__init__
    own = init is not BaseException.__init__ and not isinstance(init, type(object.__init__))
    params = list(inspect.signature(init).parameters.values())[1:] if own else []
    required = [
        p for p in params if p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
    ]
    error = cls(*(f"value {i}" for i in range(max(1, len(required)))))
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is cls and str(copy) == str(error) and copy.args == error.args


def test_the_package_defines_exceptions_to_check():
    assert {"SpecError", "SamplingError", "ExpertError"} <= {c.__name__ for c in EXCEPTIONS}


# ----------------------------------------------------------------------------------------------- 9.8 dependencies
def _distribution(requirement: str) -> str:
    return re.split(r"[\s\[<>=!~;]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def _imported_distributions(folder: Path) -> set[str]:
    """Distributions providing the top-level third-party modules imported by the ``.py`` files below ``folder``."""
    providers = packages_distributions()
    modules = set()
    for path in folder.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                modules.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules.add(node.module.split(".")[0])
    third_party = modules - set(sys.stdlib_module_names) - {"minibehavior_abil", "conftest", "__future__"}
    return {providers[m][0].lower().replace("_", "-") for m in third_party if m in providers}


@pytest.fixture(scope="module")
def project() -> dict:
    return tomllib.loads((REPO / "pyproject.toml").read_text())["project"]


def test_every_imported_package_is_declared(project):
    runtime = {_distribution(r) for r in project["dependencies"]}
    extras = {
        name: {_distribution(r) for r in reqs} for name, reqs in project["optional-dependencies"].items()
    }
    # ray and the docs extra (mkdocs: abil-bench docs build) are imported only where they are used, and a missing
    # one is a one-line error; the browser test skips without the docs extra
    assert _imported_distributions(PACKAGE) - runtime - extras["ray"] - extras["docs"] == set()
    assert _imported_distributions(REPO / "tests") - runtime - extras["dev"] - extras["docs"] == set()


def test_every_runtime_dependency_is_imported(project):
    runtime = {_distribution(r) for r in project["dependencies"]}
    assert runtime - _imported_distributions(PACKAGE) == set()
    assert any(
        r.startswith("minari[hdf5]") for r in project["dependencies"]
    )  # h5py comes with minari's extra
