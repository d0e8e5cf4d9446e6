"""Validation errors that name the file, line and key, what was expected and the valid choices."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path


class SpecError(ValueError):
    """A data file (task, catalog, knowledge base, suite) is invalid.

    Args:
        file: the offending file (or a description such as ``"<string>"``).
        message: what is wrong and what was expected.
        key: dotted path of the offending key, e.g. ``"variants.gen.objects"``.
        line: 1-based line number in ``file`` when known.
        choices: the valid choices, listed in the message.
    """

    def __init__(
        self,
        file: str | Path,
        message: str,
        key: str | None = None,
        line: int | None = None,
        choices: Iterable[str] | None = None,
    ) -> None:
        self.file = str(file)
        self.key = key
        self.line = line
        self.choices = sorted(choices) if choices is not None else None
        self.message = message
        super().__init__(self.format())

    def __reduce__(self) -> tuple:
        # Rebuild from the fields, not from ``args`` (the formatted text), so the error crosses process and
        # Ray boundaries intact: pickle would otherwise call ``SpecError(text)`` and fail on the missing message.
        return (type(self), (self.file, self.message, self.key, self.line, self.choices))

    def format(self) -> str:
        """One line: ``file:line: key: message (valid choices: ...)``."""
        where = self.file if self.line is None else f"{self.file}:{self.line}"
        text = f"{where}: {self.key}: {self.message}" if self.key else f"{where}: {self.message}"
        if self.choices:
            shown = ", ".join(self.choices[:80]) + (" ..." if len(self.choices) > 80 else "")
            text += f" (valid choices: {shown})"
        return text
