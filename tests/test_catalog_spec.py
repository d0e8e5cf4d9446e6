"""Malformed catalog files are rejected with a clear :class:`SpecError` naming the file, the key and (where
known) the line; a task can be parsed against a custom catalog.
"""

from __future__ import annotations

import pytest
from demo_files import CATALOG, GEN, TASK

from minibehavior_abil.spec.catalog import parse_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import parse_task_file

BAD_CATALOGS = [
    (
        "contain_levels not subset of levels",
        CATALOG.replace("contain_levels: []", "contain_levels: [0]"),
        ["categories.table", "contain_levels must be a subset of levels"],
        3,
    ),
    (
        "bad colour",
        CATALOG.replace("color: tan", "color: mauve"),
        [
            "categories.table.color",
            "unknown colour 'mauve'",
            "colors: table",
            "mauve: [r, g, b]",
            "valid choices: tan, white",
        ],
        8,
    ),
    (
        "unknown ability",
        CATALOG + "    abilities: [sparkly]\n",
        ["categories.table.abilities[0]", "'dusty'", "'frozen'"],
        10,
    ),
    ("unknown role", CATALOG + "    roles: [wizard]\n", ["categories.table.roles[0]", "'cleaner'"], 10),
    ("unknown field", CATALOG + "    size: 3\n", ["categories.table.size", "unknown key"], 10),
    (
        "furniture without levels",
        CATALOG.replace("levels: [1]", "levels: []"),
        ["categories.table", "at least one level"],
        3,
    ),
    (
        "footprint too large",
        CATALOG.replace("[3, 2]", "[9, 2]"),
        ["footprint sides must be between 1 and 5"],
        3,
    ),
    ("pickable furniture", CATALOG + "    actions: [pickup]\n", ["furniture cannot be picked up"], 3),
    (
        "item with a footprint",
        "categories:\n  book:\n    id: 1\n    footprint: [2, 1]\n",
        ["categories.book", "items are 1x1"],
        2,
    ),
    ("level out of range", CATALOG.replace("levels: [1]", "levels: [3]"), ["categories.table.levels[0]"], 6),
    ("empty catalog", "categories: {}\n", ["categories", "at least 1 item"], 1),
    (
        "category name case",
        CATALOG.replace("table:", "Table:"),
        ["categories.Table", "lower_snake_case"],
        None,
    ),
    (
        "colour channel out of range",
        CATALOG.replace("[210, 180, 140]", "[210, 180, 256]"),
        ["colors.tan[2]", "less than or equal to 255"],
        1,
    ),
    ("invalid YAML syntax", CATALOG.replace("levels: [1]\n", "levels: [1\n"), ["invalid YAML"], 7),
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
    printer = "  printer:\n    id: 2\n    actions: [pickup, drop]\n    abilities: [toggled_on]\n"
    catalog = parse_catalog("c.yaml", text=CATALOG + printer)
    specs = parse_task_file("demo.yaml", text=TASK, catalog=catalog)
    assert specs[0].objects == (("table", 1), ("printer", 1))
    with pytest.raises(SpecError, match="unknown category 'basket'"):
        parse_task_file("demo.yaml", text=TASK + GEN, catalog=catalog)
