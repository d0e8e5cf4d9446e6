"""Every environment id the documentation names can be made, and every task's unversioned id means its latest version.

A task's id carries its version (``-v1`` once its YAML changed what an episode is), so a page written before a
version bump names an id that ``gymnasium.make`` refuses with ``DeprecatedEnv``; this catches such a page.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import gymnasium as gym
import pytest
from gymnasium.envs.registration import get_env_id, parse_env_id

import minibehavior_abil  # noqa: F401  (registers every id)

ROOT = Path(__file__).resolve().parents[1]
NAMESPACES = ("MiniBehavior", "AbilBabyAI")
ID_PATTERN = re.compile(rf"\b(?:{'|'.join(NAMESPACES)})/[A-Za-z0-9]+(?:-[A-Za-z0-9]+)*-v\d+\b")


def documentation() -> list[Path]:
    """The README, the docs pages and the benchmarks' README: what a newcomer copies ids from."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), ROOT / "benchmarks" / "README.md"]


def documented_ids() -> dict[str, str]:
    """Every id the documentation names -> the first file naming it (relative to the checkout)."""
    found: dict[str, str] = {}
    for page in documentation():
        if page.is_file():
            for env_id in ID_PATTERN.findall(page.read_text(encoding="utf-8")):
                found.setdefault(env_id, str(page.relative_to(ROOT)))
    return found


def test_the_pattern_finds_the_ids_of_the_readme_and_of_the_tasks_page() -> None:
    ids = documented_ids()
    if not (ROOT / "docs" / "tasks.md").is_file():
        pytest.skip("docs/ is not part of this checkout")
    assert "MiniBehavior/InstallingAPrinter-Gen-v0" in ids  # README's "Use an environment"
    assert sum(env_id.startswith("MiniBehavior/") for env_id in ids) >= 15  # docs/tasks.md names every task


def test_every_documented_id_is_a_registered_current_id() -> None:
    stale = {}
    for env_id, page in documented_ids().items():
        namespace, name, version = parse_env_id(env_id)
        latest = max(
            (
                spec.version
                for spec in gym.registry.values()
                if (spec.namespace, spec.name) == (namespace, name)
            ),
            default=None,
        )
        if env_id not in gym.registry or latest != version:
            stale[env_id] = (page, latest)
    assert not stale, f"documented ids that are not current (page, latest version): {stale}"


def registered_names() -> dict[tuple[str, str], int]:
    """``(namespace, name)`` of every id of the package -> its highest registered version."""
    latest: dict[tuple[str, str], int] = {}
    for spec in gym.registry.values():
        if spec.namespace in NAMESPACES and spec.version is not None:
            key = (spec.namespace, spec.name)
            latest[key] = max(latest.get(key, spec.version), spec.version)
    return latest


def test_every_unversioned_id_resolves_to_the_latest_version() -> None:
    latest = registered_names()
    assert ("MiniBehavior", "SortingBooks") in latest
    for (namespace, name), version in latest.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gymnasium says which version it picked; that is the point here
            env = gym.make(get_env_id(namespace, name, None))  # gym.spec does not resolve a missing version
        env.close()
        assert env.spec is not None and env.spec.id == get_env_id(namespace, name, version)


def test_an_unversioned_id_makes_the_environment_of_its_latest_version() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make("MiniBehavior/SortingBooks")
    try:
        latest = registered_names()[("MiniBehavior", "SortingBooks")]
        assert env.spec is not None and env.spec.id == get_env_id("MiniBehavior", "SortingBooks", latest)
        env.reset(seed=0)
    finally:
        env.close()
