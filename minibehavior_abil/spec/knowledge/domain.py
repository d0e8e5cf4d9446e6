"""The shared knowledge domain (``knowledge/_domain.yaml``): predicate signatures and operator schemas.

This module reads the file and checks the predicates against the suite's vocabulary; each operator (a
STRIPS-like schema with an ``execute`` recipe for the expert) is built and checked by
:mod:`minibehavior_abil.spec.knowledge.operators`. Format: docs/knowledge.md.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import knowledge_dir
from minibehavior_abil.spec.knowledge.operators import (
    EFFECT_KINDS,
    FACE_MODES,
    Execute,
    OperatorModel,
    OperatorSchema,
    build_operator,
    check_atom,
    domain_error,
    type_accepts,
)
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN, Symbols, domain_keys, load_symbols
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

# The operator records were defined here before operators.py: they stay importable from this module.
__all__ = [
    "EFFECT_KINDS",
    "FACE_MODES",
    "Domain",
    "Execute",
    "OperatorSchema",
    "check_atom",
    "load_domain",
    "parse_domain_file",
    "type_accepts",
]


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
