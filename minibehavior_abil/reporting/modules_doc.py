"""The generator of ``docs/modules.md``: every module of the package with the first sentence of its docstring.

docs/architecture.md explains the layers, the domains and the story of one job; it names modules only where the
story needs them. The complete map is this generated page, so it cannot fall behind the tree: the docstrings are
read with :mod:`ast` (nothing is imported), grouped by package in layer order, and a test compares the page with
``render()``. Regenerate with ``python -m minibehavior_abil.reporting.modules_doc > docs/modules.md``.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Sequence
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
"""The ``minibehavior_abil`` package folder whose modules are listed."""


def first_sentence(docstring: str | None) -> str:
    """The docstring's first sentence (up to the first ". " or blank line), on one line; "" without one."""
    if not docstring:
        return ""
    paragraph = " ".join(docstring.strip().split("\n\n")[0].split())
    head, dot, _ = paragraph.partition(". ")
    return head + "." if dot else paragraph


def module_summaries(package: Path = PACKAGE) -> list[tuple[str, str, str, int]]:
    """``(package, module, first docstring sentence, lines)`` for every ``.py`` under ``package``, sorted.

    ``package`` is the dotted package the file lives in (a package's ``__init__`` is listed in its own package).
    """
    rows = []
    for path in sorted(package.rglob("*.py")):
        relative = path.relative_to(package.parent).with_suffix("")
        folder = ".".join(relative.parts[:-1])
        name = folder if relative.name == "__init__" else f"{folder}.{relative.name}"
        text = path.read_text(encoding="utf-8")
        summary = first_sentence(ast.get_docstring(ast.parse(text)))
        rows.append((folder, name, summary, len(text.splitlines())))
    return sorted(rows)


def render(package: Path = PACKAGE) -> str:
    """The markdown page: one table per package (its modules, what each is, its length)."""
    rows = module_summaries(package)
    out = [
        "# Module index",
        "",
        "Generated from the package's docstrings by `python -m minibehavior_abil.reporting.modules_doc >"
        " docs/modules.md`; do not edit. The layers, the domains and the story of one job:"
        " [architecture.md](architecture.md).",
        "",
        f"{len(rows)} modules, {sum(row[3] for row in rows):,} lines.",
    ]
    for folder in sorted({row[0] for row in rows}):
        out += ["", f"## `{folder}`", "", "| module | what it is | lines |", "|---|---|---:|"]
        for _, name, summary, lines in (row for row in rows if row[0] == folder):
            cell = summary.replace("|", "\\|")
            out.append(f"| `{name}` | {cell} | {lines} |")
    return "\n".join(out) + "\n"


def main(argv: Sequence[str] | None = None) -> None:
    """Print the page (``> docs/modules.md``)."""
    del argv
    sys.stdout.write(render())


if __name__ == "__main__":
    main(sys.argv[1:])
