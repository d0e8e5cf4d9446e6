"""The s-expression logic: parse, print, ground, evaluate, conjuncts, atoms, and parse errors."""

from __future__ import annotations

import itertools

import pytest

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.logic import And, Atom, Exists, Forall, Imply, LogicError, Not, Or


def test_parse_builds_the_tree():
    expr = logic.parse(
        "(and (ontop a b) (not (open c)) (or (handsfree) (inhand d)) (imply (dusty e) (stained e))"
        " (forall (?x - book hardback) (exists (?y - shelf) (ontop ?x ?y))))"
    )
    assert expr == And(
        (
            Atom("ontop", ("a", "b")),
            Not(Atom("open", ("c",))),
            Or((Atom("handsfree"), Atom("inhand", ("d",)))),
            Imply(Atom("dusty", ("e",)), Atom("stained", ("e",))),
            Forall("?x", ("book", "hardback"), Exists("?y", ("shelf",), Atom("ontop", ("?x", "?y")))),
        )
    )


def test_parse_tolerates_whitespace_and_newlines():
    assert logic.parse("  (and\n   (open a)\n\t(open b) )  ") == And(
        (Atom("open", ("a",)), Atom("open", ("b",)))
    )
    assert logic.parse("(and)") == And(())


ROUND_TRIP = [
    "(open a)",
    "(handsfree)",
    "(not (open a))",
    "(and (open a) (or (open b) (open c)))",
    "(imply (open a) (not (dusty a)))",
    "(forall (?p - package) (open ?p))",
    "(exists (?b - book hardback) (and (ontop ?b shelf_0) (not (dusty ?b))))",
    "(forall (?a - book) (forall (?b - book) (imply (nextto ?a ?b) (nextto ?b ?a))))",
]


@pytest.mark.parametrize("text", ROUND_TRIP)
def test_print_parse_round_trip(text):
    expr = logic.parse(text)
    assert logic.to_text(expr) == text
    assert logic.parse(logic.to_text(expr)) == expr


def test_ground_forall_and_exists():
    objects = {"book": ["book_0", "book_1"], "hardback": ["hardback_0"], "shelf": ["shelf_0"]}
    expr = logic.parse("(forall (?b - book hardback) (exists (?s - shelf) (ontop ?b ?s)))")
    grounded = logic.ground(expr, objects)
    assert logic.to_text(grounded) == (
        "(and (or (ontop book_0 shelf_0)) (or (ontop book_1 shelf_0)) (or (ontop hardback_0 shelf_0)))"
    )
    assert logic.atoms(grounded) == [
        ("ontop", "book_0", "shelf_0"),
        ("ontop", "book_1", "shelf_0"),
        ("ontop", "hardback_0", "shelf_0"),
    ]


def test_ground_nested_same_category_and_shadowing():
    objects = {"plywood": ["p0", "p1"]}
    expr = logic.parse("(forall (?p - plywood) (exists (?q - plywood) (nextto ?p ?q)))")
    assert logic.to_text(logic.ground(expr, objects)) == (
        "(and (or (nextto p0 p0) (nextto p0 p1)) (or (nextto p1 p0) (nextto p1 p1)))"
    )
    shadow = logic.parse("(forall (?x - plywood) (and (open ?x) (exists (?x - plywood) (dusty ?x))))")
    grounded = logic.ground(shadow, objects)
    assert logic.to_text(grounded) == (
        "(and (and (open p0) (or (dusty p0) (dusty p1))) (and (open p1) (or (dusty p0) (dusty p1))))"
    )


def test_ground_over_no_instances():
    forall = logic.ground(logic.parse("(forall (?x - book) (open ?x))"), {"book": []})
    exists = logic.ground(logic.parse("(exists (?x - book) (open ?x))"), {})
    assert forall == And(()) and exists == Or(())
    assert logic.evaluate(forall, lambda f: False) is True
    assert logic.evaluate(exists, lambda f: True) is False


def test_evaluate_connectives():
    true = {("open", "a"), ("dusty", "b")}
    cases = {
        "(open a)": True,
        "(open b)": False,
        "(not (open b))": True,
        "(and (open a) (dusty b))": True,
        "(and (open a) (open b))": False,
        "(or (open b) (dusty b))": True,
        "(or (open b) (open c))": False,
        "(imply (open b) (open c))": True,
        "(imply (open a) (open c))": False,
        "(imply (open a) (dusty b))": True,
        "(and)": True,
        "(or)": False,
    }
    for text, expected in cases.items():
        assert logic.evaluate(logic.parse(text), true.__contains__) is expected, text


def test_compile_formula_agrees_with_evaluate():
    expr = logic.parse(
        "(and (or (open a) (not (open b))) (imply (open c) (and (open a) (open b))) (not (and)))"
    )
    expr = Or((expr, logic.parse("(and (open a) (open b) (open c))")))
    compiled = logic.compile_formula(expr)
    atoms = [("open", n) for n in "abc"]
    for values in itertools.product([False, True], repeat=3):
        true = {a for a, v in zip(atoms, values, strict=True) if v}
        assert compiled(true.__contains__) == logic.evaluate(expr, true.__contains__)


def test_evaluate_refuses_quantifiers():
    with pytest.raises(LogicError, match="ground it first"):
        logic.evaluate(logic.parse("(forall (?x - book) (open ?x))"), lambda f: True)
    with pytest.raises(LogicError, match="ground it first"):
        logic.compile_formula(logic.parse("(exists (?x - book) (open ?x))"))


def test_conjuncts_flattens_nested_and():
    expr = logic.parse(
        "(and (open a) (and (open b) (and (open c))) (or (open d) (open e)) (not (and (open f))))"
    )
    assert [logic.to_text(c) for c in logic.conjuncts(expr)] == [
        "(open a)",
        "(open b)",
        "(open c)",
        "(or (open d) (open e))",
        "(not (and (open f)))",
    ]
    assert logic.conjuncts(logic.parse("(open a)")) == [Atom("open", ("a",))]
    assert logic.conjuncts(And(())) == []


def test_atoms_are_distinct_in_reading_order():
    expr = logic.parse("(and (open b) (or (open a) (open b)) (not (open c)) (open a))")
    assert logic.atoms(expr) == [("open", "b"), ("open", "a"), ("open", "c")]


def test_free_variables_and_quantified_types():
    expr = logic.parse("(and (ontop ?x table_0) (forall (?y - book) (nextto ?y ?z)))")
    assert logic.free_variables(expr) == {"?x", "?z"}
    assert logic.quantified_types(expr) == {"book"}
    closed = logic.parse("(exists (?a - book sock) (forall (?b - shoe) (nextto ?a ?b)))")
    assert logic.free_variables(closed) == set()
    assert logic.quantified_types(closed) == {"book", "sock", "shoe"}


def test_substitute_respects_binding():
    expr = logic.parse("(and (open ?x) (forall (?x - book) (dusty ?x)) (dusty ?y))")
    out = logic.substitute(expr, {"?x": "a", "?y": "b"})
    assert logic.to_text(out) == "(and (open a) (forall (?x - book) (dusty ?x)) (dusty b))"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty formula"),
        ("   ", "empty formula"),
        ("(and (open a)", "not closed"),
        ("(open a))", "unexpected text after the formula"),
        (")", "unexpected ')'"),
        ("open", "bare symbol"),
        ("()", "empty formula '()'"),
        ("(and open)", "bare symbol"),
        ("(not (open a) (open b))", "exactly one formula"),
        ("(not)", "exactly one formula"),
        ("(imply (open a))", "exactly two formulas"),
        ("(forall ?x (open ?x))", "variable list"),
        ("(forall (?x book) (open ?x))", "(?x - category)"),
        ("(forall (x - book) (open x))", "start with '?'"),
        ("(exists (?x - book) (open ?x) (open ?x))", "variable list and one body"),
        ("((open a))", "must start with a connective or a predicate"),
        ("(ontop (a) b)", "must be names or ?variables"),
    ],
)
def test_parse_errors(text, message):
    with pytest.raises(LogicError) as info:
        logic.parse(text)
    assert message in str(info.value)
