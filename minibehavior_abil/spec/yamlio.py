"""YAML loading that remembers the line of every key, so errors can point at it.

Every file is parsed once: one composed node tree gives both the data (constructed from the nodes) and the line
of every key. libyaml's parser (``yaml.CSafeLoader``) is used where PyYAML was built with it; it gives the same
nodes, marks and data as the pure-Python ``yaml.SafeLoader`` (tests/test_yamlio.py checks every shipped file),
at about a tenth of the cost, which matters because importing the package reads every task file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from minibehavior_abil.spec.errors import SpecError

KeyPath = tuple[str | int, ...]

FAST_LOADER: type[Any] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""The safe loader to parse with: libyaml's when PyYAML has it, else the pure-Python one (same results)."""


@dataclass(frozen=True)
class LineMap:
    """Maps a key path (``("variants", "gen", "objects")``) to its 1-based line."""

    lines: dict[KeyPath, int] = field(default_factory=dict)

    def line(self, path: KeyPath) -> int | None:
        """The line of ``path``, or of its nearest known ancestor."""
        path = tuple(path)
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return self.lines.get((), None)


def _walk(
    node: yaml.Node, path: KeyPath, out: dict[KeyPath, int], duplicates: list[SpecError], file: Path
) -> None:
    """Record the line of every key, and every key given twice in one mapping (YAML would keep the last)."""
    out.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        first_line: dict[str, int] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue  # a list or mapping as a key: construction rejects it (unhashable) with its line
            key, line = key_node.value, key_node.start_mark.line + 1
            if key in first_line:
                message = f"duplicate key {key!r} (first given at line {first_line[key]})"
                duplicates.append(SpecError(file, message, key=dotted((*path, key)), line=line))
            else:
                first_line[key] = line
            out[(*path, key)] = line
            _walk(value_node, (*path, key), out, duplicates, file)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            out[(*path, index)] = item.start_mark.line + 1
            _walk(item, (*path, index), out, duplicates, file)


def load_yaml(
    path: str | Path, text: str | None = None, loader: type[Any] = FAST_LOADER
) -> tuple[Any, LineMap]:
    """Parse a YAML file (or ``text`` standing for it) into plain data and a :class:`LineMap`.

    ``loader`` is a PyYAML safe loader class (:data:`FAST_LOADER` unless a test compares the two parsers).

    Raises:
        SpecError: the file is missing, is not valid YAML (with the line of the syntax error) or gives a key
            twice in one mapping.
    """
    path = Path(path)
    if text is None:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise SpecError(path, f"cannot read file: {exc.strerror or exc}") from None
    lines: dict[KeyPath, int] = {}
    duplicates: list[SpecError] = []
    parser = loader(text)
    try:
        node = parser.get_single_node()
        if node is not None:
            # Walked before construction: constructing a mapping with merge keys (``<<``) rewrites its node.
            _walk(node, (), lines, duplicates, path)
        data = parser.construct_document(node) if node is not None else None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        problem = getattr(exc, "problem", None) or str(exc)
        raise SpecError(path, f"invalid YAML: {problem}", line=line) from None
    finally:
        parser.dispose()
    if duplicates:  # after construction, so that a file that does not construct reports that first, as before
        raise duplicates[0]
    return data, LineMap(lines)


def dotted(path: KeyPath) -> str:
    """``("variants", "gen", 0)`` -> ``"variants.gen[0]"``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text
