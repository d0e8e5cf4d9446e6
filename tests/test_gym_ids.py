"""Package import registers the ids the task files declare without validating them, and those are the ids of
the validated specs (parameterised over every task file of both suites)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from minibehavior_abil.babyai import task as babyai
from minibehavior_abil.babyai.ids import babyai_task_files, declared_babyai_ids
from minibehavior_abil.spec.gym_ids import declared_ids, task_files
from minibehavior_abil.spec.task import load_task, parse_task_file, variant_names

TASK_FILES = task_files()
BABYAI_FILES = babyai_task_files()


@pytest.mark.parametrize("path", TASK_FILES, ids=[p.stem for p in TASK_FILES])
def test_declared_ids_are_the_validated_ids(path: Path) -> None:
    specs = [load_task(path.stem, variant) for variant in variant_names(path.stem)]
    assert declared_ids(path) == tuple((spec.gym_id, spec.variant) for spec in specs)


@pytest.mark.parametrize("path", BABYAI_FILES, ids=[p.stem for p in BABYAI_FILES])
def test_declared_babyai_ids_are_the_validated_ids(path: Path) -> None:
    specs = babyai.parse_task_file(path)
    assert declared_babyai_ids(path) == tuple((spec.gym_id, spec.variant) for spec in specs)


@pytest.mark.parametrize("version", ['"1"', "1.0", "2"])
def test_a_version_the_model_coerces_gives_the_same_id(tmp_path: Path, version: str) -> None:
    text = (TASK_FILES[0].read_text(encoding="utf-8")).replace("\nversion: ", f"\nversion: {version} #", 1)
    path = tmp_path / TASK_FILES[0].name
    path.write_text(text, encoding="utf-8")
    assert declared_ids(path) == tuple((spec.gym_id, spec.variant) for spec in parse_task_file(path))
    assert declared_ids(path)[0][0].endswith(f"-v{int(float(version.strip(chr(34))))}")


def test_an_unreadable_file_declares_its_base_id(tmp_path: Path) -> None:
    path = tmp_path / "making_tea.yaml"
    path.write_text("key: [unclosed\n", encoding="utf-8")
    assert declared_ids(path) == (("MiniBehavior/MakingTea-v0", "base"),)
    assert declared_babyai_ids(path) == ()  # a BabyAI id has no default name


def test_package_import_registers_without_loading_specs() -> None:
    code = (
        "import sys, gymnasium as gym, minibehavior_abil\n"
        "heavy = ('pydantic', 'minibehavior_abil.spec.task', 'minibehavior_abil.babyai.task',"
        " 'minibehavior_abil.spec.catalog', 'minibehavior_abil.env.household')\n"
        "print(*[m for m in heavy if m in sys.modules])\n"
        "print(sum(i.split('/')[0] in ('MiniBehavior', 'AbilBabyAI') for i in gym.registry))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded, registered = out.splitlines()
    assert loaded == ""
    expected = sum(len(declared_ids(p)) for p in TASK_FILES) + len(babyai.all_babyai_specs())
    assert int(registered) == expected
