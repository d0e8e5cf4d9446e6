"""Which source files a piece of work runs: the static import closure of modules, and its digest.

A cache key covers the code its result depends on and nothing else (docs/architecture.md, "What a cache key
covers"). The code a module runs is the module itself, every package module it imports (at the top or inside
a function: the layers import heavy dependencies lazily, so both count; not those under ``if TYPE_CHECKING:``,
which never run), transitively, and the ``__init__`` of every package on the way (Python executes those too). The closure is read from the sources with :mod:`ast`,
never by importing them, so computing a key imports nothing heavy and an edit to ``reporting/`` or ``cli/``,
which no job's code imports, changes no key.

Edges chosen at run time (a suite's ``domain:`` key and a knowledge domain's, resolved through
:mod:`minibehavior_abil.domains` and the symbols registry; the learner registry's strings) are not followed
here; the key functions name those modules as roots (:mod:`minibehavior_abil.runner.keys`).
"""

from __future__ import annotations

import ast
import hashlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

PACKAGE = "minibehavior_abil"


@dataclass(frozen=True)
class SourceGraph:
    """The package's modules, their files, and the package modules each imports anywhere in its body."""

    files: dict[str, Path]
    imports: dict[str, frozenset[str]]

    def closure(self, roots: Iterable[str]) -> frozenset[str]:
        """Every package module that running ``roots`` executes: their imports, transitively, with the
        ``__init__`` of every enclosing package.

        Raises:
            KeyError: a root is not a module of the package.
        """
        pending = list(roots)
        unknown = [name for name in pending if name not in self.files]
        if unknown:
            raise KeyError(f"not a module of {PACKAGE}: {', '.join(sorted(unknown))}")
        seen: set[str] = set()
        while pending:
            name = pending.pop()
            if name in seen:
                continue
            seen.add(name)
            pending.extend(self.imports[name])
            pending.extend(parent for parent in _parents(name) if parent in self.files)
        return frozenset(seen)

    def digest(self, modules: Iterable[str]) -> str:
        """A short hash of the named modules' names and bytes (order does not matter)."""
        hasher = hashlib.sha256()
        for name in sorted(set(modules)):
            source = api_free_source(self.files[name]) if name == PACKAGE else self.files[name].read_bytes()
            hasher.update(name.encode() + b"\0" + source + b"\0")
        return hasher.hexdigest()[:16]


API_TABLES = frozenset({"__all__", "_API"})
"""Module-level names of the package ``__init__`` that only list the public API (``__all__`` and the lazy
``_API`` table): adding a public name changes what users can import, not what any job computes."""


def api_free_source(path: Path) -> bytes:
    """The code of the package ``__init__`` (``path``) that a key covers: every statement but the public-API
    lists (its ``if TYPE_CHECKING:`` block and the assignments to :data:`API_TABLES`), unparsed. The
    ``__init__`` is in every closure (Python runs it first), so hashing its bytes would re-run every job when a
    public name is added; what it executes (the domains' registration) still counts."""
    tree = ast.parse(path.read_bytes())
    tree.body = [node for node in tree.body if not _declares_api(node)]
    return ast.unparse(tree).encode()


def _declares_api(node: ast.stmt) -> bool:
    if isinstance(node, ast.If) and _is_type_checking(node.test) and not node.orelse:
        return True
    if isinstance(node, ast.Assign | ast.AnnAssign):
        targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        return all(isinstance(target, ast.Name) and target.id in API_TABLES for target in targets)
    return False


def _parents(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def module_name(path: Path, root: Path) -> str:
    """The dotted module name of the source file ``path`` under the import root ``root``."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(source: str, name: str, is_package: bool, known: Iterable[str]) -> frozenset[str]:
    """The modules among ``known`` that the source of module ``name`` imports, anywhere in its body.

    ``from a import b`` counts ``a`` and, when ``a.b`` is a module, ``a.b``; relative imports are resolved
    against ``name`` (a package's ``__init__`` is its own package, ``is_package``).
    """
    known = frozenset(known)
    package = name if is_package else name.rpartition(".")[0]
    found: set[str] = set()
    for node in _executed_nodes(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names)
    return frozenset(found & known)


def _executed_nodes(tree: ast.AST) -> Iterator[ast.AST]:
    """Every node of ``tree`` except the bodies of ``if TYPE_CHECKING:`` blocks, which never run (the package's
    ``__init__`` names its whole public API there for type checkers; following it would put every module into
    every closure)."""
    pending = [tree]
    while pending:
        node = pending.pop()
        yield node
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            pending.extend(node.orelse)
            continue
        pending.extend(ast.iter_child_nodes(node))


def _is_type_checking(test: ast.expr) -> bool:
    """``TYPE_CHECKING`` or ``typing.TYPE_CHECKING``."""
    if isinstance(test, ast.Name):
        return test.id == "TYPE_CHECKING"
    return isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"


def scan_tree(root: Path, top: str) -> SourceGraph:
    """The :class:`SourceGraph` of package ``top`` whose folder lies under the import root ``root``."""
    files = {module_name(path, root): path for path in sorted((root / top).rglob("*.py"))}
    imports = {
        name: imported_modules(path.read_text(encoding="utf-8"), name, path.name == "__init__.py", files)
        for name, path in files.items()
    }
    return SourceGraph(files=files, imports=imports)


@lru_cache(maxsize=1)
def package_graph() -> SourceGraph:
    """The source graph of this package, as installed (read once per process)."""
    package_dir = Path(__file__).resolve().parents[1]
    return scan_tree(package_dir.parent, PACKAGE)


def code_digest(roots: Iterable[str]) -> str:
    """The digest of the code that running ``roots`` (package modules) executes."""
    graph = package_graph()
    return graph.digest(graph.closure(roots))
