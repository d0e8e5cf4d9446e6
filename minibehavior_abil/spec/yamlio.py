"""YAML loading that remembers the line of every key, so errors can point at it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from minibehavior_abil.spec.errors import SpecError

KeyPath = tuple[str | int, ...]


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


def _walk(node: yaml.Node, path: KeyPath, out: dict[KeyPath, int], file: Path) -> None:
    """Record the line of every key; a key given twice in one mapping is an error (YAML keeps the last)."""
    out.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        first_line: dict[str, int] = {}
        for key_node, value_node in node.value:
            key, line = key_node.value, key_node.start_mark.line + 1
            if key in first_line:
                raise SpecError(
                    file,
                    f"duplicate key {key!r} (first given at line {first_line[key]})",
                    key=dotted((*path, key)),
                    line=line,
                )
            first_line[key] = line
            out[(*path, key)] = line
            _walk(value_node, (*path, key), out, file)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            out[(*path, index)] = item.start_mark.line + 1
            _walk(item, (*path, index), out, file)


def load_yaml(path: str | Path, text: str | None = None) -> tuple[Any, LineMap]:
    """Parse a YAML file (or ``text`` standing for it) into plain data and a :class:`LineMap`.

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
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        problem = getattr(exc, "problem", None) or str(exc)
        raise SpecError(path, f"invalid YAML: {problem}", line=line) from None
    lines: dict[KeyPath, int] = {}
    if node is not None:
        _walk(node, (), lines, path)
    return data, LineMap(lines)


def dotted(path: KeyPath) -> str:
    """``("variants", "gen", 0)`` -> ``"variants.gen[0]"``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text
