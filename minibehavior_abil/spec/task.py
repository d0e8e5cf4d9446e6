"""Task specs (``tasks/<key>.yaml``): one household task with its variants, validated strictly."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import task_file
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog, ObjectCategory, load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.gym_ids import BASE, camel_name, gym_id, task_files
from minibehavior_abil.spec.task_checks import (
    check_footprints,
    check_formula,
    check_init_atom,
    parse_formula,
    resolve_objects,
)
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import INIT_PREDICATES
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

Footprint = tuple[int, int]


class _RoomModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    size: int = Field(ge=4, le=32)
    rows: int = Field(default=1, ge=1, le=4)
    cols: int = Field(default=1, ge=1, le=4)


class _VariantModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    description: str = ""
    objects: dict[str, int] = Field(default_factory=dict)
    init: list[str] | None = None
    init_add: list[str] = Field(default_factory=list)
    goal: str | None = None
    room: _RoomModel | None = None
    max_steps: int | None = Field(default=None, ge=1)
    footprints: dict[str, Footprint] = Field(default_factory=dict)


class _TaskModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    key: str
    version: int = Field(ge=0)
    name: str | None = None
    description: str
    bddl: str = ""
    changes: str = ""
    room: _RoomModel
    max_steps: int = Field(ge=1)
    objects: dict[str, int] = Field(min_length=1)
    init: list[str] = Field(default_factory=list)
    goal: str
    footprints: dict[str, Footprint] = Field(default_factory=dict)
    variants: dict[str, _VariantModel] = Field(default_factory=dict)


@dataclass(frozen=True)
class TaskSpec:
    """One resolved (task, variant): everything the environment needs, immutable."""

    key: str
    variant: str
    version: int
    name: str
    description: str
    changes: str
    room_size: int
    rows: int
    cols: int
    max_steps: int
    objects: tuple[tuple[str, int], ...]
    init: tuple[logic.Expr, ...]
    goal: logic.Expr
    goal_text: str
    path: str
    variants: tuple[str, ...] = field(default=())
    footprints: tuple[tuple[str, Footprint], ...] = field(default=())

    @property
    def width(self) -> int:
        """Grid width in cells, walls included (rooms share walls)."""
        return (self.room_size - 1) * self.cols + 1

    @property
    def height(self) -> int:
        """Grid height in cells, walls included."""
        return (self.room_size - 1) * self.rows + 1

    @property
    def gym_id(self) -> str:
        """The gymnasium id, e.g. ``MiniBehavior/OpeningPackages-N3-v0``."""
        return gym_id(self.key, self.variant, self.version, self.name)

    def instances(self) -> list[tuple[str, str]]:
        """``(name, category)`` for every object, in observation row order."""
        return [(f"{cat}_{i}", cat) for cat, count in self.objects for i in range(count)]

    def objects_by_category(self) -> dict[str, list[str]]:
        """Category -> instance names."""
        return {cat: [f"{cat}_{i}" for i in range(count)] for cat, count in self.objects}

    def category(self, name: str, catalog: Catalog) -> ObjectCategory:
        """The catalog category ``name`` with this task's footprint override applied (if it has one)."""
        base = catalog[name]
        size = dict(self.footprints).get(name)
        return base if size is None else replace(base, footprint=size)

    def grounded_goal(self) -> logic.Expr:
        """The goal with every quantifier expanded over this variant's instances."""
        return logic.ground(self.goal, self.objects_by_category())


def resolve_variant(model: _TaskModel, variant: str, catalog: Catalog, file: str, lines: LineMap) -> TaskSpec:
    """Apply a variant's overrides to the base task and validate every cross-reference."""
    if variant != BASE and variant not in model.variants:
        raise SpecError(file, f"unknown variant {variant!r}", key="variants", choices=[BASE, *model.variants])
    over = model.variants.get(variant, _VariantModel())
    vpath = ("variants", variant) if variant != BASE else ()
    objects_key = f"variants.{variant}.objects" if vpath else "objects"
    objects = resolve_objects(
        model.objects, over.objects, catalog, (file, objects_key, lines, (*vpath, "objects"))
    )
    footprints = {**model.footprints, **over.footprints}
    check_footprints(model.footprints, objects, catalog, (file, lines, ("footprints",)))
    check_footprints(over.footprints, objects, catalog, (file, lines, (*vpath, "footprints")))
    by_category = {cat: [f"{cat}_{i}" for i in range(n)] for cat, n in objects.items()}
    init = tuple(_init_atoms(model, over, vpath, by_category, catalog, file, lines))
    goal_text = over.goal or model.goal
    goal_path = (*vpath, "goal") if over.goal else ("goal",)
    goal = parse_formula(goal_text, file, "goal", lines, goal_path)
    check_formula(goal, by_category, catalog, (file, "goal", lines.line(goal_path)))
    room = over.room or model.room
    return TaskSpec(
        key=model.key,
        variant=variant,
        version=model.version,
        name=model.name or camel_name(model.key),
        description=over.description or model.description,
        changes=model.changes,
        room_size=room.size,
        rows=room.rows,
        cols=room.cols,
        max_steps=over.max_steps or model.max_steps,
        objects=tuple(objects.items()),
        init=init,
        goal=goal,
        goal_text=goal_text,
        path=file,
        variants=(BASE, *model.variants),
        footprints=tuple(sorted(footprints.items())),
    )


def _init_atoms(
    model: _TaskModel,
    over: _VariantModel,
    vpath: tuple[str, ...],
    by_category: dict[str, list[str]],
    catalog: Catalog,
    file: str,
    lines: LineMap,
) -> list[logic.Expr]:
    """The variant's init entries (``init`` replaces the base list, ``init_add`` extends it), checked."""
    if over.init is None:
        texts = [(t, ("init", i)) for i, t in enumerate(model.init)]
    else:
        texts = [(t, (*vpath, "init", i)) for i, t in enumerate(over.init)]
    texts += [(t, (*vpath, "init_add", i)) for i, t in enumerate(over.init_add)]
    out = []
    for text, path in texts:
        key = ".".join(str(p) for p in path)
        expr = parse_formula(text, file, key, lines, path)
        check_init_atom(expr, file, key, lines.line(path))
        check_formula(expr, by_category, catalog, (file, key, lines.line(path)), INIT_PREDICATES, True)
        out.append(expr)
    return out


def parse_task_file(
    path: str | Path, text: str | None = None, catalog: Catalog | None = None
) -> list[TaskSpec]:
    """Parse a task file and resolve every variant (validation of the whole file)."""
    catalog = catalog or load_catalog()
    data, lines = load_yaml(path, text)
    model = validate_model(_TaskModel, data, path, lines)
    stem = Path(path).stem
    if text is None and model.key != stem:
        raise SpecError(
            path, f"key {model.key!r} must equal the file name {stem!r}", key="key", line=lines.line(("key",))
        )
    if BASE in model.variants:
        line = lines.line(("variants", "base"))
        raise SpecError(path, "'base' is implied; do not declare it", key="variants.base", line=line)
    return [resolve_variant(model, v, catalog, str(path), lines) for v in (BASE, *model.variants)]


def task_keys() -> list[str]:
    """Every task key, sorted."""
    return [p.stem for p in task_files()]


@lru_cache(maxsize=64)
def _load_all_variants(key: str) -> tuple[TaskSpec, ...]:
    path = task_file(key)
    if not path.is_file():
        raise SpecError(path, f"unknown task {key!r}", choices=task_keys())
    return tuple(parse_task_file(path))


def load_task(key: str, variant: str = BASE) -> TaskSpec:
    """The resolved spec of ``(key, variant)``.

    >>> load_task("installing_a_printer").gym_id
    'MiniBehavior/InstallingAPrinter-v0'
    """
    for spec in _load_all_variants(key):
        if spec.variant == variant:
            return spec
    choices = [s.variant for s in _load_all_variants(key)]
    raise SpecError(task_file(key), f"unknown variant {variant!r}", key="variants", choices=choices)


def variant_names(key: str) -> list[str]:
    """``["base", ...]`` for a task."""
    return [s.variant for s in _load_all_variants(key)]


def all_specs() -> list[TaskSpec]:
    """Every (task, variant) in the registry, sorted by key then variant order in the file."""
    return [spec for key in task_keys() for spec in _load_all_variants(key)]
