"""Task specs (``tasks/<key>.yaml``): one household task with its variants, validated strictly."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog, load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.relations import relation_problem
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import ABILITIES, INIT_PREDICATES, PREDICATE_ARITY
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

BASE = "base"
DERIVED_STATES = ("frozen",)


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

    def grounded_goal(self) -> logic.Expr:
        """The goal with every quantifier expanded over this variant's instances."""
        return logic.ground(self.goal, self.objects_by_category())


def camel_name(key: str) -> str:
    """``installing_a_printer`` -> ``InstallingAPrinter``."""
    return "".join(part[:1].upper() + part[1:] for part in key.split("_"))


def gym_id(key: str, variant: str = BASE, version: int = 0, name: str | None = None) -> str:
    """``MiniBehavior/<Name>[-<Variant>]-v<version>``."""
    suffix = "" if variant == BASE else "-" + camel_name(variant)
    return f"MiniBehavior/{name or camel_name(key)}{suffix}-v{version}"


# ----------------------------------------------------------------------------------------------- checks
def _parse(text: str, file: str, key: str, lines: LineMap, path: tuple) -> logic.Expr:
    try:
        return logic.parse(text)
    except logic.LogicError as exc:
        raise SpecError(
            file, f"malformed s-expression {text!r}: {exc}", key=key, line=lines.line(path)
        ) from None


def _check_formula(
    expr: logic.Expr,
    spec_objects: dict[str, list[str]],
    catalog: Catalog,
    where: tuple[str, str, int | None],
    allowed_predicates: tuple[str, ...] | None = None,
    category_args: bool = False,
) -> None:
    file, key, line = where
    names = {n for group in spec_objects.values() for n in group}
    for category in logic.quantified_types(expr):
        if category not in spec_objects:
            raise SpecError(file, f"quantifier over {category!r}, which this task has no instance of",
                            key=key, line=line, choices=spec_objects)  # fmt: skip
    bound = _bound_variables(expr)
    for atom in logic.iter_atoms(expr):
        predicates = allowed_predicates or tuple(PREDICATE_ARITY)
        if atom.pred not in predicates:
            raise SpecError(file, f"unknown predicate {atom.pred!r}", key=key, line=line, choices=predicates)
        arity = 2 if atom.pred == "inroom" else PREDICATE_ARITY[atom.pred]
        if len(atom.args) != arity:
            raise SpecError(file, f"({atom.pred} ...) takes {arity} argument(s), got {len(atom.args)}",
                            key=key, line=line)  # fmt: skip
        for position, arg in enumerate(atom.args):
            if arg.startswith("?"):
                if arg not in bound:
                    raise SpecError(file, f"variable {arg} is not bound by a quantifier", key=key, line=line)
            elif atom.pred == "inroom" and position == 1:
                if not arg.isdigit():
                    raise SpecError(file, f"(inroom x i) needs a room index, got {arg!r}", key=key, line=line)
            elif arg not in names and not (category_args and position == 1 and arg in spec_objects):
                choices = sorted(names | (set(spec_objects) if category_args and position == 1 else set()))
                raise SpecError(file, f"unknown object {arg!r}", key=key, line=line, choices=choices)
    relation = relation_problem(expr, spec_objects, catalog)
    if relation is not None:
        raise SpecError(file, relation[0], key=key, line=line, choices=relation[1])


def _bound_variables(expr: logic.Expr) -> set[str]:
    out: set[str] = set()
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, logic.Exists | logic.Forall):
            out.add(node.var)
            stack.append(node.body)
        elif isinstance(node, logic.Not):
            stack.append(node.item)
        elif isinstance(node, logic.And | logic.Or):
            stack.extend(node.items)
        elif isinstance(node, logic.Imply):
            stack.extend((node.premise, node.conclusion))
    return out


def _resolve_objects(base: dict[str, int], override: dict[str, int], catalog: Catalog, file: str,
                     key: str, lines: LineMap, path: tuple) -> dict[str, int]:  # fmt: skip
    objects = dict(base)
    for category, count in override.items():
        objects[category] = count
    for category, count in objects.items():
        if category not in catalog:
            raise SpecError(file, f"unknown category {category!r}", key=f"{key}.{category}",
                            line=lines.line((*path, category)), choices=catalog.names())  # fmt: skip
        if not 0 <= count <= 12:
            raise SpecError(file, f"object count must be between 0 and 12, got {count}",
                            key=f"{key}.{category}", line=lines.line((*path, category)))  # fmt: skip
    return {c: n for c, n in objects.items() if n > 0}


def _check_init_atom(expr: logic.Expr, file: str, key: str, line: int | None) -> None:
    body = expr
    while isinstance(body, logic.Forall):
        body = body.body
    negated = isinstance(body, logic.Not)
    inner = body.item if negated else body
    if not isinstance(inner, logic.Atom):
        raise SpecError(
            file, "an init entry is one atom, (not atom) or (forall (?x - c) atom)", key=key, line=line
        )
    if inner.pred in DERIVED_STATES:
        raise SpecError(file, f"{inner.pred!r} is derived by the simulator (inside a cold source); it cannot be set in init",
                        key=key, line=line)  # fmt: skip
    if negated and inner.pred not in ABILITIES:
        raise SpecError(
            file, f"only ability states can be negated in init, not {inner.pred!r}", key=key, line=line
        )


def resolve_variant(model: _TaskModel, variant: str, catalog: Catalog, file: str, lines: LineMap) -> TaskSpec:
    """Apply a variant's overrides to the base task and validate every cross-reference."""
    if variant != BASE and variant not in model.variants:
        raise SpecError(file, f"unknown variant {variant!r}", key="variants", choices=[BASE, *model.variants])
    over = model.variants.get(variant, _VariantModel())
    vpath = ("variants", variant) if variant != BASE else ()
    objects = _resolve_objects(model.objects, over.objects, catalog, file,
                               f"{'variants.' + variant + '.' if vpath else ''}objects", lines, (*vpath, "objects"))  # fmt: skip
    by_category = {cat: [f"{cat}_{i}" for i in range(n)] for cat, n in objects.items()}
    init_texts = [(t, ("init", i)) for i, t in enumerate(model.init)] if over.init is None else [
        (t, (*vpath, "init", i)) for i, t in enumerate(over.init)]  # fmt: skip
    init_texts += [(t, (*vpath, "init_add", i)) for i, t in enumerate(over.init_add)]
    init = []
    for text, path in init_texts:
        key = ".".join(str(p) for p in path)
        expr = _parse(text, file, key, lines, path)
        _check_init_atom(expr, file, key, lines.line(path))
        _check_formula(expr, by_category, catalog, (file, key, lines.line(path)), INIT_PREDICATES, True)
        init.append(expr)
    goal_text = over.goal or model.goal
    goal_path = (*vpath, "goal") if over.goal else ("goal",)
    goal = _parse(goal_text, file, "goal", lines, goal_path)
    _check_formula(goal, by_category, catalog, (file, "goal", lines.line(goal_path)))
    room = over.room or model.room
    return TaskSpec(
        key=model.key, variant=variant, version=model.version, name=model.name or camel_name(model.key),
        description=over.description or model.description, changes=model.changes, room_size=room.size,
        rows=room.rows, cols=room.cols, max_steps=over.max_steps or model.max_steps,
        objects=tuple(objects.items()), init=tuple(init), goal=goal, goal_text=goal_text, path=file,
        variants=(BASE, *model.variants),
    )  # fmt: skip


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
        raise SpecError(path, "'base' is implied; do not declare it", key="variants.base",
                        line=lines.line(("variants", "base")))  # fmt: skip
    return [resolve_variant(model, v, catalog, str(path), lines) for v in (BASE, *model.variants)]


def task_files() -> list[Path]:
    """Every task YAML (files starting with ``_`` are shared vocabulary, not tasks)."""
    return sorted(p for p in tasks_dir().glob("*.yaml") if not p.name.startswith("_"))


def task_keys() -> list[str]:
    """Every task key, sorted."""
    return [p.stem for p in task_files()]


@lru_cache(maxsize=64)
def _load_all_variants(key: str) -> tuple[TaskSpec, ...]:
    path = tasks_dir() / f"{key}.yaml"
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
    raise SpecError(tasks_dir() / f"{key}.yaml", f"unknown variant {variant!r}", key="variants",
                    choices=[s.variant for s in _load_all_variants(key)])  # fmt: skip


def variant_names(key: str) -> list[str]:
    """``["base", ...]`` for a task."""
    return [s.variant for s in _load_all_variants(key)]


def all_specs() -> list[TaskSpec]:
    """Every (task, variant) in the registry, sorted by key then variant order in the file."""
    return [spec for key in task_keys() for spec in _load_all_variants(key)]
