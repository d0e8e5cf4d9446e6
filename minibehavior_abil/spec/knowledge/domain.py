"""The shared knowledge domain (``knowledge/_domain.yaml``): predicate signatures and operator schemas.

The file's predicates are checked against the suite's vocabulary. An operator is a STRIPS-like schema over typed
parameters: a precondition (a formula), ``add`` and ``del`` atom lists, the primitive ``actions`` its behaviour
policy may use, the ``effect_actions`` that complete it (the step at which its effects appear) and an
``execute`` recipe that the generic expert interprets: face a cell (``face: ?x`` or
``face_free_floor_next_to: ?q``), then emit one effect primitive (``then: pickup``, ``drop_on``, ``drop_in``,
``open``, ...; see :data:`EFFECT_KINDS`); :func:`build_operator` builds and checks one. Format: docs/knowledge.md.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import knowledge_dir
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN, Symbols, domain_keys, load_symbols
from minibehavior_abil.spec.knowledge.syntax import (
    Param,
    SyntaxProblem,
    is_wildcard,
    parse_atoms,
    parse_formula,
    parse_params,
)
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import ACTION_INDEX, ACTION_NAMES, NAVIGATION
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

__all__ = [
    "Domain",
    "EFFECT_KINDS",
    "Execute",
    "FACE_MODES",
    "OperatorSchema",
    "check_atom",
    "load_domain",
    "parse_domain_file",
    "type_accepts",
]


#: ``execute.then`` kinds and the primitives each may emit (the expert picks one from the world's state).
EFFECT_KINDS: dict[str, tuple[str, ...]] = {
    "pickup": ("pickup_0", "pickup_1", "pickup_2"),
    "drop_on": ("drop_0", "drop_1", "drop_2"),
    "drop_under": ("drop_0", "drop_1"),
    "drop_in": ("drop_in",),
    "drop_0": ("drop_0",),
    "open": ("open",),
    "close": ("close",),
    "toggle": ("toggle",),
    "slice": ("slice",),
    "cook": ("cook",),
    "arrive": ("left", "right", "forward"),
}
#: ``execute`` face modes: the cells of the object, the free floor cells next to it, arriving in front of it
#: (the effect appears with the move that makes the agent face it: going to an object), or the free cell ahead
#: of the agent (dropping the carried object wherever it stands).
FACE_MODES: tuple[str, ...] = ("face", "face_free_floor_next_to", "reach", "free_cell_ahead")


class _ExecuteModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    face: str | None = None
    face_free_floor_next_to: str | None = None
    reach: str | None = None
    free_cell_ahead: str | None = None
    then: str


class OperatorModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    description: str = ""
    parameters: str
    actions: list[str] = Field(min_length=1)
    effect_actions: list[str] = Field(min_length=1)
    execute: _ExecuteModel
    pre: str | None = None
    add: str | list[str] | None = None
    del_: str | list[str] | None = Field(default=None, alias="del")


@dataclass(frozen=True)
class Execute:
    """How the expert realises an operator: face ``var`` (in ``mode``), then emit a ``then`` primitive."""

    mode: str
    var: str
    then: str


@dataclass(frozen=True)
class OperatorSchema:
    """One operator of the domain (lifted over its typed ``parameters``)."""

    name: str
    parameters: tuple[Param, ...]
    actions: tuple[str, ...]
    effect_actions: tuple[str, ...]
    execute: Execute
    pre: logic.Expr | None
    add: tuple[logic.Atom, ...]
    delete: tuple[logic.Atom, ...]
    description: str = ""


def domain_error(file: Path, lines: LineMap, path: tuple, message: str, choices=None) -> SpecError:
    """The error at the key ``path`` of the domain file ``file`` (its line looked up in ``lines``)."""
    key = ".".join(str(p) for p in path)
    return SpecError(file, message, key=key, line=lines.line(path), choices=choices)


def type_accepts(declared: str, actual: str) -> bool:
    """Whether an argument of type ``actual`` (item, furniture, ...) fits a slot of type ``declared``."""
    return declared == "object" or declared == actual


def check_atom(
    atom: logic.Atom, signatures: dict[str, tuple[str, ...]], types: dict[str, str], wildcards: bool
) -> str | None:
    """Why ``atom`` does not fit the signatures given variable types (``None`` if it does)."""
    if atom.pred not in signatures:
        return f"unknown predicate {atom.pred!r}"
    expected = signatures[atom.pred]
    if len(atom.args) != len(expected):
        return f"({atom.pred} ...) takes {len(expected)} argument(s), got {len(atom.args)}"
    for arg, slot in zip(atom.args, expected, strict=True):
        if wildcards and is_wildcard(arg):
            continue
        if arg not in types:
            return f"variable {arg} of ({atom.pred} ...) is not a parameter"
        if not type_accepts(slot, types[arg]):
            return f"{arg} is of type {types[arg]}, but ({atom.pred} ...) expects {slot} there"
    return None


def build_operator(
    name: str, op: OperatorModel, signatures: dict, arg_types: Sequence[str], file: Path, lines: LineMap
) -> OperatorSchema:
    """The schema of operator ``name`` of a domain file, checked against the predicate ``signatures``."""
    where = ("operators", name)
    try:
        params = parse_params(op.parameters)
        pre = parse_formula(op.pre)
        add, delete = parse_atoms(op.add), parse_atoms(op.del_)
    except SyntaxProblem as exc:
        raise domain_error(file, lines, where, str(exc)) from None
    types = _param_types(params, arg_types, file, lines, where)
    _check_effects(add, delete, pre, signatures, types, file, lines, where)
    _check_actions(op, file, lines, where)
    return OperatorSchema(
        name,
        params,
        tuple(op.actions),
        tuple(op.effect_actions),
        _build_execute(op, types, file, lines, where),
        pre,
        add,
        delete,
        op.description,
    )


def _param_types(
    params: Sequence[Param], arg_types: Sequence[str], file: Path, lines: LineMap, where: tuple
) -> dict[str, str]:
    """``variable -> type`` of an operator's parameters (one of the suite's argument types each)."""
    types: dict[str, str] = {}
    for var, kinds in params:
        if len(kinds) != 1 or kinds[0] not in arg_types:
            message = f"{var}: type must be one of {', '.join(arg_types)}"
            raise domain_error(file, lines, (*where, "parameters"), message)
        types[var] = kinds[0]
    return types


def _check_effects(
    add: Sequence,
    delete: Sequence,
    pre: Any,
    signatures: dict,
    types: dict,
    file: Path,
    lines: LineMap,
    where: tuple,
) -> None:
    """Every atom of ``add``, ``del`` (wildcards allowed) and ``pre`` names a known predicate and parameters."""
    for field, atoms, wild in (("add", add, False), ("del", delete, True)):
        for atom in atoms:
            problem = check_atom(atom, signatures, types, wild)
            if problem:
                choices = signatures if "predicate" in problem else None
                raise domain_error(file, lines, (*where, field), problem, choices)
    if pre is not None:
        for atom in logic.iter_atoms(pre):
            problem = check_atom(atom, signatures, types, False)
            if problem:
                raise domain_error(file, lines, (*where, "pre"), problem)


def _check_actions(op: OperatorModel, file: Path, lines: LineMap, where: tuple) -> None:
    """Known actions; navigation always allowed; effect actions a subset of the actions."""
    for field, names in (("actions", op.actions), ("effect_actions", op.effect_actions)):
        for action in names:
            if action not in ACTION_INDEX:
                raise domain_error(file, lines, (*where, field), f"unknown action {action!r}", ACTION_NAMES)
    if not set(NAVIGATION) <= set(op.actions):
        message = "every operator may navigate: include left, right, forward"
        raise domain_error(file, lines, (*where, "actions"), message)
    extra = sorted(set(op.effect_actions) - set(op.actions))
    if extra:
        message = f"effect action(s) {', '.join(extra)} not in actions"
        raise domain_error(file, lines, (*where, "effect_actions"), message)


def _build_execute(
    op: OperatorModel, types: dict[str, str], file: Path, lines: LineMap, where: tuple
) -> Execute:
    ex = op.execute
    modes = [(m, getattr(ex, m)) for m in FACE_MODES if getattr(ex, m) is not None]
    if len(modes) != 1:
        raise domain_error(file, lines, (*where, "execute"), f"give exactly one of {', '.join(FACE_MODES)}")
    mode, var = modes[0]
    if var not in types:
        raise domain_error(file, lines, (*where, "execute", mode), f"{var!r} is not a parameter", types)
    if ex.then not in EFFECT_KINDS:
        raise domain_error(
            file, lines, (*where, "execute", "then"), f"unknown effect kind {ex.then!r}", EFFECT_KINDS
        )
    if not set(EFFECT_KINDS[ex.then]) & set(op.effect_actions):
        raise domain_error(
            file,
            lines,
            (*where, "execute", "then"),
            f"{ex.then} emits {', '.join(EFFECT_KINDS[ex.then])}, none of which is an effect action",
        )
    return Execute(mode, var, ex.then)


class _DomainModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    description: str = ""
    domain: str = DEFAULT_DOMAIN
    predicates: dict[str, list[str]]
    static: dict[str, float] = Field(default_factory=dict)
    operators: dict[str, OperatorModel] = Field(min_length=1)


@dataclass(frozen=True)
class Domain:
    """Predicate signatures (name -> argument types), operator schemas and the suite's :class:`Symbols`.

    ``static`` maps predicates whose atoms hold for a whole episode (what the mission describes) to
    abduction's prior cost of each true atom: with no evidence either way, such an atom is taken to be false.
    """

    path: str
    predicates: dict[str, tuple[str, ...]]
    operators: dict[str, OperatorSchema]
    symbols: Symbols = dataclasses.field(repr=False, compare=False, default=None)  # type: ignore[assignment]
    static: dict[str, float] = dataclasses.field(default_factory=dict)


def _check_predicates(
    model: _DomainModel, symbols: Symbols, file: Path, lines: LineMap
) -> dict[str, tuple[str, ...]]:
    vocabulary = symbols.predicate_arity
    missing = sorted(set(vocabulary) - set(model.predicates))
    if missing:
        raise domain_error(
            file, lines, ("predicates",), f"missing predicate(s) of the vocabulary: {', '.join(missing)}"
        )
    out = {}
    for name, types in model.predicates.items():
        where = ("predicates", name)
        if name not in vocabulary:
            raise domain_error(file, lines, where, f"unknown predicate {name!r}", vocabulary)
        if len(types) != vocabulary[name]:
            raise domain_error(
                file, lines, where, f"{name} takes {vocabulary[name]} argument(s), got {len(types)}"
            )
        for t in types:
            if t not in symbols.arg_types:
                raise domain_error(file, lines, where, f"unknown argument type {t!r}", symbols.arg_types)
        out[name] = tuple(types)
    for name in model.static:
        if name not in out:
            raise domain_error(file, lines, ("static", name), f"unknown predicate {name!r}", out)
    return out


def parse_domain_file(path: str | Path, text: str | None = None, catalog: Any = None) -> Domain:
    """Parse and validate a domain file (or ``text`` standing for it); ``catalog`` goes to its symbols."""
    path = Path(path)
    data, lines = load_yaml(path, text)
    model = validate_model(_DomainModel, data, path, lines)
    try:
        symbols = load_symbols(model.domain, catalog)
    except KeyError:
        raise domain_error(
            path, lines, ("domain",), f"unknown domain {model.domain!r}", domain_keys()
        ) from None
    signatures = _check_predicates(model, symbols, path, lines)
    operators = {
        name: build_operator(name, op, signatures, symbols.arg_types, path, lines)
        for name, op in model.operators.items()
    }
    return Domain(str(path), signatures, operators, symbols, dict(model.static))


@lru_cache(maxsize=8)
def load_domain(path: str | None = None) -> Domain:
    """Load a domain file, by default ``knowledge/_domain.yaml`` (cached)."""
    return parse_domain_file(Path(path) if path else knowledge_dir() / "_domain.yaml")
