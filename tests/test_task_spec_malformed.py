"""Malformed task files are rejected with a clear :class:`SpecError` naming the file, the key and (where known)
the line; the demo task and its variant parse.
"""

from __future__ import annotations

import pytest
from demo_files import CATALOG, GEN, TASK

from minibehavior_abil.spec.catalog import parse_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import parse_task_file


def _edit(old: str, new: str, text: str = TASK) -> str:
    assert old in text
    return text.replace(old, new)


# (case id, file text, substrings the message must contain, expected line or None)
BAD_TASKS = [
    (
        "unknown top-level key",
        TASK + "colour: red\n",
        ["colour", "unknown key", "valid choices", "description", "max_steps", "variants"],
        10,
    ),
    (
        "unknown category",
        _edit("printer: 1}", "printer: 1, spaceship: 1}"),
        ["objects.spaceship", "unknown category 'spaceship'", "valid choices", "apple", "cabinet"],
        6,
    ),
    (
        "unknown predicate in goal",
        _edit("(toggled_on printer_0))", "(flying printer_0))"),
        ["goal", "unknown predicate 'flying'", "ontop", "toggled_on"],
        9,
    ),
    (
        "wrong arity",
        _edit("(toggled_on printer_0))", "(toggled_on printer_0 table_0))"),
        ["goal", "(toggled_on ...) takes 1 argument(s), got 2"],
        9,
    ),
    (
        "wrong arity in init",
        _edit("(onfloor printer_0)", "(ontop printer_0)"),
        ["init.0", "(ontop ...) takes 2 argument(s), got 1"],
        8,
    ),
    (
        "unbalanced parentheses",
        _edit("(toggled_on printer_0))", "(toggled_on printer_0)"),
        ["goal", "malformed s-expression", "not closed"],
        9,
    ),
    (
        "unbound variable",
        _edit("(toggled_on printer_0))", "(toggled_on ?x))"),
        ["goal", "variable ?x is not bound"],
        9,
    ),
    (
        "unknown object in init",
        _edit("(onfloor printer_0)", "(onfloor printer_7)"),
        ["init.0", "unknown object 'printer_7'", "printer_0", "table_0"],
        8,
    ),
    (
        "unknown object in goal",
        _edit("(ontop printer_0 table_0)", "(ontop printer_0 table_1)"),
        ["goal", "unknown object 'table_1'"],
        9,
    ),
    (
        "quantifier over a missing category",
        _edit("(toggled_on printer_0))", "(forall (?b - book) (open ?b)))"),
        ["goal", "quantifier over 'book'", "no instance", "printer", "table"],
        9,
    ),
    (
        "negative object count",
        _edit("printer: 1}", "printer: -1}"),
        ["objects.printer", "object count must be between 0 and 12, got -1"],
        6,
    ),
    (
        "too many objects",
        _edit("printer: 1}", "printer: 40}"),
        ["objects.printer", "between 0 and 12, got 40"],
        6,
    ),
    (
        "non-integer object count",
        _edit("printer: 1}", "printer: many}"),
        ["objects.printer", "valid integer"],
        6,
    ),
    (
        "invalid YAML syntax",
        TASK + "  extra: : here\n",
        ["invalid YAML", "mapping values are not allowed"],
        10,
    ),
    (
        "variant named base",
        TASK + "variants:\n  base:\n    description: x\n",
        ["variants.base", "'base' is implied"],
        None,
    ),
    (
        "unknown variant override key",
        TASK + GEN + "    objectz: {book: 1}\n",
        ["variants.gen.objectz", "unknown key"],
        15,
    ),
    (
        "unknown category in variant",
        TASK + GEN.replace("basket: 1", "spaceship: 1"),
        ["variants.gen.objects.spaceship", "unknown category 'spaceship'"],
        13,
    ),
    (
        "unknown object in variant init_add",
        TASK + GEN.replace("(onfloor basket_0)", "(onfloor basket_3)"),
        ["variants.gen.init_add.0", "unknown object 'basket_3'"],
        14,
    ),
    (
        "unknown predicate in variant goal",
        TASK + GEN + "    goal: (gone printer_0)\n",
        ["goal", "unknown predicate 'gone'"],
        15,
    ),
    ("missing required key", _edit("max_steps: 30\n", ""), ["max_steps", "required key is missing"], None),
    ("top level not a mapping", "- key: demo\n", ["expected a mapping at the top level"], None),
    (
        "init not one atom",
        _edit("(onfloor printer_0)", "(or (onfloor printer_0) (onfloor table_0))"),
        ["init.0", "an init entry is a literal (atom or (not atom)), a conjunction", "(or (onfloor"],
        8,
    ),
    (
        "exists in init",
        _edit("(onfloor printer_0)", "(exists (?t - table) (ontop printer_0 ?t))"),
        [
            "init.0",
            "(forall (?x - category ...) entry)",
            "'(exists (?t - table) (ontop printer_0 ?t))' is not one",
        ],
        8,
    ),
    (
        "exists under a forall in init",
        _edit("(onfloor printer_0)", "(forall (?p - printer) (exists (?t - table) (ontop ?p ?t)))"),
        ["init.0", "is not one"],
        8,
    ),
    (
        "negated placement in init",
        _edit("(onfloor printer_0)", "(not (onfloor printer_0))"),
        ["init.0", "only ability states can be negated in init, not 'onfloor'"],
        8,
    ),
    (
        "goal predicate used in init",
        _edit("(onfloor printer_0)", "(nextto printer_0 table_0)"),
        ["init.0", "unknown predicate 'nextto'"],
        8,
    ),
    ("room too small", _edit("size: 8", "size: 2"), ["room.size", "greater than or equal to 4"], 4),
    (
        "max_steps not positive",
        _edit("max_steps: 30", "max_steps: 0"),
        ["max_steps", "greater than or equal to 1"],
        5,
    ),
]


@pytest.mark.parametrize(
    ("text", "needles", "line"), [c[1:] for c in BAD_TASKS], ids=[c[0] for c in BAD_TASKS]
)
def test_malformed_task_rejected(tmp_path, text, needles, line):
    path = tmp_path / "demo.yaml"
    with pytest.raises(SpecError) as info:
        parse_task_file(path, text=text)
    error = info.value
    message = str(error)
    assert type(error) is SpecError
    assert message.startswith(str(path)), message
    for needle in needles:
        assert needle in message, f"{needle!r} not in {message!r}"
    if line is not None:
        assert error.line == line, message
        assert message.startswith(f"{path}:{line}: "), message


def test_messages_are_distinct():
    messages = set()
    for _, text, *_ in BAD_TASKS:
        with pytest.raises(SpecError) as info:
            parse_task_file("demo.yaml", text=text)
        messages.add(str(info.value))
    assert len(messages) == len(BAD_TASKS)


def test_valid_demo_task_parses():
    specs = parse_task_file("demo.yaml", text=TASK + GEN)
    assert [s.variant for s in specs] == ["base", "gen"]
    assert dict(specs[1].objects) == {"table": 1, "printer": 1, "basket": 1}
    removed = parse_task_file(
        "demo.yaml",
        text=TASK + "variants:\n  none:\n    objects: {printer: 0}\n"
        "    init: []\n    goal: (dusty table_0)\n",
    )
    assert dict(removed[1].objects) == {"table": 1}


def test_key_must_match_file_name(tmp_path):
    path = tmp_path / "other_name.yaml"
    path.write_text(TASK)
    with pytest.raises(SpecError) as info:
        parse_task_file(path)
    message = str(info.value)
    assert (
        message.startswith(f"{path}:1: key: ") and "'demo' must equal the file name 'other_name'" in message
    )
    good = tmp_path / "demo.yaml"
    good.write_text(TASK)
    assert parse_task_file(good)[0].key == "demo"


def test_missing_file(tmp_path):
    with pytest.raises(SpecError, match="cannot read file"):
        parse_task_file(tmp_path / "absent.yaml")


def test_unknown_nested_keys_list_the_valid_keys(tmp_path):
    with pytest.raises(SpecError) as info:
        parse_task_file(tmp_path / "demo.yaml", text=TASK + GEN + "    objectz: {book: 1}\n")
    assert "init_add" in str(info.value) and "max_steps" in str(info.value)
    with pytest.raises(SpecError) as info:
        parse_catalog(tmp_path / "c.yaml", text=CATALOG + "    size: 3\n")
    assert "contain_levels" in str(info.value)


def test_base_variant_error_has_a_line(tmp_path):
    with pytest.raises(SpecError) as info:
        parse_task_file(tmp_path / "demo.yaml", text=TASK + "variants:\n  base:\n    description: x\n")
    assert info.value.line == 11
