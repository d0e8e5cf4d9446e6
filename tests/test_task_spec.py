"""Task and catalog files: every shipped file loads, variants resolve as documented, malformed files are rejected
with a clear :class:`SpecError` naming the file, the key and (where known) the line."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import load_catalog, parse_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import BASE, gym_id, load_task, parse_task_file, variant_names
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY

# ----------------------------------------------------------------------------------------------- shipped files


def test_task_file_loads_with_all_variants(task_key):
    path = tasks_dir() / f"{task_key}.yaml"
    specs = parse_task_file(path)
    raw = yaml.safe_load(path.read_text())
    assert [s.variant for s in specs] == [BASE, *raw.get("variants", {})] == variant_names(task_key)
    for spec in specs:
        assert spec.key == task_key and spec.path == str(path)
        assert load_task(task_key, spec.variant) == spec
        assert spec.gym_id == gym_id(task_key, spec.variant, spec.version)


def test_variants_resolve_as_documented(task_key):
    """objects merge (0 removes), init replaces, init_add appends, goal/room/max_steps override."""
    raw = yaml.safe_load((tasks_dir() / f"{task_key}.yaml").read_text())
    for variant in variant_names(task_key):
        spec = load_task(task_key, variant)
        over = raw.get("variants", {}).get(variant, {}) if variant != BASE else {}
        objects = {**raw["objects"], **over.get("objects", {})}
        assert dict(spec.objects) == {c: n for c, n in objects.items() if n > 0}
        init = [*over.get("init", raw.get("init", [])), *over.get("init_add", [])]
        assert spec.init == tuple(logic.parse(t) for t in init)
        assert spec.goal == logic.parse(over.get("goal", raw["goal"]))
        assert spec.max_steps == over.get("max_steps", raw["max_steps"])
        room = over.get("room", raw["room"])
        assert (spec.room_size, spec.rows, spec.cols) == (
            room["size"],
            room.get("rows", 1),
            room.get("cols", 1),
        )
        assert spec.width == (room["size"] - 1) * spec.cols + 1
        assert spec.height == (room["size"] - 1) * spec.rows + 1


def test_spec_round_trip_and_grounding(spec):
    assert logic.parse(logic.to_text(spec.goal)) == spec.goal
    assert logic.parse(spec.goal_text) == spec.goal
    for expr in spec.init:
        assert logic.parse(logic.to_text(expr)) == expr
    names = [name for name, _ in spec.instances()]
    assert len(names) == len(set(names))
    assert spec.objects_by_category() == {
        cat: [n for n, c in spec.instances() if c == cat] for cat, _ in spec.objects
    }
    grounded = spec.grounded_goal()
    assert logic.free_variables(grounded) == set() and logic.quantified_types(grounded) == set()
    assert logic.conjuncts(grounded)
    for fact in logic.atoms(grounded):
        assert fact[0] in PREDICATE_ARITY and len(fact) - 1 == PREDICATE_ARITY[fact[0]]
        assert set(fact[1:]) <= set(names), fact
    logic.evaluate(grounded, lambda fact: False)  # evaluable: no quantifier left


def test_gym_id_naming():
    assert gym_id("installing_a_printer") == "MiniBehavior/InstallingAPrinter-v0"
    assert gym_id("installing_a_printer", "gen") == "MiniBehavior/InstallingAPrinter-Gen-v0"
    assert gym_id("opening_packages", "n3") == "MiniBehavior/OpeningPackages-N3-v0"


def test_instances_in_objects_order():
    spec = load_task("throwing_away_leftovers")
    assert spec.instances()[:6] == [
        ("countertop_0", "countertop"),
        ("plate_0", "plate"),
        ("plate_1", "plate"),
        ("plate_2", "plate"),
        ("plate_3", "plate"),
        ("hamburger_0", "hamburger"),
    ]


def test_unknown_task_and_variant():
    with pytest.raises(SpecError, match="unknown task 'no_such_task'") as info:
        load_task("no_such_task")
    assert "installing_a_printer" in str(info.value)
    with pytest.raises(SpecError, match="unknown variant 'n9'") as info:
        load_task("opening_packages", "n9")
    assert "n3" in str(info.value) and "opening_packages.yaml" in str(info.value)


def test_catalog_loads():
    catalog = load_catalog()
    assert catalog.names() == list(catalog.categories)
    for index, name in enumerate(catalog.names(), start=1):
        category = catalog[name]
        assert category.index == index and catalog.by_index(index) is category
        if category.furniture:
            assert set(category.contain_levels) <= set(category.levels)
        else:
            assert category.footprint == (1, 1) and not category.levels


# ----------------------------------------------------------------------------------------------- malformed tasks
TASK = """\
key: demo
version: 0
description: a demo task
room: {size: 8, rows: 1, cols: 1}
max_steps: 30
objects: {table: 1, printer: 1}
init:
  - (onfloor printer_0)
goal: (and (ontop printer_0 table_0) (toggled_on printer_0))
"""
GEN = "variants:\n  gen:\n    description: adds a basket\n    objects: {basket: 1}\n    init_add: [(onfloor basket_0)]\n"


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
        ["init.0", "an init entry is one atom"],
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


# ----------------------------------------------------------------------------------------------- malformed catalogs
CATALOG = """\
categories:
  table:
    furniture: true
    footprint: [3, 2]
    levels: [1]
    contain_levels: []
    color: tan
    id: 1
"""

BAD_CATALOGS = [
    (
        "contain_levels not subset of levels",
        CATALOG.replace("contain_levels: []", "contain_levels: [0]"),
        ["categories.table", "contain_levels must be a subset of levels"],
        2,
    ),
    (
        "bad colour",
        CATALOG.replace("color: tan", "color: mauve"),
        ["categories.table.color", "'tan'", "'l_blue'"],
        7,
    ),
    (
        "unknown ability",
        CATALOG + "    abilities: [sparkly]\n",
        ["categories.table.abilities[0]", "'dusty'", "'frozen'"],
        9,
    ),
    ("unknown role", CATALOG + "    roles: [wizard]\n", ["categories.table.roles[0]", "'cleaner'"], 9),
    ("unknown field", CATALOG + "    size: 3\n", ["categories.table.size", "unknown key"], 9),
    (
        "furniture without levels",
        CATALOG.replace("levels: [1]", "levels: []"),
        ["categories.table", "at least one level"],
        2,
    ),
    (
        "footprint too large",
        CATALOG.replace("[3, 2]", "[9, 2]"),
        ["footprint sides must be between 1 and 5"],
        2,
    ),
    ("pickable furniture", CATALOG + "    actions: [pickup]\n", ["furniture cannot be picked up"], 2),
    (
        "item with a footprint",
        "categories:\n  book:\n    id: 1\n    footprint: [2, 1]\n",
        ["categories.book", "items are 1x1"],
        2,
    ),
    ("level out of range", CATALOG.replace("levels: [1]", "levels: [3]"), ["categories.table.levels[0]"], 5),
    ("empty catalog", "categories: {}\n", ["categories", "at least 1 item"], 1),
    (
        "category name case",
        CATALOG.replace("table:", "Table:"),
        ["categories.Table", "lower_snake_case"],
        None,
    ),
    ("invalid YAML syntax", CATALOG.replace("levels: [1]\n", "levels: [1\n"), ["invalid YAML"], 6),
]


@pytest.mark.parametrize(
    ("text", "needles", "line"), [c[1:] for c in BAD_CATALOGS], ids=[c[0] for c in BAD_CATALOGS]
)
def test_malformed_catalog_rejected(tmp_path, text, needles, line):
    path = tmp_path / "_objects.yaml"
    with pytest.raises(SpecError) as info:
        parse_catalog(path, text=text)
    message = str(info.value)
    assert message.startswith(str(path)), message
    for needle in needles:
        assert needle in message, f"{needle!r} not in {message!r}"
    if line is not None:
        assert info.value.line == line and message.startswith(f"{path}:{line}: "), message


def test_task_with_custom_catalog():
    catalog = parse_catalog("c.yaml", text=CATALOG + "  printer:\n    id: 2\n    actions: [pickup, drop]\n")
    specs = parse_task_file("demo.yaml", text=TASK, catalog=catalog)
    assert specs[0].objects == (("table", 1), ("printer", 1))
    with pytest.raises(SpecError, match="unknown category 'basket'"):
        parse_task_file("demo.yaml", text=TASK + GEN, catalog=catalog)


def test_spec_error_format():
    error = SpecError(Path("f.yaml"), "bad thing", key="a.b", line=3, choices=["z", "y"])
    assert str(error) == "f.yaml:3: a.b: bad thing (valid choices: y, z)"
    assert isinstance(error, ValueError)
    assert str(SpecError("f.yaml", "oops")) == "f.yaml: oops"
