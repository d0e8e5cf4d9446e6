"""``abil-bench docs build``: the documentation site, generated from the checkout and built with mkdocs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from minibehavior_abil.cli.common import fail

docs_app = typer.Typer(help="The documentation site (needs the docs extra of pyproject.toml).")


@docs_app.command("build")
def build_command(
    out: Annotated[Path | None, typer.Option(help="Where the built site goes (default: build/site).")] = None,
    sources: Annotated[
        Path | None, typer.Option(help="Where the generated pages go (default: build/site-src).")
    ] = None,
    pages_only: Annotated[
        bool, typer.Option("--pages-only", help="Write the pages and pictures only; do not run mkdocs.")
    ] = False,
) -> None:
    """Generate every page (tasks, learners, leaderboards, API) and build the site strictly.

    The pages are written from the task and knowledge files, the committed leaderboard CSVs' pages and the
    docstrings; a task's pictures are redrawn only when its files or the drawing code changed. The build is
    `mkdocs build --strict`: a broken link or a missing image fails it. Open build/site/index.html.
    """
    from minibehavior_abil.reporting.site.build import CHECKOUT, SiteError, build_site

    try:
        summary = build_site(out or CHECKOUT / "build" / "site", sources, pages_only)
    except SiteError as exc:
        fail(str(exc), code=1)
    typer.echo(summary)


def register(app: typer.Typer) -> None:
    """Add ``docs build`` to the ``abil-bench`` app."""
    app.add_typer(docs_app, name="docs")
