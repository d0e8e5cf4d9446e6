"""File sizes and SHA-256 digests, used to tell a complete dataset from a damaged one."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from minibehavior_abil.files import sha256_file


def describe_files(directory: str | Path, names: Iterable[str]) -> dict[str, dict[str, int | str] | None]:
    """``{name: {"bytes": size, "sha256": digest}}`` for files relative to ``directory``; ``None`` if missing."""
    base = Path(directory)
    out: dict[str, dict[str, int | str] | None] = {}
    for name in names:
        path = base / name
        out[name] = {"bytes": path.stat().st_size, "sha256": sha256_file(path)} if path.is_file() else None
    return out
