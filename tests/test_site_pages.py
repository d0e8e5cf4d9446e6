"""The site generator's pieces, without mkdocs or a browser (those are tests/test_site_browser.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from xml.etree import ElementTree

import pytest

import minibehavior_abil
from minibehavior_abil.learners import get_learner, learner_names
from minibehavior_abil.reporting.site import build, kb_graph, learner_pages, task_pages
from minibehavior_abil.spec.knowledge.kb import load_knowledge

ROOT = Path(__file__).resolve().parents[1]
REFS = task_pages.all_tasks()


def test_every_domain_s_tasks_get_a_page() -> None:
    keys = [ref.key for ref in REFS]
    assert "installing_a_printer" in keys and "goto" in keys  # both suites
    assert len(keys) == len(set(keys))


@pytest.mark.parametrize("ref", REFS, ids=[ref.key for ref in REFS])
def test_a_knowledge_base_is_drawn_as_an_svg_with_every_node(ref) -> None:
    kb = load_knowledge(ref.key)
    svg = kb_graph.draw_svg(kb)
    texts = {el.text for el in ElementTree.fromstring(svg).iter() if el.tag.endswith("text")}
    assert {name for name, _ in kb.nodes} <= texts
    assert b'href="http' not in svg and b'src="http' not in svg  # nothing to fetch (namespaces are names)
    assert kb_graph.draw_svg(kb) == svg  # deterministic


def test_a_task_page_has_its_pictures_and_sections(tmp_path) -> None:
    (ref,) = [r for r in REFS if r.key == "installing_a_printer"]
    folder = tmp_path / "tasks" / ref.key
    assert task_pages.write_pictures(ref, folder)
    assert not task_pages.write_pictures(ref, folder)  # current: not drawn again
    assert {p.name for p in folder.iterdir()} == {
        "base.png",
        "gen.png",
        "expert.gif",
        "knowledge.svg",
        "stamp.txt",
    }
    page = task_pages.task_page(ref, folder, ROOT / "leaderboard")
    for needed in (
        "## Variants",
        "## Objects",
        "## Goal",
        "## Knowledge base",
        "## Leaderboard",
        "expert.gif",
    ):
        assert needed in page
    assert "MiniBehavior/InstallingAPrinter-Gen-v0" in page


def test_a_task_s_leaderboard_rows_are_the_committed_pages_cells() -> None:
    rows = task_pages.leaderboard_rows("installing_a_printer", ROOT / "leaderboard")
    pages = {
        line
        for page in (ROOT / "leaderboard").glob("*.md")
        for line in page.read_text(encoding="utf-8").splitlines()
    }
    table_rows = [row for row in rows if row.startswith("| installing_a_printer ")]
    assert table_rows and all(row in pages for row in table_rows)
    assert "*(paper" in "\n".join(table_rows)
    assert task_pages.leaderboard_rows("no_such_task", ROOT / "leaderboard") == []


@pytest.mark.parametrize("name", learner_names())
def test_a_learner_page_lists_every_config_field(name) -> None:
    page = learner_pages.learner_page(name)
    for field in dataclasses.fields(get_learner(name).config_cls):
        assert f"| `{field.name}` |" in page


def test_a_learner_field_shows_its_bound_and_docstring() -> None:
    page = learner_pages.learner_page("bc")
    (row,) = [line for line in page.splitlines() if line.startswith("| `lr` |")]
    assert "`float`" in row and "> 0" in row and "learning rate" in row.lower()


def test_the_api_page_covers_the_public_api() -> None:
    names = [name for name, _ in build.public_api()]
    assert names == [name for name in minibehavior_abil.__all__ if name != "__version__"]
    assert all(f"::: {module}.{name}" in build.api_page() for name, module in build.public_api())


def test_a_build_outside_a_checkout_is_one_clear_error(tmp_path) -> None:
    with pytest.raises(build.SiteError, match="README.md is missing: the site is built from a checkout"):
        build.assemble(tmp_path / "src", checkout=tmp_path)


def test_a_raw_image_naming_no_file_stops_the_build(tmp_path) -> None:
    """mkdocs checks markdown images only; an ``<img src>`` of the README that names no file is the builder's."""
    sources = build.Sources(tmp_path)
    with pytest.raises(build.SiteError, match='index.md: <img src="docs/images/gone.png"> names no file'):
        build._copy_linked(sources, "index.md", '<img src="docs/images/gone.png">', ROOT)
