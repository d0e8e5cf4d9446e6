"""The package's layout rules that no linter checks: no module is a re-export shim (issue 28)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "minibehavior_abil"


def _is_reexport_only(tree: ast.Module) -> bool:
    """True when the module's body, past its docstring, is only imports and an ``__all__`` (a shim)."""
    body = [
        node
        for node in tree.body
        if not (isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant))
    ]
    imports = [
        node
        for node in body
        if isinstance(node, ast.Import) or (isinstance(node, ast.ImportFrom) and node.module != "__future__")
    ]
    rest = [
        node
        for node in body
        if not isinstance(node, ast.Import | ast.ImportFrom)
        and not (
            isinstance(node, ast.Assign)
            and all(isinstance(target, ast.Name) and target.id == "__all__" for target in node.targets)
        )
    ]
    return bool(imports) and not rest


@pytest.mark.parametrize(
    "path", sorted(PACKAGE.rglob("*.py")), ids=lambda path: str(path.relative_to(PACKAGE.parent))
)
def test_no_module_only_re_exports(path: Path) -> None:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    assert not _is_reexport_only(tree), (
        f"{path} only re-exports names: import them from where they are defined"
    )


def test_the_shim_check_sees_a_shim() -> None:
    shim = ast.parse('"""Moved."""\nfrom __future__ import annotations\nfrom a.b import c\n__all__ = ["c"]\n')
    module = ast.parse('"""Real."""\nfrom a.b import c\n\n\ndef d():\n    return c\n')
    assert _is_reexport_only(shim) and not _is_reexport_only(module)
