"""Task specs (``tasks/<key>.yaml``): one household task with its variants, validated strictly.

Resolving a variant runs the file's cross-reference checks: formulas, init atoms, object counts and footprint
overrides, each raising :class:`SpecError` with the file, key, line and the valid choices. Among them, the
spatial atoms of a task's init and goal must be possible for the categories they name: ``(inside x f)`` needs
a furniture with ``contain_levels``, ``(under x f)`` one that leaves a level free below it, and only items are
ever inside, on top of or under something (docs/architecture.md section 1); without this check such a goal
only shows up as a sampler that finds no layout ("some object cannot be reached").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import task_file
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog, ObjectCategory, load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.gym_ids import BASE, camel_name, gym_id, task_files
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import ABILITIES, INIT_PREDICATES, PREDICATE_ARITY
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

PLACEMENTS = ("ontop", "inside", "under")


def variable_types(expr: logic.Expr) -> dict[str, tuple[str, ...]]:
    """Quantified variable -> the categories it ranges over."""
    out: dict[str, tuple[str, ...]] = {}
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, logic.Exists | logic.Forall | logic.ForN):
            out[node.var] = node.types
            stack.append(node.body)
        elif isinstance(node, logic.Not):
            stack.append(node.item)
        elif isinstance(node, logic.And | logic.Or | logic.Exactly):
            stack.extend(node.items)
        elif isinstance(node, logic.Imply):
            stack.extend((node.premise, node.conclusion))
    return out


def _categories(arg: str, by_category: Mapping[str, Sequence[str]], variables: dict) -> tuple[str, ...]:
    """The categories an argument can stand for: a variable's types, a category, or an instance's category."""
    if arg.startswith("?"):
        return tuple(variables.get(arg, ()))
    if arg in by_category:
        return (arg,)
    return tuple(cat for cat, names in by_category.items() if arg in names)


def _target_problem(pred: str, category: ObjectCategory) -> str | None:
    if pred == "inside" and not category.contain_levels:
        return f"{category.name} cannot contain anything (its catalog entry has no contain_levels)"
    if pred == "under" and (not category.furniture or category.bottom_level == 0):
        return f"nothing fits under {category.name} (it leaves no level free below it)"
    return None


def relation_problem(
    expr: logic.Expr, by_category: Mapping[str, Sequence[str]], catalog: Catalog
) -> tuple[str, list[str] | None] | None:
    """The first impossible placement atom in ``expr`` as ``(message, valid choices)``, or ``None``.

    Args:
        expr: an init entry or a goal (lifted or ground); names are already known to resolve.
        by_category: the task's instances per category.
        catalog: the object catalog.
    """
    variables = variable_types(expr)
    for atom in logic.iter_atoms(expr):
        if atom.pred not in PLACEMENTS or len(atom.args) != 2:
            continue
        shown = f"({atom.pred} {' '.join(atom.args)})"
        for category in _categories(atom.args[0], by_category, variables):
            if category in catalog and catalog[category].furniture:
                return f"{shown}: {category} is furniture; only items are {atom.pred} something", None
        for category in _categories(atom.args[1], by_category, variables):
            problem = category in catalog and _target_problem(atom.pred, catalog[category])
            if problem:
                able = [c for c in by_category if c in catalog and not _target_problem(atom.pred, catalog[c])]
                return f"{shown}: {problem}", able
    return None


DERIVED_STATES = ("frozen",)
MAX_COUNT = 12
MAX_SIDE = 5
Where = tuple[str, str, int | None]
"""(file, key, line) of the formula being checked."""


def parse_formula(text: str, file: str, key: str, lines: LineMap, path: tuple) -> logic.Expr:
    """Parse ``text`` or raise a one-line error naming the key and line."""
    try:
        return logic.parse(text)
    except logic.LogicError as exc:
        raise SpecError(
            file, f"malformed s-expression {text!r}: {exc}", key=key, line=lines.line(path)
        ) from None


def check_formula(
    expr: logic.Expr,
    spec_objects: dict[str, list[str]],
    catalog: Catalog,
    where: Where,
    allowed_predicates: tuple[str, ...] | None = None,
    category_args: bool = False,
) -> None:
    """Quantified categories exist, predicates and arities are known, every argument names an object, and
    every placement is possible for the categories it names (:func:`relation_problem`).

    ``category_args``: the second argument may be a category (init placements: any free instance of it).
    """
    file, key, line = where
    for category in logic.quantified_types(expr):
        if category not in spec_objects:
            raise SpecError(
                file,
                f"quantifier over {category!r}, which this task has no instance of",
                key=key,
                line=line,
                choices=spec_objects,
            )
    bound = bound_variables(expr)
    predicates = allowed_predicates or tuple(PREDICATE_ARITY)
    for atom in logic.iter_atoms(expr):
        if atom.pred not in predicates:
            raise SpecError(file, f"unknown predicate {atom.pred!r}", key=key, line=line, choices=predicates)
        arity = 2 if atom.pred == "inroom" else PREDICATE_ARITY[atom.pred]
        if len(atom.args) != arity:
            message = f"({atom.pred} ...) takes {arity} argument(s), got {len(atom.args)}"
            raise SpecError(file, message, key=key, line=line)
        for position, arg in enumerate(atom.args):
            _check_argument(atom, position, arg, bound, spec_objects, where, category_args)
        if atom.pred in ABILITIES:
            _check_ability(atom, variable_types(expr), spec_objects, catalog, where)
    relation = relation_problem(expr, spec_objects, catalog)
    if relation is not None:
        raise SpecError(file, relation[0], key=key, line=line, choices=relation[1])


def _check_argument(
    atom: logic.Atom,
    position: int,
    arg: str,
    bound: set[str],
    spec_objects: dict[str, list[str]],
    where: Where,
    category_args: bool,
) -> None:
    file, key, line = where
    names = {n for group in spec_objects.values() for n in group}
    if arg.startswith("?"):
        if arg not in bound:
            raise SpecError(file, f"variable {arg} is not bound by a quantifier", key=key, line=line)
    elif atom.pred == "inroom" and position == 1:
        if not arg.isdigit():
            raise SpecError(file, f"(inroom x i) needs a room index, got {arg!r}", key=key, line=line)
    elif arg not in names and not (category_args and position == 1 and arg in spec_objects):
        choices = sorted(names | (set(spec_objects) if category_args and position == 1 else set()))
        raise SpecError(file, f"unknown object {arg!r}", key=key, line=line, choices=choices)


def _check_ability(
    atom: logic.Atom,
    variables: dict[str, tuple[str, ...]],
    spec_objects: dict[str, list[str]],
    catalog: Catalog,
    where: Where,
) -> None:
    """An ability atom names objects whose category has that ability in the catalog.

    Without this, ``(soaked microwave_0)`` in ``init`` silently makes a microwave soaked and a goal on it can
    never be reached (the dynamics only change the abilities a category has).
    """
    file, key, line = where
    arg = atom.args[0]
    if arg.startswith("?"):
        categories = variables.get(arg, ())
    else:
        categories = tuple(cat for cat, names in spec_objects.items() if arg in names or arg == cat)
    for category in categories:
        abilities = catalog[category].abilities
        if atom.pred not in abilities:
            message = (
                f"({atom.pred} {arg}): category {category!r} has no ability {atom.pred!r} in {catalog.path}"
            )
            message += "" if abilities else " (it has no abilities at all)"
            raise SpecError(file, message, key=key, line=line, choices=abilities)


def bound_variables(expr: logic.Expr) -> set[str]:
    """Every variable some quantifier of ``expr`` binds."""
    return set(variable_types(expr))


def resolve_objects(
    base: dict[str, int],
    override: dict[str, int],
    catalog: Catalog,
    where: tuple[str, str, LineMap, tuple],
) -> dict[str, int]:
    """The variant's object counts (``override`` replaces or adds counts); zero counts drop the category."""
    file, key, lines, path = where
    objects = {**base, **override}
    for category, count in objects.items():
        line = lines.line((*path, category))
        if category not in catalog:
            message = f"unknown category {category!r}"
            raise SpecError(file, message, key=f"{key}.{category}", line=line, choices=catalog.names())
        if not 0 <= count <= MAX_COUNT:
            message = f"object count must be between 0 and {MAX_COUNT}, got {count}"
            raise SpecError(file, message, key=f"{key}.{category}", line=line)
    return {c: n for c, n in objects.items() if n > 0}


def check_footprints(
    footprints: dict[str, tuple[int, int]],
    objects: dict[str, int],
    catalog: Catalog,
    where: tuple[str, LineMap, tuple],
) -> None:
    """A footprint override names a piece of furniture the task has, with sides of 1 to 5 cells."""
    file, lines, path = where
    furniture = sorted(c for c in objects if catalog[c].furniture)
    for category, (width, height) in footprints.items():
        key, line = f"footprints.{category}", lines.line((*path, category))
        if category not in furniture:
            message = f"a footprint override needs a piece of furniture of this task, not {category!r}"
            raise SpecError(file, message, key=key, line=line, choices=furniture)
        if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
            message = f"footprint sides must be between 1 and {MAX_SIDE} cells, got [{width}, {height}]"
            raise SpecError(file, message, key=key, line=line)


INIT_FORMS = (
    "an init entry is a literal (atom or (not atom)), a conjunction (and entry ...) or "
    "(forall (?x - category ...) entry) of init entries"
)
"""The init forms the sampler can make true: each grounds into a conjunction of literals."""


def check_init_atom(expr: logic.Expr, file: str, key: str, line: int | None) -> None:
    """An init entry grounds into settable literals: a literal, or ``and`` / ``forall`` of init entries.

    ``exists``, ``or``, ``imply`` and ``forn`` would ask the sampler to choose among layouts; they are refused
    with the forms that work.
    """
    if isinstance(expr, logic.Forall):
        check_init_atom(expr.body, file, key, line)
        return
    if isinstance(expr, logic.And):
        for item in expr.items:
            check_init_atom(item, file, key, line)
        return
    negated = isinstance(expr, logic.Not)
    inner = expr.item if isinstance(expr, logic.Not) else expr
    if not isinstance(inner, logic.Atom):
        form = logic.to_text(expr)
        raise SpecError(file, f"{INIT_FORMS}; {form!r} is not one", key=key, line=line)
    if inner.pred in DERIVED_STATES:
        message = (
            f"{inner.pred!r} is derived by the simulator (inside a cold source); it cannot be set in init"
        )
        raise SpecError(file, message, key=key, line=line)
    if negated and inner.pred not in ABILITIES:
        message = f"only ability states can be negated in init, not {inner.pred!r}"
        raise SpecError(file, message, key=key, line=line)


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
    texts: list[tuple[str, tuple[str | int, ...]]]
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
