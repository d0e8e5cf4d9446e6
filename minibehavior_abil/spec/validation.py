"""Turn pydantic validation errors into :class:`SpecError` with file, line and key."""

from __future__ import annotations

from pathlib import Path
from types import UnionType
from typing import Any, TypeVar, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError

from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.yamlio import LineMap, dotted

ModelT = TypeVar("ModelT", bound=BaseModel)


def validate_model(model: type[ModelT], data: Any, file: str | Path, lines: LineMap) -> ModelT:
    """Validate ``data`` against ``model``; the first error becomes a one-line :class:`SpecError`."""
    if not isinstance(data, dict):
        raise SpecError(file, f"expected a mapping at the top level, got {type(data).__name__}")
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        error = exc.errors()[0]
        loc = tuple(part for part in error["loc"] if not str(part).startswith("function-"))
        key = dotted(loc) or None
        message = error["msg"]
        choices = None
        if error["type"] == "extra_forbidden":
            message = "unknown key"
            parent = model
            choices = _known_keys(parent, loc[:-1])
        elif error["type"] == "missing":
            message = "required key is missing"
        elif "expected" in error.get("ctx", {}):
            message = f"{message}"
        raise SpecError(file, message, key=key, line=lines.line(loc), choices=choices) from None


def _step_into(annotation: Any) -> Any:
    """Unwrap ``X | None`` to ``X``."""
    args = [a for a in get_args(annotation) if a is not type(None)]
    if get_origin(annotation) in (Union, UnionType) and len(args) == 1:
        return args[0]
    return annotation


def _known_keys(model: type[BaseModel], path: tuple[Any, ...]) -> list[str] | None:
    """The field names of the (nested) model at ``path``, for 'unknown key' messages."""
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
            field = current.model_fields.get(str(parts.pop(0)))
            if field is None:
                return None
            current = field.annotation
            continue
        return None
    current = _step_into(current)
    if isinstance(current, type) and issubclass(current, BaseModel):
        return sorted(current.model_fields)
    return None
