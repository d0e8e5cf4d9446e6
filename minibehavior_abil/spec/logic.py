"""S-expression logic: BDDL-style formulas as data, their parser and printer, grounding and evaluation.

Formulas are frozen trees (the node types below); a ground atom is a tuple of strings,
``("ontop", "book_0", "shelf_0")``. :func:`parse` reads the text, :func:`to_text` prints it back,
:func:`ground` expands quantifiers over a task's instances and :func:`evaluate` decides a ground formula on facts.

>>> to_text(parse("(not (ontop book_0 shelf_0))"))
'(not (ontop book_0 shelf_0))'
>>> goal = parse("(forall (?b - book) (ontop ?b shelf_0))")
>>> grounded = ground(goal, {"book": ["book_0", "book_1"]})
>>> to_text(grounded)
'(and (ontop book_0 shelf_0) (ontop book_1 shelf_0))'
>>> evaluate(grounded, {("ontop", "book_0", "shelf_0")}.__contains__)
False
>>> [to_text(c) for c in conjuncts(grounded)]
['(ontop book_0 shelf_0)', '(ontop book_1 shelf_0)']
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass

__all__ = [
    "And",
    "Atom",
    "CONNECTIVES",
    "EQUALS",
    "Exactly",
    "Exists",
    "Expr",
    "Fact",
    "ForN",
    "Forall",
    "Imply",
    "LogicError",
    "Not",
    "Or",
    "atoms",
    "compile_formula",
    "conjuncts",
    "evaluate",
    "free_variables",
    "ground",
    "iter_atoms",
    "parse",
    "quantified_types",
    "substitute",
    "to_text",
]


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


Tree = str | list["Tree"]
"""A parsed s-expression before it is checked: a symbol or a parenthesised list of trees."""


def _read(tokens: list[str], pos: int) -> tuple[Tree, int]:
    if pos >= len(tokens):
        raise LogicError("unexpected end of formula: a '(' is not closed")
    token = tokens[pos]
    if token == ")":
        raise LogicError(f"unexpected ')' at token {pos + 1}")
    if token != "(":
        return token, pos + 1
    items: list[Tree] = []
    pos += 1
    while pos < len(tokens) and tokens[pos] != ")":
        item, pos = _read(tokens, pos)
        items.append(item)
    if pos >= len(tokens):
        raise LogicError("unexpected end of formula: a '(' is not closed")
    return items, pos + 1


def _quantifier(head: str, items: list[Tree]) -> Expr:
    decl = items[1] if len(items) == 3 else None
    if not isinstance(decl, list):
        raise LogicError(f"({head} (?var - category ...) body) expects a variable list and one body")
    names = [t for t in decl if isinstance(t, str)]
    if len(names) < 3 or len(names) != len(decl) or names[1] != "-":
        raise LogicError(f"{head}: variable declaration must look like (?x - category), got {decl}")
    var, types = names[0], tuple(names[2:])
    if not var.startswith("?"):
        raise LogicError(f"{head}: variable names start with '?', got {var!r}")
    body = _build(items[2])
    return Exists(var, types, body) if head == "exists" else Forall(var, types, body)


def _counting(items: list[Tree]) -> Expr:
    counted = items[1] if len(items) == 4 else None
    if not isinstance(counted, list) or len(counted) != 1:
        raise LogicError(
            "(forn (n) (?var - category ...) body) expects a count, a variable list and one body"
        )
    count = counted[0]
    if not isinstance(count, str) or not count.isdigit():
        raise LogicError(f"forn: the count must be a non-negative integer, got {count!r}")
    inner = _quantifier("forall", ["forall", items[2], items[3]])
    assert isinstance(inner, Forall)
    return ForN(int(count), inner.var, inner.types, inner.body)


def _build(tree: Tree) -> Expr:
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
        counted = rest[0] if rest else None
        if not isinstance(counted, list) or len(counted) != 1 or not str(counted[0]).isdigit():
            raise LogicError("(exactly (n) formula ...) expects a count and formulas")
        return Exactly(int(str(counted[0])), tuple(_build(item) for item in rest[1:]))
    args = [arg for arg in rest if isinstance(arg, str)]
    if len(args) != len(rest):
        raise LogicError(f"arguments of predicate {head!r} must be names or ?variables")
    return Atom(head, tuple(args))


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


# ----------------------------------------------------------------------------------------------- analysis
def iter_atoms(expr: Expr) -> Iterator[Atom]:
    """Every atom in the formula (lifted or ground), in reading order."""
    match expr:
        case Atom():
            yield expr
        case Not(item):
            yield from iter_atoms(item)
        case And(items) | Or(items) | Exactly(_, items):
            for item in items:
                yield from iter_atoms(item)
        case Imply(a, b):
            yield from iter_atoms(a)
            yield from iter_atoms(b)
        case Exists(_, _, body) | Forall(_, _, body) | ForN(_, _, _, body):
            yield from iter_atoms(body)


def atoms(expr: Expr) -> list[Fact]:
    """The distinct ground atoms of a ground formula, in reading order."""
    return list(dict.fromkeys(atom.fact() for atom in iter_atoms(expr)))


def free_variables(expr: Expr) -> set[str]:
    """Variables used but not bound by a quantifier."""
    match expr:
        case Atom(_, args):
            return {a for a in args if a.startswith("?")}
        case Not(item):
            return free_variables(item)
        case And(items) | Or(items) | Exactly(_, items):
            return set().union(*(free_variables(i) for i in items)) if items else set()
        case Imply(a, b):
            return free_variables(a) | free_variables(b)
        case Exists(var, _, body) | Forall(var, _, body) | ForN(_, var, _, body):
            return free_variables(body) - {var}
    raise TypeError(f"not a formula: {expr!r}")


def quantified_types(expr: Expr) -> set[str]:
    """Every category named by a quantifier."""
    match expr:
        case Not(item):
            return quantified_types(item)
        case And(items) | Or(items) | Exactly(_, items):
            return set().union(*(quantified_types(i) for i in items)) if items else set()
        case Imply(a, b):
            return quantified_types(a) | quantified_types(b)
        case Exists(_, types, body) | Forall(_, types, body) | ForN(_, _, types, body):
            return set(types) | quantified_types(body)
    return set()


def substitute(expr: Expr, binding: Mapping[str, str]) -> Expr:
    """Replace free variables by names."""
    match expr:
        case Atom(pred, args):
            return Atom(pred, tuple(binding.get(a, a) for a in args))
        case Not(item):
            return Not(substitute(item, binding))
        case And(items):
            return And(tuple(substitute(i, binding) for i in items))
        case Or(items):
            return Or(tuple(substitute(i, binding) for i in items))
        case Exactly(count, items):
            return Exactly(count, tuple(substitute(i, binding) for i in items))
        case Imply(a, b):
            return Imply(substitute(a, binding), substitute(b, binding))
        case Exists(var, types, body) | Forall(var, types, body):
            inner = {k: v for k, v in binding.items() if k != var}
            return type(expr)(var, types, substitute(body, inner))
        case ForN(count, var, types, body):
            inner = {k: v for k, v in binding.items() if k != var}
            return ForN(count, var, types, substitute(body, inner))
    raise TypeError(f"not a formula: {expr!r}")


def ground(expr: Expr, objects: Mapping[str, Sequence[str]]) -> Expr:
    """Expand every quantifier over the instances of its categories (exists -> or, forall -> and)."""
    match expr:
        case Atom():
            return expr
        case Not(item):
            return Not(ground(item, objects))
        case And(items):
            return And(tuple(ground(i, objects) for i in items))
        case Or(items):
            return Or(tuple(ground(i, objects) for i in items))
        case Exactly(count, items):
            return Exactly(count, tuple(ground(i, objects) for i in items))
        case Imply(a, b):
            return Imply(ground(a, objects), ground(b, objects))
        case Exists(var, types, body) | Forall(var, types, body):
            names = [name for t in types for name in objects.get(t, ())]
            parts = tuple(ground(substitute(body, {var: name}), objects) for name in names)
            return Or(parts) if isinstance(expr, Exists) else And(parts)
        case ForN(count, var, types, body):
            names = [name for t in types for name in objects.get(t, ())]
            parts = tuple(ground(substitute(body, {var: name}), objects) for name in names)
            return Exactly(count, parts)
    raise TypeError(f"not a formula: {expr!r}")


def evaluate(expr: Expr, holds: Callable[[Fact], bool]) -> bool:
    """Truth of a ground formula, asking ``holds`` for each atom."""
    match expr:
        case Atom(pred, (a, b)) if pred == EQUALS:
            return a == b
        case Atom():
            return holds(expr.fact())
        case Not(item):
            return not evaluate(item, holds)
        case And(items):
            return all(evaluate(i, holds) for i in items)
        case Or(items):
            return any(evaluate(i, holds) for i in items)
        case Exactly(count, items):
            return sum(evaluate(i, holds) for i in items) == count
        case Imply(a, b):
            return (not evaluate(a, holds)) or evaluate(b, holds)
    raise LogicError(f"cannot evaluate a formula with quantifiers; ground it first: {to_text(expr)}")


def conjuncts(expr: Expr) -> list[Expr]:
    """Split a ground formula into its top-level conjuncts (nested ``and`` flattened)."""
    if isinstance(expr, And):
        return [c for item in expr.items for c in conjuncts(item)]
    return [expr]


def compile_formula(expr: Expr) -> Callable[[Callable[[Fact], bool]], bool]:
    """Compile a ground formula into a closure, faster than :func:`evaluate` when called every step."""
    match expr:
        case Atom(pred, (a, b)) if pred == EQUALS:
            same = a == b
            return lambda holds: same
        case Atom():
            fact = expr.fact()
            return lambda holds: holds(fact)
        case Not(item):
            inner = compile_formula(item)
            return lambda holds: not inner(holds)
        case And(items):
            parts = tuple(compile_formula(i) for i in items)
            return lambda holds: all(p(holds) for p in parts)
        case Or(items):
            parts = tuple(compile_formula(i) for i in items)
            return lambda holds: any(p(holds) for p in parts)
        case Exactly(count, items):
            parts = tuple(compile_formula(i) for i in items)
            return lambda holds: sum(1 for p in parts if p(holds)) == count
        case Imply(a, b):
            pa, pb = compile_formula(a), compile_formula(b)
            return lambda holds: (not pa(holds)) or pb(holds)
    raise LogicError(f"cannot compile a formula with quantifiers; ground it first: {to_text(expr)}")
