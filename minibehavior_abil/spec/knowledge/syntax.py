"""Small parsers shared by the knowledge files: typed variable lists, atom templates and atom lists.

A *typed variable list* is PDDL-like, except that a variable may have several categories (its type is their
union): ``(?b - book hardback ?s - shelf)``; ``?a ?b - carton`` gives both variables the same categories; the
parentheses are optional. An *atom template* is a predicate with a typed variable list, ``(ontop ?b - book
?s - shelf)``; ``(handsfree)`` has none. An *atom list* is one string of atoms, ``(handsfree) (inhand ?o)``,
or a YAML list of such strings.

>>> parse_params("(?b - book hardback ?s - shelf)")
(('?b', ('book', 'hardback')), ('?s', ('shelf',)))
>>> parse_template("(ontop ?a ?b - carton)")
('ontop', (('?a', ('carton',)), ('?b', ('carton',))))
>>> [a.args for a in parse_atoms("(handsfree) (inhand ?o)")]
[(), ('?o',)]
"""

from __future__ import annotations

from minibehavior_abil.spec import logic

Param = tuple[str, tuple[str, ...]]
"""One typed variable: ``("?b", ("book", "hardback"))``."""

WILDCARD_PREFIX = "?_"
"""Variables starting with ``?_`` in a ``del`` list match any object (delete every matching atom)."""


class SyntaxProblem(ValueError):
    """A knowledge-file string is malformed; the message says what was expected."""


def _tokens(text: str) -> list[str]:
    return text.replace("(", " ( ").replace(")", " ) ").split()


def parse_params(text: str) -> tuple[Param, ...]:
    """Parse a typed variable list; raises :class:`SyntaxProblem`."""
    tokens = _tokens(text)
    if tokens[:1] == ["("]:
        if tokens[-1:] != [")"]:
            raise SyntaxProblem(f"unbalanced parentheses in {text!r}")
        tokens = tokens[1:-1]
    if "(" in tokens or ")" in tokens:
        raise SyntaxProblem(f"a variable list is flat, like (?b - book ?s - shelf); got {text!r}")
    return _typed_list(tokens, text)


def _typed_list(tokens: list[str], text: str) -> tuple[Param, ...]:
    params: list[Param] = []
    pending: list[str] = []
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if token.startswith("?"):
            pending.append(token)
            i += 1
            continue
        if token != "-" or not pending:
            raise SyntaxProblem(f"expected ?variable or '- category' in {text!r}, got {token!r}")
        i += 1
        types = []
        while i < len(tokens) and not tokens[i].startswith("?"):
            types.append(tokens[i])
            i += 1
        if not types:
            raise SyntaxProblem(f"no category after '-' in {text!r}")
        params.extend((var, tuple(types)) for var in pending)
        pending = []
    if pending:
        raise SyntaxProblem(f"variable(s) {' '.join(pending)} have no '- category' in {text!r}")
    names = [var for var, _ in params]
    duplicates = sorted({v for v in names if names.count(v) > 1})
    if duplicates:
        raise SyntaxProblem(f"variable {duplicates[0]} is declared twice in {text!r}")
    return tuple(params)


def parse_template(text: str) -> tuple[str, tuple[Param, ...]]:
    """Parse ``(pred ?x - cat ...)`` into the predicate and its typed variables."""
    tokens = _tokens(text)
    if len(tokens) < 3 or tokens[0] != "(" or tokens[-1] != ")" or tokens[1] in ("(", ")"):
        raise SyntaxProblem(f"expected (predicate ?var - category ...), got {text!r}")
    inner = tokens[2:-1]
    if "(" in inner or ")" in inner:
        raise SyntaxProblem(f"a template is one flat atom, like (inhand ?b - book); got {text!r}")
    return tokens[1], _typed_list(inner, text)


def parse_atoms(value: str | list[str] | None) -> tuple[logic.Atom, ...]:
    """Parse an atom list (one string of atoms or a list of strings); ``None`` is the empty list."""
    if value is None:
        return ()
    texts = [value] if isinstance(value, str) else list(value)
    out: list[logic.Atom] = []
    for text in texts:
        if not text.strip():
            continue
        try:
            expr = logic.parse(f"(and {text})")
        except logic.LogicError as exc:
            raise SyntaxProblem(f"malformed atom list {text!r}: {exc}") from None
        assert isinstance(expr, logic.And)
        for item in expr.items:
            if not isinstance(item, logic.Atom):
                raise SyntaxProblem(f"only plain atoms are allowed here, got {logic.to_text(item)}")
            out.append(item)
    return tuple(out)


def parse_formula(text: str | None) -> logic.Expr | None:
    """Parse an optional s-expression condition (``None`` or empty: no condition)."""
    if text is None or not str(text).strip():
        return None
    try:
        return logic.parse(str(text))
    except logic.LogicError as exc:
        raise SyntaxProblem(f"malformed s-expression {text!r}: {exc}") from None


def is_wildcard(arg: str) -> bool:
    """Whether an atom argument is a ``del`` wildcard (``?_`` or ``?_name``)."""
    return arg.startswith(WILDCARD_PREFIX)
