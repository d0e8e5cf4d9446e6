"""Turn pydantic validation errors into :class:`SpecError` with file, line and key.

One error is reported per file: the first one pydantic finds, except that a misspelt required key (an unknown
key next to a missing one that it resembles) is reported once, as the unknown key with the known key it
resembles, instead of as two unrelated problems.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import UnionType
from typing import Any, TypeVar, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo

from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.yamlio import LineMap, dotted

ModelT = TypeVar("ModelT", bound=BaseModel)
Loc = tuple[Any, ...]


def validate_model(model: type[ModelT], data: Any, file: str | Path, lines: LineMap) -> ModelT:
    """Validate ``data`` against ``model``; the first error becomes a one-line :class:`SpecError`."""
    if not isinstance(data, dict):
        raise SpecError(file, f"expected a mapping at the top level, got {type(data).__name__}")
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise spec_error(model, exc.errors(), file, lines) from None


def _loc(error: Mapping[str, Any]) -> Loc:
    return tuple(part for part in error["loc"] if not str(part).startswith("function-"))


def resembling(name: str, known: list[str] | None) -> str | None:
    """The known key that ``name`` is most likely a misspelling of, or ``None``.

    >>> resembling("max_step", ["goal", "max_steps", "objects"])
    'max_steps'
    """
    matches = difflib.get_close_matches(str(name), known or [], n=1, cutoff=0.6)
    return matches[0] if matches else None


def _misspelling(errors: Sequence[Mapping[str, Any]], missing: Loc) -> Loc | None:
    """An unknown key beside the ``missing`` one that resembles it."""
    for error in errors:
        loc = _loc(error)
        beside = error["type"] == "extra_forbidden" and loc[:-1] == missing[:-1]
        if beside and resembling(str(loc[-1]), [str(missing[-1])]):
            return loc
    return None


def spec_error(
    model: type[BaseModel], errors: Sequence[Mapping[str, Any]], file: str | Path, lines: LineMap
) -> SpecError:
    """The :class:`SpecError` reporting the first of pydantic's ``errors`` for ``model``."""
    error = errors[0]
    loc = _loc(error)
    message, choices = error["msg"], None
    if error["type"] == "missing":
        typo = _misspelling(errors, loc)
        if typo is None:
            return SpecError(file, "required key is missing", key=dotted(loc), line=lines.line(loc))
        message = f"unknown key; did you mean the required key {loc[-1]!r}?"
        loc, choices = typo, _known_keys(model, typo[:-1])
    elif error["type"] == "extra_forbidden":
        choices = _known_keys(model, loc[:-1])
        guess = resembling(str(loc[-1]), choices)
        message = "unknown key" + (f"; did you mean {guess!r}?" if guess else "")
    return SpecError(file, message, key=dotted(loc) or None, line=lines.line(loc), choices=choices)


def _step_into(annotation: Any) -> Any:
    """Unwrap ``X | None`` to ``X``."""
    args = [a for a in get_args(annotation) if a is not type(None)]
    if get_origin(annotation) in (Union, UnionType) and len(args) == 1:
        return args[0]
    return annotation


def _key_of(name: str, field: FieldInfo) -> str:
    """The key a field is written as in YAML (its alias, e.g. ``del`` for ``del_``)."""
    return field.alias or name


def _field(model: type[BaseModel], key: str) -> FieldInfo | None:
    return next((f for name, f in model.model_fields.items() if _key_of(name, f) == key), None)


def _known_keys(model: type[BaseModel], path: Loc) -> list[str] | None:
    """The keys of the (nested) model at ``path``, for 'unknown key' messages."""
    current: Any = model
    parts = list(path)
    while parts:
        current = _step_into(current)
        origin = get_origin(current)
        if origin in (dict, list, tuple):
            parts.pop(0)  # a mapping key or a list index: step into the value type
            args = get_args(current)
            current = args[-1] if origin is dict else (args[0] if args else None)
            continue
        if isinstance(current, type) and issubclass(current, BaseModel):
            field = _field(current, str(parts.pop(0)))
            if field is None:
                return None
            current = field.annotation
            continue
        return None
    current = _step_into(current)
    if isinstance(current, type) and issubclass(current, BaseModel):
        return sorted(_key_of(name, f) for name, f in current.model_fields.items())
    return None
