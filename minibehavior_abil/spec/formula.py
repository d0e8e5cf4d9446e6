"""Formulas as data: the node types of BDDL-style s-expressions, their parser and their printer.

Formulas are frozen trees; :mod:`minibehavior_abil.spec.logic` grounds and evaluates them (and re-exports
everything here, so callers import from there).

>>> to_text(parse("(not (ontop book_0 shelf_0))"))
'(not (ontop book_0 shelf_0))'
"""

from __future__ import annotations

from dataclasses import dataclass

Fact = tuple[str, ...]

CONNECTIVES = ("and", "or", "not", "imply", "exists", "forall", "forn", "exactly")
EQUALS = "="
"""``(= a b)``: the two (ground) names are the same object; decided by the names, never asked of a state."""


class LogicError(ValueError):
    """A formula is malformed; the message says where and what was expected."""


@dataclass(frozen=True)
class Atom:
    """``(pred arg ...)``; arguments starting with ``?`` are variables."""

    pred: str
    args: tuple[str, ...] = ()

    def fact(self) -> Fact:
        """The atom as a fact tuple."""
        return (self.pred, *self.args)


@dataclass(frozen=True)
class Not:
    """Negation."""

    item: Expr


@dataclass(frozen=True)
class And:
    """Conjunction (true when empty)."""

    items: tuple[Expr, ...]


@dataclass(frozen=True)
class Or:
    """Disjunction (false when empty)."""

    items: tuple[Expr, ...]


@dataclass(frozen=True)
class Imply:
    """Implication ``a -> b``."""

    premise: Expr
    conclusion: Expr


@dataclass(frozen=True)
class Exists:
    """``(exists (?v - cat1 cat2) body)``: true if the body holds for some instance of the categories."""

    var: str
    types: tuple[str, ...]
    body: Expr


@dataclass(frozen=True)
class Forall:
    """``(forall (?v - cat1 cat2) body)``: true if the body holds for every instance."""

    var: str
    types: tuple[str, ...]
    body: Expr


@dataclass(frozen=True)
class ForN:
    """``(forn (n) (?v - cat1 cat2) body)``: the body holds for exactly ``n`` instances (BDDL's ``forn``)."""

    count: int
    var: str
    types: tuple[str, ...]
    body: Expr


@dataclass(frozen=True)
class Exactly:
    """``(exactly (n) f1 f2 ...)``: exactly ``n`` of the formulas hold (what a ground ``forn`` becomes)."""

    count: int
    items: tuple[Expr, ...]


Expr = Atom | Not | And | Or | Imply | Exists | Forall | ForN | Exactly


# ----------------------------------------------------------------------------------------------- parsing
def _tokenize(text: str) -> list[str]:
    return text.replace("(", " ( ").replace(")", " ) ").split()


def _read(tokens: list[str], pos: int) -> tuple[object, int]:
    if pos >= len(tokens):
        raise LogicError("unexpected end of formula: a '(' is not closed")
    token = tokens[pos]
    if token == ")":
        raise LogicError(f"unexpected ')' at token {pos + 1}")
    if token != "(":
        return token, pos + 1
    items: list[object] = []
    pos += 1
    while pos < len(tokens) and tokens[pos] != ")":
        item, pos = _read(tokens, pos)
        items.append(item)
    if pos >= len(tokens):
        raise LogicError("unexpected end of formula: a '(' is not closed")
    return items, pos + 1


def _quantifier(head: str, items: list[object]) -> Expr:
    if len(items) != 3 or not isinstance(items[1], list):
        raise LogicError(f"({head} (?var - category ...) body) expects a variable list and one body")
    decl = items[1]
    if len(decl) < 3 or decl[1] != "-" or not all(isinstance(t, str) for t in decl):
        raise LogicError(f"{head}: variable declaration must look like (?x - category), got {decl}")
    var, types = decl[0], tuple(decl[2:])
    if not isinstance(var, str) or not var.startswith("?"):
        raise LogicError(f"{head}: variable names start with '?', got {var!r}")
    body = _build(items[2])
    return Exists(var, types, body) if head == "exists" else Forall(var, types, body)


def _counting(items: list[object]) -> Expr:
    if len(items) != 4 or not isinstance(items[1], list) or len(items[1]) != 1:
        raise LogicError(
            "(forn (n) (?var - category ...) body) expects a count, a variable list and one body"
        )
    count = items[1][0]
    if not isinstance(count, str) or not count.isdigit():
        raise LogicError(f"forn: the count must be a non-negative integer, got {count!r}")
    inner = _quantifier("forall", ["forall", items[2], items[3]])
    assert isinstance(inner, Forall)
    return ForN(int(count), inner.var, inner.types, inner.body)


def _build(tree: object) -> Expr:
    if isinstance(tree, str):
        raise LogicError(f"expected a parenthesised formula, got the bare symbol {tree!r}")
    if not tree:
        raise LogicError("empty formula '()'")
    head, *rest = tree
    if not isinstance(head, str):
        raise LogicError("a formula must start with a connective or a predicate name")
    if head in ("and", "or"):
        items = tuple(_build(item) for item in rest)
        return And(items) if head == "and" else Or(items)
    if head == "not":
        if len(rest) != 1:
            raise LogicError(f"(not x) takes exactly one formula, got {len(rest)}")
        return Not(_build(rest[0]))
    if head == "imply":
        if len(rest) != 2:
            raise LogicError(f"(imply a b) takes exactly two formulas, got {len(rest)}")
        return Imply(_build(rest[0]), _build(rest[1]))
    if head in ("exists", "forall"):
        return _quantifier(head, tree)
    if head == "forn":
        return _counting(tree)
    if head == "exactly":
        if not rest or not isinstance(rest[0], list) or len(rest[0]) != 1 or not str(rest[0][0]).isdigit():
            raise LogicError("(exactly (n) formula ...) expects a count and formulas")
        return Exactly(int(rest[0][0]), tuple(_build(item) for item in rest[1:]))
    if not all(isinstance(arg, str) for arg in rest):
        raise LogicError(f"arguments of predicate {head!r} must be names or ?variables")
    return Atom(head, tuple(rest))  # type: ignore[arg-type]


def parse(text: str) -> Expr:
    """Parse one formula. Raises :class:`LogicError` with a readable message."""
    tokens = _tokenize(text)
    if not tokens:
        raise LogicError("empty formula")
    tree, pos = _read(tokens, 0)
    if pos != len(tokens):
        raise LogicError(f"unexpected text after the formula: {' '.join(tokens[pos:])!r}")
    return _build(tree)


# ----------------------------------------------------------------------------------------------- printing
def to_text(expr: Expr) -> str:
    """Print a formula back as an s-expression (``parse(to_text(e)) == e``)."""
    match expr:
        case Atom(pred, args):
            return "(" + " ".join((pred, *args)) + ")"
        case Not(item):
            return f"(not {to_text(item)})"
        case And(items):
            return "(and" + "".join(" " + to_text(i) for i in items) + ")"
        case Or(items):
            return "(or" + "".join(" " + to_text(i) for i in items) + ")"
        case Imply(a, b):
            return f"(imply {to_text(a)} {to_text(b)})"
        case Exists(var, types, body) | Forall(var, types, body):
            head = "exists" if isinstance(expr, Exists) else "forall"
            return f"({head} ({var} - {' '.join(types)}) {to_text(body)})"
        case ForN(count, var, types, body):
            return f"(forn ({count}) ({var} - {' '.join(types)}) {to_text(body)})"
        case Exactly(count, items):
            return f"(exactly ({count})" + "".join(" " + to_text(i) for i in items) + ")"
    raise TypeError(f"not a formula: {expr!r}")
