"""Validate a learner's config (its dataclass plus overrides) with pydantic before any work starts.

Every learner keeps its hyperparameters in a plain dataclass (design D8). :func:`validated_config` checks the
values against the dataclass's field types (strictly: ``steps=1.5`` or ``lr=true`` are errors, an int is a
valid float) and against the ranges that the suite's conventions give field names, so that a bad
``--set bc.batch_size=0`` or a preset with ``lr: 0`` fails in the parent in one line, not deep inside a worker:

* counts (``steps``, ``epochs``, ``batch_size``, ``rounds``, ``d_model``, ``n_head``, ``context``, any
  ``*_steps`` or ``*_epochs``, ...) are at least 1; ``layers``-style depths and ``seed`` at least 0;
* ``lr`` and any ``*_lr`` are greater than 0; ``weight_decay`` at least 0; ``dropout`` in [0, 1);
* ``num_categories`` exceeds every category id (:data:`~minibehavior_abil.spec.catalog.MAX_CATEGORY_ID`);
* ``device`` is ``auto``, ``cpu`` or ``cuda[:i]``, and ``cuda`` only where CUDA is available.

A field of a learner written elsewhere (an entry point) gets the same checks when its name follows them.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from typing import Annotated, Any

from pydantic import AfterValidator, ConfigDict, Field, ValidationError, create_model

from minibehavior_abil.spec.catalog import MAX_CATEGORY_ID

POSITIVE = (
    "steps",
    "epochs",
    "max_epochs",
    "patience",
    "batch_size",
    "rounds",
    "d_model",
    "n_head",
    "context",
    "max_timestep",
)
NON_NEGATIVE = (
    "seed",
    "layers",
    "n_layer",
    "encoder_layers",
    "weight_decay",
    "facing_weight",
    "firing_bonus",
    "warmup_steps",
    "converged_loss",
)
DEVICE = re.compile(r"auto|cpu|cuda(:\d+)?")


def _bounds(name: str) -> dict[str, Any]:
    """The pydantic ``Field`` constraints that a field called ``name`` gets."""
    if name in NON_NEGATIVE or name.endswith("_layers"):
        return {"ge": 0}
    if name in POSITIVE or name.endswith(("_steps", "_epochs")):
        return {"ge": 1}
    if name == "lr" or name.endswith("_lr"):
        return {"gt": 0}
    if name == "dropout" or name.endswith("_dropout"):
        return {"ge": 0, "lt": 1}
    if name.endswith("_fraction"):
        return {"ge": 0, "le": 1}
    if name == "min_improvement":  # a share of the held-out loss
        return {"ge": 0, "lt": 1}
    if name == "holdout":  # the held-out share of the demonstrations: some must be left to train on
        return {"ge": 0, "lt": 1}
    if name == "num_categories":
        return {"gt": MAX_CATEGORY_ID}
    return {}


def check_device(device: str) -> str:
    """``auto``, ``cpu`` or ``cuda[:i]``; ``cuda`` on a machine without CUDA is an error."""
    if not DEVICE.fullmatch(device):
        raise ValueError(f"expected auto, cpu or cuda[:i], got {device!r}")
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


def _annotation(name: str, hint: Any) -> Any:
    constraints = _bounds(name)
    scalar = hint in (bool, int, float, str)
    if name == "device" and hint is str:
        return Annotated[str, Field(strict=True), AfterValidator(check_device)]
    if scalar:
        return Annotated[hint, Field(strict=True, **constraints)]
    return Annotated[hint, Field(**constraints)] if constraints else hint


def _model(config_cls: type, names: typing.Iterable[str]) -> type:
    """A pydantic model of the fields ``names`` of the dataclass, with their types and range constraints."""
    hints = typing.get_type_hints(config_cls)
    fields = {name: (_annotation(name, hints.get(name, Any)), ...) for name in names}
    return create_model(f"{config_cls.__name__}Check", __config__=ConfigDict(extra="forbid"), **fields)


def _describe(config_cls: type, error: dict[str, Any]) -> str:
    field = ".".join(str(part) for part in error["loc"]) or "config"
    message = error["msg"].removeprefix("Value error, ")
    return f"{config_cls.__name__}.{field}={error.get('input')!r}: {message}"


def validated_config(config_cls: type, values: dict[str, Any]) -> Any:
    """``config_cls(**values)`` after checking the type and range of every given value.

    The defaults are the learner's own documented choices and are not re-checked; the ``device`` is checked
    even when left at its default, since whether CUDA exists depends on the machine.

    Raises:
        ValueError: one line naming the class, field, value and what was expected (the first problem), or
            the unknown fields with the valid ones.
    """
    fields = {f.name: f for f in dataclasses.fields(config_cls) if f.init}
    names = set(fields)
    unknown = sorted(set(values) - names)
    if unknown:
        raise ValueError(
            f"unknown {config_cls.__name__} field(s) {', '.join(unknown)}; valid: {', '.join(sorted(names))}"
        )
    checked = dict(values)
    if "device" in names and "device" not in checked:
        checked["device"] = fields["device"].default
    try:
        _model(config_cls, checked).model_validate(checked)
    except ValidationError as exc:
        raise ValueError(_describe(config_cls, exc.errors()[0])) from None
    return config_cls(**values)
