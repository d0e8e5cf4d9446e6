"""What ``abil-bench run`` was asked to do (:class:`RunOptions`), checked before anything is planned."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal, get_args

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError


def _unique(values: tuple | None) -> tuple | None:
    if values is not None:
        repeated = sorted({str(v) for v in values if values.count(v) > 1})
        if repeated:
            raise ValueError(f"{', '.join(repeated)} given more than once")
    return values


Names = Annotated[
    tuple[Annotated[str, Field(min_length=1)], ...] | None, Field(min_length=1), AfterValidator(_unique)
]
Seeds = Annotated[
    tuple[Annotated[int, Field(ge=0)], ...] | None, Field(min_length=1), AfterValidator(_unique)
]


Executor = Literal["local", "ray"]
"""Where jobs run: ``local`` (a process pool) or ``ray`` (the optional extra)."""
EXECUTORS: tuple[str, ...] = get_args(Executor)


class RunOptions(BaseModel):
    """What ``abil-bench run`` was asked to do, checked on construction (pydantic).

    Lists are ``None`` for "the preset's"; when given they are non-empty, without repeats (``--seeds 0,0``
    would run one seed twice) and seeds are at least 0. A bad value raises :class:`InvalidOptions`.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)

    suite: Annotated[str, Field(min_length=1)] = "minibehavior"
    preset: Annotated[str, Field(min_length=1)] = "default"
    tasks: Names = None
    methods: Names = None
    splits: Names = None
    seeds: Seeds = None
    overrides: tuple[tuple[str, str, Any], ...] = ()  # (method, field, value) from --set
    jobs: Annotated[int, Field(ge=1)] = 1
    executor: Executor = "local"
    ray_address: str | None = None  # --ray-address; None: RAY_ADDRESS, else a local Ray instance
    out: Path = Path("results")  # the user's results; leaderboard/ only through `abil-bench publish`
    cache: Path = Path(".abil-cache")

    def __init__(self, **values: Any) -> None:
        try:
            super().__init__(**values)
        except ValidationError as exc:
            error = exc.errors()[0]
            option = "--" + str(error["loc"][0]) if error["loc"] else "options"
            value = values.get(str(error["loc"][0])) if error["loc"] else None
            message = error["msg"].removeprefix("Value error, ")
            raise InvalidOptions(f"{option}: {message} (got {_shown(value)})") from None


class InvalidOptions(ValueError):
    """A run option is out of range; the message is one line naming the option."""


def _shown(value: Any) -> str:
    return ",".join(map(str, value)) if isinstance(value, tuple) else repr(value)
