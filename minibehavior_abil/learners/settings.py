"""Learner configs as pydantic dataclasses: the bounds each field declares, and checking a config's overrides.

Every built-in learner keeps its hyperparameters in a frozen :func:`pydantic.dataclasses.dataclass` with
:data:`STRICT`, each field declaring its own range with one of the types below (``Count``, ``LearningRate``,
...): ``steps=1.5`` or ``lr=true`` are errors, an int is a valid float. :func:`validated_config` builds a
learner's config from its overrides so that a bad ``--set bc.batch_size=0`` or a preset with ``lr: 0`` fails in
the parent in one line, not deep inside a worker. A plug-in's config may be a plain dataclass
(docs/custom_method.md): its values are checked against its field types, with whatever bounds it declares
(``Annotated[int, Field(ge=1)]``), and it is built as it is.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from collections.abc import Mapping
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError, create_model
from pydantic.dataclasses import is_pydantic_dataclass

from minibehavior_abil.spec.catalog import MAX_CATEGORY_ID

STRICT = ConfigDict(strict=True, extra="forbid")
"""The pydantic config of every built-in learner config: no coercion (an int is still a valid float)."""

Count = Annotated[int, Field(ge=1)]
"""At least 1: steps, epochs, batch sizes, widths, heads, rounds, context lengths."""
Depth = Annotated[int, Field(ge=0)]
"""At least 0: layer counts (0: no such layers), restarts, seeds."""
NonNegative = Annotated[float, Field(ge=0)]
"""At least 0: weight decay, evidence costs, loss thresholds."""
LearningRate = Annotated[float, Field(gt=0)]
"""Greater than 0."""
Share = Annotated[float, Field(ge=0, lt=1)]
"""In [0, 1): dropout, the held-out share of the demonstrations (some must be left to train on), a share of a
loss."""
Categories = Annotated[int, Field(gt=MAX_CATEGORY_ID)]
"""Exceeds every category id (:data:`~minibehavior_abil.spec.catalog.MAX_CATEGORY_ID`)."""
DEVICE = re.compile(r"auto|cpu|cuda(:\d+)?")


def _device_name(device: str) -> str:
    if not DEVICE.fullmatch(device):
        raise ValueError(f"expected auto, cpu or cuda[:i], got {device!r}")
    return device


Device = Annotated[str, AfterValidator(_device_name)]
"""``auto``, ``cpu`` or ``cuda[:i]`` (whether CUDA exists is the machine's: :func:`check_device`)."""


def check_device(device: str) -> str:
    """``auto``, ``cpu`` or ``cuda[:i]``; ``cuda`` on a machine without CUDA is an error."""
    _device_name(device)
    if device.startswith("cuda"):
        import torch

        if not torch.cuda.is_available():
            raise ValueError(
                f"{device!r} was asked for, but CUDA is not available on this machine (use cpu or auto)"
            )
        index = int(device.partition(":")[2] or 0)
        if index >= torch.cuda.device_count():
            raise ValueError(f"{device!r}: this machine has {torch.cuda.device_count()} CUDA device(s)")
    return device


def _annotation(hint: Any) -> Any:
    """A plain dataclass field's type for its check: strict for scalars, with any bounds it declares."""
    base = typing.get_origin(hint) is Annotated and typing.get_args(hint)[0]
    if hint in (bool, int, float, str) or base in (bool, int, float, str):
        return Annotated[hint, Field(strict=True)]
    return hint


def _plain_model(config_cls: type, names: typing.Iterable[str]) -> type[BaseModel]:
    """A pydantic model of the fields ``names`` of the plain dataclass, with their declared types."""
    hints = typing.get_type_hints(config_cls, include_extras=True)
    fields: dict[str, Any] = {name: (_annotation(hints.get(name, Any)), ...) for name in names}
    return create_model(f"{config_cls.__name__}Check", __config__=ConfigDict(extra="forbid"), **fields)


def _describe(config_cls: type, error: Mapping[str, Any]) -> str:
    field = ".".join(str(part) for part in error["loc"]) or "config"
    message = error["msg"].removeprefix("Value error, ")
    return f"{config_cls.__name__}.{field}={error.get('input')!r}: {message}"


def validated_config(config_cls: type, values: dict[str, Any]) -> Any:
    """``config_cls(**values)`` after checking the type and range of every given value.

    The defaults are the learner's own documented choices and are not re-checked; the ``device`` is checked
    against the machine even when left at its default, since whether CUDA exists depends on the machine.

    Raises:
        ValueError: one line naming the class, field, value and what was expected (the first problem), or
            the unknown fields with the valid ones.
    """
    fields = {f.name: f for f in dataclasses.fields(config_cls) if f.init}
    unknown = sorted(set(values) - set(fields))
    if unknown:
        raise ValueError(
            f"unknown {config_cls.__name__} field(s) {', '.join(unknown)}; valid: {', '.join(sorted(fields))}"
        )
    try:
        if not is_pydantic_dataclass(config_cls):
            _plain_model(config_cls, values).model_validate(values)
        config = config_cls(**values)
    except ValidationError as exc:
        raise ValueError(_describe(config_cls, exc.errors()[0])) from None
    device = getattr(config, "device", None)
    if "device" in fields and isinstance(device, str):
        try:
            check_device(device)
        except ValueError as exc:
            raise ValueError(f"{config_cls.__name__}.device={device!r}: {exc}") from None
    return config
