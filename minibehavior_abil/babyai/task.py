"""BabyAI task specs (``tasks/babyai/<key>.yaml``): single-room levels as data, validated strictly.

A file describes one level of the ABIL paper's BabyAI suite: the room, the interior objects (kind and colour,
drawn with or without replacement), the doors on the outer wall (locked or not, with their keys), the agent's
start, what it carries at the start, and the mission (a verb and a description of its object). Variants replace
top-level layout keys (``gen`` has 8 objects instead of 4, ...). The environment that interprets a spec is
:class:`minibehavior_abil.babyai.env.BabyAIEnv`; nothing here imports gymnasium. The file schema (pydantic
models, strict: unknown keys refused) comes first, then the resolved spec and the loader.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from minibehavior_abil.babyai import vocabulary
from minibehavior_abil.babyai.ids import babyai_dir, babyai_gym_id, babyai_task_files
from minibehavior_abil.babyai.vocabulary import COLORS
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.yamlio import load_yaml

__all__ = [
    "BabyTaskSpec",
    "all_babyai_specs",
    "load_babyai_task",
    "load_task",
    "parse_task_file",
    "task_keys",
    "variant_names",
]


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


@dataclass(frozen=True)
class BabyTaskSpec:
    """One resolved (task, variant) of the BabyAI suite: everything the level builder needs, immutable."""

    key: str
    variant: str
    version: int
    name: str
    description: str
    paper_task: str
    changes: str
    room_size: int
    max_steps: int
    objects: tuple[ObjectGroup, ...]
    distinct_kinds: bool
    doors: Doors
    pairs: Pairs | None
    agent: Agent
    exclude: tuple[tuple[int, int], ...]
    not_adjacent: bool
    mission: Mission
    path: str
    variants: tuple[str, ...]
    mixture: tuple[str, ...] = ()
    parts: tuple[BabyTaskSpec, ...] = ()
    """For a mixture: the resolved variants one of which (uniformly, from the seed) lays out each episode."""

    @property
    def gym_id(self) -> str:
        """``AbilBabyAI/<Name>-v<version>``, with ``-<Variant>`` for a non-base variant."""
        return babyai_gym_id(self.name, self.variant, self.version)

    @property
    def width(self) -> int:
        """Grid width (walls included)."""
        return self.room_size

    @property
    def height(self) -> int:
        """Grid height (walls included)."""
        return self.room_size

    @property
    def layout_summary(self) -> str:
        """One line: what the level places (for ``abil-bench list``)."""
        if self.parts:
            return "mixture of " + ", ".join(part.variant for part in self.parts)
        parts = [f"{g.color if g.color != 'any' else ''} {g.kind}×{g.count}".strip() for g in self.objects]
        if self.doors.count:
            parts.append(f"{'locked ' if self.doors.locked else ''}door×{self.doors.count}")
        if self.pairs:
            parts.append(
                f"locked door+key×{self.pairs.count}"
                + (" (goal key held)" if self.pairs.keys == "held_goal" else "")
            )
        start = "random start" if self.agent.random else f"start {self.agent.pos} dir {self.agent.dir}"
        return f"{', '.join(parts)}; {start}; {self.mission.verb}"

    def instances(self) -> list[tuple[str, str]]:
        """Row slots ``(name, category)`` in observation-row order, for knowledge bases (:mod:`~minibehavior_abil.babyai.vocabulary`)."""
        return vocabulary.instances(self)

    def objects_by_category(self) -> dict[str, list[str]]:
        """Slot category -> slot names."""
        return vocabulary.objects_by_category(self)

    def grounded_goal(self) -> logic.Expr:
        """The mission's success over the slots."""
        return vocabulary.grounded_goal(self)

    @property
    def goal_text(self) -> str:
        """:meth:`grounded_goal` as text."""
        return vocabulary.goal_text(self)

    @property
    def num_objects(self) -> int:
        """Interior objects placed by ``objects`` (keys of pairs not included)."""
        return sum(group.count for group in self.objects)

    @property
    def num_rows(self) -> int:
        """Observation rows for things in the world: interior objects, pair keys, doors (a mixture: the most)."""
        if self.parts:
            return max(part.num_rows for part in self.parts)
        pairs = self.pairs
        pair_rows = 0 if pairs is None else pairs.count + (pairs.count if pairs.keys == "inside" else 1)
        return self.num_objects + self.doors.count + pair_rows


def task_keys() -> list[str]:
    """Every BabyAI task key (file stems)."""
    return [p.stem for p in babyai_task_files()]


def task_path(key: str) -> Path:
    """The file of BabyAI task ``key`` (whether or not it exists)."""
    return babyai_dir() / f"{key}.yaml"


def _resolve(model: TaskModel, variant: str, path: Path, resolved: dict[str, BabyTaskSpec]) -> BabyTaskSpec:
    override = model.variants[variant] if variant != BASE else VariantModel()
    fields = {}
    for name in LayoutModel.model_fields:
        for source in (override, model, DEFAULTS):
            value = getattr(source, name)
            if value is not None:
                fields[name] = value
                break
        else:
            fields[name] = None
    if variant != BASE and override.mixture is None:
        fields["mixture"] = ()  # a variant that lays out its own episodes is not the base's mixture
    parts = tuple(_part(name, variant, path, resolved) for name in fields["mixture"])
    description = override.description or model.description
    spec = BabyTaskSpec(
        key=model.key,
        variant=variant,
        version=model.version,
        name=model.name,
        description=description,
        paper_task=model.paper_task,
        changes=model.changes,
        mission=override.mission or model.mission,
        path=str(path),
        variants=(BASE, *model.variants),
        parts=parts,
        **fields,
    )
    _check(spec, path)
    return spec


def _part(name: str, variant: str, path: Path, resolved: dict[str, BabyTaskSpec]) -> BabyTaskSpec:
    where = "mixture" if variant == BASE else f"variants.{variant}.mixture"
    part = resolved.get(name)
    if part is None:
        raise SpecError(
            path,
            f"mixture part {name!r} is not a variant without a mixture",
            key=where,
            choices=sorted(resolved),
        )
    return part


def _check(spec: BabyTaskSpec, path: Path) -> None:
    """Layout checks pydantic cannot express; one-line errors naming the key."""
    where = f"variants.{spec.variant}" if spec.variant != BASE else None
    if spec.parts and len({part.room_size for part in spec.parts}) > 1:
        raise SpecError(path, "the parts of a mixture must share one room size", key=where or "mixture")
    if spec.parts:
        return  # each part was checked on its own
    interior = (spec.room_size - 2) ** 2
    if spec.num_objects + (spec.pairs.count if spec.pairs else 0) + 1 > interior:
        raise SpecError(
            path,
            f"{spec.num_objects} objects do not fit a {spec.room_size}x{spec.room_size} room",
            key=where or "objects",
        )
    verb = spec.mission.verb
    if verb in ("goto", "pickup") and not spec.objects:
        raise SpecError(path, f"verb {verb} needs interior objects", key="objects")
    if verb == "open" and not (spec.doors.count or spec.pairs):
        raise SpecError(path, "verb open needs doors or pairs", key="doors")
    if spec.pairs and spec.pairs.count > len(COLORS):
        raise SpecError(path, f"at most {len(COLORS)} pairs (distinct colours)", key="pairs.count")


def parse_task_file(path: str | Path) -> tuple[BabyTaskSpec, ...]:
    """Every variant of one BabyAI task file (base first); :class:`SpecError` on any problem."""
    path = Path(path)
    data, lines = load_yaml(path)
    model = validate_model(TaskModel, data, path, lines)
    if model.key != path.stem:
        raise SpecError(
            path,
            f"key {model.key!r} must equal the file stem {path.stem!r}",
            key="key",
            line=lines.line(("key",)),
        )
    names = (BASE, *model.variants)
    plain = [v for v in names if not (model.mixture if v == BASE else model.variants[v].mixture)]
    resolved: dict[str, BabyTaskSpec] = {}
    for variant in plain + [v for v in names if v not in plain]:  # mixtures after the parts they name
        resolved[variant] = _resolve(model, variant, path, resolved if variant not in plain else {})
    return tuple(resolved[v] for v in names)


@cache
def _variants(key: str) -> tuple[BabyTaskSpec, ...]:
    path = babyai_dir() / f"{key}.yaml"
    if not path.is_file():
        raise SpecError(babyai_dir(), f"unknown BabyAI task {key!r}", choices=task_keys())
    return parse_task_file(path)


def load_babyai_task(key: str, variant: str = BASE) -> BabyTaskSpec:
    """The resolved (task, variant); :class:`SpecError` names the valid keys or variants."""
    for spec in _variants(key):
        if spec.variant == variant:
            return spec
    raise SpecError(
        babyai_dir() / f"{key}.yaml",
        f"unknown variant {variant!r}",
        key="variants",
        choices=[s.variant for s in _variants(key)],
    )


def all_babyai_specs() -> list[BabyTaskSpec]:
    """Every (task, variant) of the BabyAI suite."""
    return [spec for key in task_keys() for spec in _variants(key)]


def variant_names(key: str) -> list[str]:
    """The variants of a BabyAI task, base first (the suite loader's registry interface)."""
    return [spec.variant for spec in _variants(key)]


load_task = load_babyai_task
"""The suite loader's registry interface: ``load_task(key, variant)``."""
