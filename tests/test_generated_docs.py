"""The generated pages under docs/ match the files they are generated from (a changed task or leaderboard reminds
you)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from minibehavior_abil.reporting import learners_doc
from minibehavior_abil.reporting.tasks_doc import render
from minibehavior_abil.spec.task import all_specs

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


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


def test_learners_page_is_generated_from_the_leaderboard_it_names(monkeypatch) -> None:
    page = DOCS / "learners.md"
    if not page.is_file():
        pytest.skip("docs/ is not part of this checkout")
    text = page.read_text(encoding="utf-8")
    named = re.search(r"learners_doc (\S+\.csv)`", text.splitlines()[0])
    assert named, "docs/learners.md does not say which leaderboard CSV it was generated from"
    monkeypatch.chdir(ROOT)  # the page names its CSV relative to the checkout, as its command is run
    assert named.group(1) == "leaderboard/minibehavior.csv", (
        "docs/learners.md is not from the committed leaderboard"
    )
    assert text == learners_doc.render(named.group(1)) + "\n", (
        f"docs/learners.md is stale: python -m minibehavior_abil.reporting.learners_doc {named.group(1)} > docs/learners.md"
    )


def test_readme_results_tables_are_copies_of_the_committed_leaderboards() -> None:
    """Every table row of the README's "Results at a glance" and of docs/results.md's Mini-BEHAVIOR part (moved
    there from the README) is a row of a generated leaderboard page (none typed by hand)."""
    readme, results, board = ROOT / "README.md", DOCS / "results.md", ROOT / "leaderboard"
    if not readme.is_file() or not results.is_file() or not board.is_dir():
        pytest.skip("README.md, docs/results.md or leaderboard/ is not part of this checkout")
    text = readme.read_text(encoding="utf-8")
    glance = text[text.index("## Results at a glance") :]
    glance = glance[: glance.index("\n## ")]
    moved = results.read_text(encoding="utf-8")
    moved = moved[: moved.index("**Wrong knowledge.**")]
    page_lines = {
        line
        for name in ("minibehavior.md", "minibehavior-default.md")
        for line in (board / name).read_text(encoding="utf-8").splitlines()
    }
    for where, part in (("README.md", glance), ("docs/results.md", moved)):
        rows = [line for line in part.splitlines() if line.startswith("|")]
        assert rows, f"{where} has no Results tables"
        stale = [row for row in rows if row not in page_lines]
        assert not stale, (
            f"{where} Results rows not in leaderboard/minibehavior*.md (rerun abil-bench leaderboard?): {stale}"
        )


def test_one_tasks_section_is_rebuilt_alone_to_the_full_page(tmp_path) -> None:
    """``tasks_doc --tasks KEY`` regenerates that task's section and keeps the others: the full page results."""
    from minibehavior_abil.reporting import tasks_doc

    page = tmp_path / "tasks.md"
    full = render()
    page.write_text(full.replace("Goal: `(forall (?b - book)", "Goal: `(stale", 1), encoding="utf-8")
    assert page.read_text(encoding="utf-8") != full
    tasks_doc.main(["--out", str(page), "--tasks", "boxing_books_up_for_storage"])
    assert page.read_text(encoding="utf-8") == full


def test_one_tasks_expert_lengths_are_rebuilt_alone_to_the_full_page(tmp_path) -> None:
    """``experts.report --tasks KEY`` measures that task again and keeps the other rows: the full page results."""
    from minibehavior_abil.experts import report

    specs = [s for s in all_specs() if s.key in ("installing_a_printer", "opening_packages")]
    full = report.length_table(range(2), specs=specs)
    stale = full.replace("| installing_a_printer | base | 2/2 |", "| installing_a_printer | base | 0/2 |")
    assert stale != full
    assert report.update_table(stale, ["installing_a_printer"], range(2), specs=specs) == full
    with pytest.raises(ValueError, match="not measured on seeds 0..2"):
        report.update_table(full, ["installing_a_printer"], range(3), specs=specs)
    page = DOCS / "expert_lengths.md"
    if not page.is_file():
        pytest.skip("docs/ is not part of this checkout")
    copy = tmp_path / "expert_lengths.md"  # the committed page is a full rebuild over 200 seeds
    copy.write_text(page.read_text(encoding="utf-8"), encoding="utf-8")
    report.main(["--seeds", "200", "--out", str(copy), "--tasks", "installing_a_printer"])
    assert copy.read_text(encoding="utf-8") == page.read_text(encoding="utf-8")


def test_module_index_is_generated_from_the_package() -> None:
    page = DOCS / "modules.md"
    if not page.is_file():
        pytest.skip("docs/ is not part of this checkout")
    from minibehavior_abil.reporting import modules_doc

    assert page.read_text(encoding="utf-8") == modules_doc.render(), (
        "docs/modules.md is stale: python -m minibehavior_abil.reporting.modules_doc > docs/modules.md"
    )


def test_every_module_says_what_it_is() -> None:
    """The module index reads each module's docstring; a module without one would be a blank line in it."""
    from minibehavior_abil.reporting.modules_doc import module_summaries

    assert [name for _, name, summary, _ in module_summaries() if not summary] == []
