"""Turn pydantic validation errors into :class:`SpecError` with file, line and key."""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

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


def _known_keys(model: type[BaseModel], path: tuple[Any, ...]) -> list[str] | None:
    """The field names of the (nested) model at ``path``, for 'unknown key' messages."""
    current: Any = model
    for part in path:
        if isinstance(part, int) or not (isinstance(current, type) and issubclass(current, BaseModel)):
            field = None
        else:
            field = current.model_fields.get(str(part))
        if field is None:
            # dict or list: step into its value type if it is a model
            args = getattr(current, "__args__", ())
            current = next((a for a in args if isinstance(a, type) and issubclass(a, BaseModel)), None)
            if current is None:
                return None
            continue
        annotation = field.annotation
        args = getattr(annotation, "__args__", ())
        models = [a for a in (annotation, *args) if isinstance(a, type) and issubclass(a, BaseModel)]
        current = models[0] if models else annotation
    if isinstance(current, type) and issubclass(current, BaseModel):
        return sorted(current.model_fields)
    return None
