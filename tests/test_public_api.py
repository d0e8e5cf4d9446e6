"""The public API (``minibehavior_abil.__all__``): every name resolves, and importing the package stays cheap."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import pytest

import minibehavior_abil

HEAVY = (
    "torch",
    "ray",
    "pandas",
    "matplotlib",
    "minari",
    "minibehavior_abil.runner",
    "minibehavior_abil.learners",
)
"""What ``import minibehavior_abil`` must not load: the API's names load their modules on first use."""


def test_importing_the_package_loads_neither_torch_nor_the_runner() -> None:
    probe = f"import sys, minibehavior_abil; print(sorted(m for m in {HEAVY!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_public_name_resolves_and_is_listed_by_dir() -> None:
    names = minibehavior_abil.__all__
    assert len(names) == len(set(names))
    assert set(names) == {"__version__", "make_env", *minibehavior_abil._API}
    for name in names:
        assert getattr(minibehavior_abil, name) is not None, name
        assert name in dir(minibehavior_abil)
    from minibehavior_abil.runner.suite import run_suite

    assert minibehavior_abil.run_suite is run_suite
    with pytest.raises(AttributeError, match="no_such_name"):
        minibehavior_abil.no_such_name  # noqa: B018


@pytest.mark.parametrize(
    ("task", "variant", "gym_id"),
    [
        ("installing_a_printer", "gen", "MiniBehavior/InstallingAPrinter-Gen-v0"),
        ("goto", "base", "AbilBabyAI/GoTo-v0"),
    ],
)
def test_make_env_makes_the_registered_id_of_a_task_and_variant(task: str, variant: str, gym_id: str) -> None:
    env = minibehavior_abil.make_env(task, variant)
    assert env.spec is not None and env.spec.id == gym_id
    assert isinstance(env.unwrapped, type(gym.make(gym_id).unwrapped))
    env.close()


def test_the_package_is_marked_typed() -> None:
    assert (Path(minibehavior_abil.__file__).parent / "py.typed").is_file()  # PEP 561: the wheel ships it


def test_make_env_names_the_valid_variants_or_the_unknown_task() -> None:
    with pytest.raises(ValueError, match=r"no variant 'n9' \(valid choices: base, gen"):
        minibehavior_abil.make_env("installing_a_printer", "n9")
    with pytest.raises(ValueError, match="unknown task 'no_such_task'"):
        minibehavior_abil.make_env("no_such_task")
