"""The generated pages under docs/ match the task files they are generated from (a changed task reminds you)."""

from __future__ import annotations

from pathlib import Path

import pytest

from minibehavior_abil.reporting.tasks_doc import render
from minibehavior_abil.spec.task import all_specs

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_tasks_page_is_generated_from_the_task_files() -> None:
    page = DOCS / "tasks.md"
    if not page.is_file():
        pytest.skip("docs/ is not part of this checkout")
    assert page.read_text(encoding="utf-8") == render(), (
        "docs/tasks.md is stale: python -m minibehavior_abil.reporting.tasks_doc > docs/tasks.md"
    )


def test_expert_lengths_page_has_every_spec_with_its_horizon() -> None:
    page = DOCS / "expert_lengths.md"
    if not page.is_file():
        pytest.skip("docs/ is not part of this checkout")
    rows = [line.split("|")[1:-1] for line in page.read_text(encoding="utf-8").splitlines()]
    horizons = {
        (cells[0].strip(), cells[1].strip()): int(cells[6])
        for cells in rows
        if len(cells) > 6 and cells[6].strip().isdigit()
    }
    expected = {(spec.key, spec.variant): spec.max_steps for spec in all_specs()}
    assert horizons == expected, "docs/expert_lengths.md is stale: python -m minibehavior_abil.experts.report"
