"""The built documentation site, opened page by page in headless system Chromium (Playwright, no browser download).

Every page must load without a console error or a page error, every image on it must have loaded
(``naturalWidth`` > 0), every internal link must resolve to a file the site serves, nothing may be loaded from
another host, and the leaderboard page's numbers must equal its CSV. Marked ``browser`` (deselected by default):
``.ci/run`` builds the site (``abil-bench docs build``) and runs ``pytest -m browser tests/test_site_browser.py``
with ``ABIL_SITE_DIR`` pointing at it; without that variable the test builds the site itself into a temporary
folder. Skipped, with the reason, where chromium or the docs extra is missing (failed instead when
``ABIL_SITE_DIR`` names a site to check, so CI cannot pass without looking).
"""

from __future__ import annotations

import functools
import http.server
import importlib.util
import os
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import unquote, urljoin, urlsplit

import pytest

from minibehavior_abil.reporting.site.task_pages import all_tasks

pytestmark = pytest.mark.browser
ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

#: Collected in the page: every image's state, every link and every resource URL the page names.
PROBE = """() => ({
  images: [...document.images].map(i => ({src: i.currentSrc || i.src, attr: i.getAttribute('src'),
                                          ok: i.complete && i.naturalWidth > 0})),
  headings: [...document.querySelectorAll('h2')].map(h => h.textContent.trim()),
  links: [...document.querySelectorAll('a[href]')].map(a => a.href),
  resources: [...document.querySelectorAll('script[src], link[href], img[src], iframe[src], source[src]')]
    .map(e => e.src || e.href),
})"""


@pytest.fixture(scope="session")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The built site: ``$ABIL_SITE_DIR`` if set (CI builds it first), else built here."""
    given = os.environ.get("ABIL_SITE_DIR")
    # asked to check a built site (as .ci/run does), a missing browser fails instead of skipping silently
    missing = pytest.fail if given else pytest.skip
    if CHROMIUM is None:
        missing("no chromium on PATH (apt-get install chromium; .ci/run installs it)")
    for module in ("playwright", "mkdocs"):
        if importlib.util.find_spec(module) is None:
            missing(f'{module} is not installed (the docs extra): pip install -e ".[docs]"')
    if given:
        assert (Path(given) / "index.html").is_file(), f"ABIL_SITE_DIR={given} holds no built site"
        return Path(given)
    from minibehavior_abil.reporting.site.build import build_site

    out = tmp_path_factory.mktemp("site")
    build_site(out / "site", out / "src")
    return out / "site"


@pytest.fixture(scope="session")
def server(site: Path) -> Iterator[str]:
    """The site served over HTTP on a free local port (its base URL)."""
    handler = functools.partial(_QuietHandler, directory=str(site))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 (the base class's name)
        pass


@pytest.fixture(scope="session")
def browser(server: str) -> Iterator[object]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-gpu"])
        yield chromium
        chromium.close()


@pytest.fixture(scope="session")
def visits() -> dict[str, dict]:
    """What each page opened so far showed (:data:`PROBE`), so a later test need not open it again."""
    return {}


def visit(browser, base: str, path: str, found: list[str] | None = None) -> dict:
    """Open one page, wait for its images, and return what :data:`PROBE` sees; errors go to ``found``."""
    found = [] if found is None else found
    page = browser.new_page()
    found: list[str] = []
    page.on("console", lambda m: found.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda exc: found.append(f"page error: {exc}"))
    page.on("requestfailed", lambda r: found.append(f"request failed: {r.url}"))
    response = page.goto(urljoin(base, path), wait_until="load")
    if response is None or response.status != 200:
        found.append(f"HTTP {response.status if response else 'no response'}")
    page.evaluate("Promise.all([...document.images].map(i => i.decode().catch(() => null)))")
    seen = page.evaluate(PROBE)
    page.close()
    return seen


def problems_of(browser, base: str, site: Path, path: str, visits: dict[str, dict]) -> list[str]:
    """Everything wrong with one page of the site: console errors, broken images, links, foreign hosts."""
    found: list[str] = []
    seen = visits[path] = visit(browser, base, path, found)
    host = urlsplit(base).netloc
    found += [f"image did not load: {img['src']}" for img in seen["images"] if not img["ok"]]
    found += [f"loads from another host: {url}" for url in seen["resources"] if urlsplit(url).netloc != host]
    for link in seen["links"]:
        parts = urlsplit(link)
        if parts.scheme in ("http", "https") and parts.netloc == host:
            target = site / unquote(parts.path).lstrip("/")
            if target.is_dir():
                target = target / "index.html"
            if not target.is_file():
                found.append(f"broken internal link: {link}")
    return [f"{path}: {problem}" for problem in found]


def test_every_page_opens_clean_in_chromium(browser, server: str, site: Path, visits) -> None:
    pages = sorted(p.relative_to(site).as_posix() for p in site.rglob("*.html"))
    assert "index.html" in pages and len(pages) > 40, pages
    problems = [problem for path in pages for problem in problems_of(browser, server, site, path, visits)]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("key", [ref.key for ref in all_tasks()])
def test_every_task_has_its_page_with_frame_legend_gif_and_rows(browser, server: str, visits, key) -> None:
    path = f"tasks/{key}.html"
    seen = visits.get(path) or visit(browser, server, path)
    loaded = [img["attr"] for img in seen["images"] if img["ok"]]
    for picture in (
        "base.png",
        "expert.gif",
        "knowledge.svg",
    ):  # the frame with its legend, the episode, the KB
        assert f"{key}/{picture}" in loaded, (picture, seen["images"])
    headings = {h.rstrip("¶") for h in seen["headings"]}
    assert {"Variants", "Objects", "Goal", "Knowledge base", "Leaderboard"} <= headings, headings


def test_leaderboard_page_numbers_equal_its_csv(browser, server: str) -> None:
    """A few cells of the main table of leaderboard/minibehavior.html against leaderboard/minibehavior.csv."""
    import pandas as pd

    page = browser.new_page()
    page.goto(urljoin(server, "leaderboard/minibehavior.html"), wait_until="load")
    tables = page.evaluate(
        """() => [...document.querySelectorAll('table')].map(t => ({
             head: [...t.querySelectorAll('thead th')].map(c => c.textContent.trim()),
             rows: [...t.querySelectorAll('tbody tr')].map(r => [...r.cells].map(c => c.textContent.trim()))}))"""
    )
    page.close()
    main = next(t for t in tables if t["head"][:2] == ["task", "bc Basic"])
    frame = pd.read_csv(ROOT / "leaderboard" / "minibehavior.csv")
    checked = 0
    for row in main["rows"]:
        task = row[0]
        for column, cell in zip(main["head"][1:], row[1:], strict=True):
            method, setting = column.rsplit(" ", 1)
            split = setting.lower()
            runs = frame[(frame.task == task) & (frame.method == method) & (frame.split == split)][
                "success_rate"
            ]
            if runs.empty:
                assert cell.startswith("—"), (task, column, cell)
                continue
            expected = (
                f"{runs.mean():.3f} ± {runs.std(ddof=1):.3f}" if len(runs) > 1 else f"{runs.mean():.3f}"
            )
            assert cell.startswith(expected), (task, column, cell, expected)
            checked += 1
    assert checked >= 100, checked
