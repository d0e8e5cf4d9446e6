"""Assemble the site's sources from the checkout and build it with mkdocs (``abil-bench docs build``).

The sources folder (default ``build/site-src``, git-ignored) mirrors the checkout so that every relative link of
the hand-written pages keeps working unchanged: ``README.md`` becomes the home page ``index.md``, ``docs/`` and
``leaderboard/`` are copied as they are, and every other checkout file a copied page links to (an example, a
benchmark note, a source file) is copied beside them. Generated beside them: ``tasks/`` (a page and pictures per
task, :mod:`.task_pages`), ``learners/`` (:mod:`.learner_pages`), ``leaderboard/index.md`` (every committed
leaderboard with its figures), ``reference/api.md`` (mkdocstrings directives for ``minibehavior_abil.__all__``)
and ``files/`` (the task and knowledge YAMLs the task pages link to). A file of an earlier build that this build
did not write is removed, so the folder is always exactly what the checkout gives.

mkdocs then builds ``mkdocs.yml`` (strict: a broken link or a missing image fails the build) with the navigation
computed here into ``build/site``. Only the pictures are cached between builds (:func:`task_pages.write_pictures`).
"""

from __future__ import annotations

import argparse
import ast
import logging
import os
import re
import shutil
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from minibehavior_abil.reporting.site import learner_pages, task_pages

CHECKOUT = task_pages.PACKAGE.parent
LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)\s]*)?\)|src=\"([^\"#]+)\"")
MARKER = task_pages.MARKER


class SiteError(Exception):
    """What stops a build, as one line (the CLI prints it and exits non-zero)."""


@dataclass
class Sources:
    """The sources folder being written, and every path written into it this build."""

    root: Path
    written: set[Path] = field(default_factory=set)
    drawn: list[str] = field(default_factory=list)

    def write(self, rel: str, text: str) -> None:
        path = self.root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
        self.written.add(path)

    def copy(self, source: Path, rel: str) -> None:
        path = self.root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.is_file() or path.read_bytes() != source.read_bytes():
            shutil.copyfile(source, path)
        self.written.add(path)

    def keep(self, folder: Path) -> None:
        self.written.update(p for p in folder.rglob("*") if p.is_file())

    def prune(self) -> None:
        """Remove every file this build did not write (and the folders left empty)."""
        for path in sorted(self.root.rglob("*"), reverse=True):
            if path.is_file() and path not in self.written:
                path.unlink()
            elif path.is_dir() and not any(path.iterdir()):
                path.rmdir()


def _copy_linked(sources: Sources, rel: str, text: str, checkout: Path) -> None:
    """Copy every checkout file that the page ``rel`` links to, following the links of copied pages."""
    for match in LINK.finditer(text):
        target = match.group(1) or match.group(2)
        if "://" in target or target.startswith(("mailto:", "/")):
            continue
        normal = Path(os.path.normpath(Path(rel).parent / target))
        if ".." in normal.parts or (sources.root / normal) in sources.written:
            continue
        source = checkout / normal
        if not source.is_file():
            if (
                match.group(2) and (sources.root / normal) not in sources.written
            ):  # mkdocs checks markdown only
                raise SiteError(f'{rel}: <img src="{target}"> names no file of the checkout')
            continue  # mkdocs --strict names the broken markdown link or image
        if normal.suffix == ".md":
            page = source.read_text(encoding="utf-8")
            sources.write(normal.as_posix(), page)
            _copy_linked(sources, normal.as_posix(), page, checkout)
        else:
            sources.copy(source, normal.as_posix())


def _copy_pages(sources: Sources, checkout: Path) -> list[str]:
    """README, docs/ and leaderboard/ as they are; returns the copied pages (relative paths)."""
    pages = ["index.md"]
    readme = (checkout / "README.md").read_text(encoding="utf-8")
    sources.write("index.md", readme)
    for folder in ("docs", "leaderboard"):
        for path in sorted((checkout / folder).rglob("*")):
            rel = path.relative_to(checkout).as_posix()
            if path.suffix == ".md":
                sources.write(rel, path.read_text(encoding="utf-8"))
                pages.append(rel)
            elif path.suffix in (".png", ".svg", ".gif") and path.is_file():
                sources.copy(path, rel)
    for rel in list(pages):
        _copy_linked(sources, rel, (sources.root / rel).read_text(encoding="utf-8"), checkout)
    return pages


def leaderboard_index(board: Path) -> str:
    """Every committed leaderboard page, with its figures."""
    lines = [
        MARKER,
        "# Leaderboards",
        "",
        "Generated by `abil-bench leaderboard` from the committed CSVs of",
        "`leaderboard/`; each page holds every cell with its seeds, intervals and the paper's numbers.",
        "",
    ]
    for page in sorted(board.glob("*.md")):
        title = next(
            (line[2:] for line in page.read_text(encoding="utf-8").splitlines() if line.startswith("# ")),
            page.stem,
        )
        lines += [f"## [{title.strip()}]({page.name})", ""]
        for figure in sorted(board.glob(f"{page.stem}-*.png")):
            if not any(
                figure.stem.startswith(f"{other.stem}-") and len(other.stem) > len(page.stem)
                for other in board.glob("*.md")
            ):
                lines += [f"![{figure.stem}]({figure.name})", ""]
    return "\n".join(lines)


def public_api(init: Path = task_pages.PACKAGE / "__init__.py") -> list[tuple[str, str]]:
    """``(name, defining module)`` for each name of ``minibehavior_abil.__all__``, read from the package's
    ``__init__.py`` without importing it (importing would reach the runner, a layer above reporting)."""
    values: dict[str, Any] = {}
    for node in ast.parse(init.read_text(encoding="utf-8")).body:
        target: ast.expr
        if isinstance(node, ast.AnnAssign) and node.value is not None:
            target, value = node.target, node.value
        elif isinstance(node, ast.Assign):
            target, value = node.targets[0], node.value
        else:
            continue
        if isinstance(target, ast.Name) and target.id in ("__all__", "_API"):
            values[target.id] = ast.literal_eval(value)
    api: dict[str, str] = values.get("_API", {})
    return [(name, api[name]) for name in values.get("__all__", []) if name in api]


def api_page() -> str:
    """mkdocstrings directives for every name of ``minibehavior_abil.__all__``, from the module defining it."""
    lines = [
        MARKER,
        "# API reference",
        "",
        "The public API is `minibehavior_abil.__all__`; each name below is documented from its docstring",
        "(names load on first use, so `import minibehavior_abil` stays cheap).",
        "",
    ]
    for name, module in public_api():
        lines += [f"::: {module}.{name}", ""]
    return "\n".join(lines)


def assemble(out: Path, checkout: Path = CHECKOUT) -> tuple[Sources, list[Any]]:
    """Write the site's sources into ``out``; returns them and the navigation."""
    for needed in ("README.md", "docs", "leaderboard", "mkdocs.yml"):
        if not (checkout / needed).exists():
            raise SiteError(
                f"{checkout / needed} is missing: the site is built from a checkout of the repository"
            )
    sources = Sources(out)
    out.mkdir(parents=True, exist_ok=True)
    pages = _copy_pages(sources, checkout)
    board = checkout / "leaderboard"
    refs = task_pages.all_tasks()
    for ref in refs:
        folder = out / "tasks" / ref.key
        if task_pages.write_pictures(ref, folder):
            sources.drawn.append(ref.key)
        sources.keep(folder)
        sources.write(f"tasks/{ref.key}.md", task_pages.task_page(ref, folder, board))
        sources.copy(task_pages._task_file(ref), f"files/tasks/{ref.key}.yaml")
        kb = task_pages._knowledge_file(ref)
        if kb is not None and kb.is_file():
            sources.copy(kb, f"files/knowledge/{ref.key}.yaml")
    sources.write("tasks/index.md", task_pages.index_page(refs))
    from minibehavior_abil.learners import learner_names

    names = learner_names()
    for name in names:
        sources.write(f"learners/{name}.md", learner_pages.learner_page(name))
    sources.write("learners/index.md", learner_pages.index_page(names))
    sources.write("leaderboard/index.md", leaderboard_index(board))
    sources.write("reference/api.md", api_page())
    sources.prune()
    pages += sorted(
        rel
        for rel in (p.relative_to(out).as_posix() for p in sources.written if p.suffix == ".md")
        if rel not in pages and rel.split("/")[0] not in ("tasks", "learners", "reference", "leaderboard")
    )
    return sources, navigation(out, pages, refs, names)


#: The menu's hand-written sections, in order; every other page goes under Reference.
SECTIONS = {
    "Getting started": ("docs/install.md", "docs/running.md", "docs/usage.md", "docs/cluster.md"),
    "Results": (
        "docs/results.md",
        "docs/learners.md",
        "docs/learners_unseen.md",
        "docs/knowledge_robustness.md",
    ),
    "Guides": ("docs/add_a_task.md", "docs/custom_method.md", "docs/add_a_suite.md"),
}


def title(root: Path, rel: str) -> str:
    """A page's menu title: its first ``# `` heading without markup (mkdocs takes a title from the heading only
    when nothing comes before it, and the generated pages start with their marker comment)."""
    for line in (root / rel).read_text(encoding="utf-8").splitlines():
        if line.startswith("# "):
            return line[2:].replace("`", "").strip()
    return Path(rel).stem.replace("_", " ")


def navigation(
    root: Path, pages: list[str], refs: list[task_pages.TaskRef], learners: list[str]
) -> list[Any]:
    """The site's menu: home, getting started, tasks by suite, results and leaderboards, learners, guides, and
    reference (the API and every other page)."""

    def entry(rel: str) -> dict[str, str]:
        return {title(root, rel): rel}

    suites: dict[str, list[Any]] = {}
    for ref in refs:
        suites.setdefault(ref.suite_label, []).append({ref.key: f"tasks/{ref.key}.md"})
    boards = sorted(p for p in pages if p.startswith("leaderboard/"))
    placed = {p for section in SECTIONS.values() for p in section}
    other = [p for p in pages if p not in placed and p != "index.md" and not p.startswith("leaderboard/")]
    section = {name: [entry(p) for p in members if p in pages] for name, members in SECTIONS.items()}
    return [
        {"Home": "index.md"},
        {"Getting started": section["Getting started"]},
        {"Tasks": ["tasks/index.md", *[{label: items} for label, items in suites.items()]]},
        {"Results": [*section["Results"], entry("leaderboard/index.md"), *[entry(p) for p in boards]]},
        {"Learners": ["learners/index.md", *[{name: f"learners/{name}.md"} for name in learners]]},
        {"Guides": section["Guides"]},
        {"Reference": [entry("reference/api.md"), *[entry(p) for p in other]]},
    ]


def mkdocs_build(config: Path, sources: Path, site: Path, nav: list[Any]) -> None:
    """``mkdocs build --strict`` of ``config`` with these sources, output and navigation."""
    try:
        from mkdocs import exceptions
        from mkdocs.commands.build import build
        from mkdocs.config import load_config
    except ImportError:
        raise SiteError('mkdocs is not installed: pip install -e ".[docs]"') from None
    logger = logging.getLogger("mkdocs")
    if not logger.handlers:
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("%(levelname)s: %(message)s"))
        handler.setLevel(logging.WARNING)
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
    try:
        cfg = load_config(str(config), docs_dir=str(sources), site_dir=str(site), nav=nav, strict=True)
        build(cfg)
    except exceptions.MkDocsException as exc:
        raise SiteError(f"mkdocs build --strict failed: {exc}") from None


def build_site(out: Path, sources_dir: Path | None = None, pages_only: bool = False) -> str:
    """Assemble the sources and build the site into ``out``; returns a one-line summary."""
    start = time.perf_counter()
    sources_dir = sources_dir or CHECKOUT / "build" / "site-src"
    sources, nav = assemble(sources_dir)
    assembled = time.perf_counter() - start
    summary = (
        f"wrote {len(sources.written)} source files into {sources_dir} in {assembled:.1f} s "
        f"(pictures drawn for {len(sources.drawn)} tasks, the others current)"
    )
    if pages_only:
        return summary
    mkdocs_build(CHECKOUT / "mkdocs.yml", sources_dir, out, nav)
    size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    return f"{summary}; built {out} ({size / 1e6:.1f} MB) in {time.perf_counter() - start:.1f} s"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m minibehavior_abil.reporting.site.build [--out DIR] [--pages-only]``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=CHECKOUT / "build" / "site")
    parser.add_argument("--sources", type=Path, default=None)
    parser.add_argument("--pages-only", action="store_true")
    args = parser.parse_args(argv)
    try:
        print(build_site(args.out, args.sources, args.pages_only))
    except SiteError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
