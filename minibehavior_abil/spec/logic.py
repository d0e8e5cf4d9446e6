"""S-expression logic: parse BDDL-style formulas, ground their quantifiers, evaluate them on facts.

Formulas are frozen trees. A ground atom is a tuple of strings, ``("ontop", "book_0", "shelf_0")``. The node
types, :func:`parse` and :func:`to_text` live in :mod:`minibehavior_abil.spec.formula` and are re-exported here.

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

from minibehavior_abil.spec.formula import (
    CONNECTIVES,
    EQUALS,
    And,
    Atom,
    Exactly,
    Exists,
    Expr,
    Fact,
    Forall,
    ForN,
    Imply,
    LogicError,
    Not,
    Or,
    parse,
    to_text,
)

__all__ = [
    "CONNECTIVES",
    "EQUALS",
    "And",
    "Atom",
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
