"""Task and catalog files as shipped: every file loads, variants resolve as documented, specs round-trip and
ground, gym ids and instance order follow the files; and the format of a :class:`SpecError`.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.gym_ids import BASE, gym_id
from minibehavior_abil.spec.task import load_task, parse_task_file, variant_names
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY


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


def test_spec_error_format():
    error = SpecError(Path("f.yaml"), "bad thing", key="a.b", line=3, choices=["z", "y"])
    assert str(error) == "f.yaml:3: a.b: bad thing (valid choices: y, z)"
    assert isinstance(error, ValueError)
    assert str(SpecError("f.yaml", "oops")) == "f.yaml: oops"
