"""The schema of BabyAI task files (``tasks/babyai/<key>.yaml``): pydantic models, strict (unknown keys refused).

:mod:`minibehavior_abil.spec.babyai` validates files against these and resolves variants into
:class:`~minibehavior_abil.spec.babyai.BabyTaskSpec`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

COLORS = ("red", "green", "blue", "purple", "yellow", "grey")
"""minigrid's six colours, in minigrid's colour-index order."""
KINDS = ("key", "ball", "box")
"""Interior object kinds (doors sit on the wall)."""
VERBS = ("goto", "pickup", "open", "put")

Kind = Literal["key", "ball", "box", "any"]
Color = Literal["red", "green", "blue", "purple", "yellow", "grey", "any"]


class StrictModel(BaseModel):
    """Frozen, unknown keys refused."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class ObjectGroup(StrictModel):
    """``count`` interior objects of ``kind`` (``any``: uniform over key, ball, box) and ``color``."""

    kind: Kind = "any"
    color: Color = "any"
    count: int = Field(default=1, ge=1, le=12)


class Doors(StrictModel):
    """``count`` doors on random outer-wall cells (never corners), colours drawn with replacement."""

    count: int = Field(default=0, ge=0, le=12)
    locked: bool = False


class Pairs(StrictModel):
    """``count`` locked doors on the wall, each with a key of its colour; colours drawn without replacement.

    ``keys``: ``inside`` puts every key on a free interior cell; ``held_goal`` gives the agent the goal door's
    key at the start and places no other key (the paper's ``gen_open``).
    """

    count: int = Field(ge=1, le=6)
    keys: Literal["inside", "held_goal"] = "inside"


class Agent(StrictModel):
    """The start: a fixed cell and direction, or ``random: true`` (any free interior cell and direction)."""

    random: bool = False
    pos: tuple[int, int] = (3, 3)
    dir: int = Field(default=0, ge=0, le=3)


class Mission(StrictModel):
    """What the instruction asks.

    ``goto`` / ``pickup``: an interior object drawn uniformly among those placed, described by ``describe``
    (``[kind]`` or ``[kind, color]``); ``open``: a door drawn among the doors (or the goal pair), described by
    its colour; ``put``: move an object of kind ``move`` next to one of kind ``fixed`` (type only, as in the
    paper: any such pair counts, either may be moved).
    """

    verb: Literal["goto", "pickup", "open", "put"]
    describe: tuple[Literal["kind", "color"], ...] = ("kind", "color")
    move: Literal["key", "ball", "box"] | None = None
    fixed: Literal["key", "ball", "box"] | None = None

    @model_validator(mode="after")
    def _put_names_both(self) -> Mission:
        if (self.verb == "put") != (self.move is not None and self.fixed is not None):
            raise ValueError("'move' and 'fixed' are required for verb put and only allowed there")
        return self


class LayoutModel(StrictModel):
    """The layout keys; a variant replaces any of them (``None``: inherit from the file, then the defaults)."""

    room_size: int | None = Field(default=None, ge=5, le=12)
    max_steps: int | None = Field(default=None, ge=1)
    objects: tuple[ObjectGroup, ...] | None = None
    distinct_kinds: bool | None = None
    doors: Doors | None = None
    pairs: Pairs | None = None
    agent: Agent | None = None
    exclude: tuple[tuple[int, int], ...] | None = None
    not_adjacent: bool | None = None
    mixture: tuple[str, ...] | None = None


class VariantModel(LayoutModel):
    """A variant: layout overrides, its own description and optionally its own mission."""

    description: str = ""
    mission: Mission | None = None


class TaskModel(LayoutModel):
    """A whole task file."""

    key: str
    version: int = Field(ge=0)
    name: str
    description: str
    paper_task: str
    changes: str = ""
    mission: Mission
    variants: dict[str, VariantModel] = Field(default_factory=dict)


DEFAULTS = LayoutModel(
    mixture=(),
    room_size=7,
    max_steps=30,
    objects=(),
    distinct_kinds=False,
    doors=Doors(),
    agent=Agent(),
    exclude=(),
    not_adjacent=False,
)
