"""Cross-reference checks of a task file: formulas, init atoms, object counts and footprint overrides.

Each check raises :class:`SpecError` with the file, key, line and the valid choices; ``spec.task`` calls them
while it resolves a variant.
"""

from __future__ import annotations

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.relations import relation_problem, variable_types
from minibehavior_abil.spec.vocabulary import ABILITIES, PREDICATE_ARITY
from minibehavior_abil.spec.yamlio import LineMap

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
    every placement is possible for the categories it names (``spec.relations``).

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
    inner = expr.item if negated else expr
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
