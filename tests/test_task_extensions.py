"""What the five added tasks needed from the format and the engine: footprint overrides, BDDL's forn, distinct
cells inside containers, ``(= a b)`` in knowledge guards, and room for what the goal puts next to furniture."""

from __future__ import annotations

import numpy as np
import pytest

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.sampler import goal_demands, plan_init, sample_world
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import load_task, parse_task_file

TASK = """key: demo
version: 0
description: demo
room: {size: 8, rows: 1, cols: 1}
max_steps: 30
objects: {table: 1, printer: 1}
goal: (ontop printer_0 table_0)
"""


def test_footprint_override_sizes_the_instance_only_in_its_task():
    env = HouseholdEnv("storing_food")
    env.reset(seed=3)
    countertop = env.world.by_name["countertop_0"]
    assert countertop.category.footprint == (4, 3) and len(countertop.cells) == 12
    assert load_catalog()["countertop"].footprint == (3, 2)
    assert dict(load_task("setting_up_candles").footprints) == {"box": (2, 2)}


@pytest.mark.parametrize(
    ("override", "needle"),
    [
        ("{printer: [2, 2]}", "needs a piece of furniture of this task, not 'printer'"),
        ("{table: [6, 2]}", "between 1 and 5 cells, got [6, 2]"),
        ("{sofa: [2, 2]}", "not 'sofa'"),
    ],
)
def test_bad_footprint_override_is_a_clear_error(tmp_path, override, needle):
    with pytest.raises(SpecError) as info:
        parse_task_file(tmp_path / "demo.yaml", text=TASK + f"footprints: {override}\n")
    assert needle in str(info.value) and "footprints" in str(info.value)


def test_forn_means_exactly_n_and_round_trips():
    expr = logic.parse("(forn (2) (?c - candle) (ontop ?c table_0))")
    assert logic.parse(logic.to_text(expr)) == expr
    grounded = logic.ground(expr, {"candle": ["c0", "c1", "c2"]})
    assert logic.parse(logic.to_text(grounded)) == grounded
    on = [("ontop", c, "table_0") for c in ("c0", "c1", "c2")]
    for count in range(4):
        facts = set(on[:count])
        assert logic.evaluate(grounded, facts.__contains__) is (count == 2)
        assert logic.compile_formula(grounded)(facts.__contains__) is (count == 2)
    with pytest.raises(logic.LogicError, match="count must be a non-negative integer"):
        logic.parse("(forn (x) (?c - candle) (ontop ?c table_0))")


def test_equality_is_decided_by_names():
    same, other = logic.parse("(= fish_0 fish_0)"), logic.parse("(= fish_1 fish_0)")
    never = set().__contains__
    assert logic.evaluate(same, never) and not logic.evaluate(other, never)
    assert logic.compile_formula(same)(never) and not logic.compile_formula(other)(never)


@pytest.mark.parametrize(
    ("key", "container"),
    [
        ("making_tea", "cabinet_0"),
        ("organizing_file_cabinet", "cabinet_0"),
        ("thawing_frozen_food", "electric_refrigerator_0"),
    ],
)
def test_items_placed_inside_a_container_use_distinct_cells(key, container):
    env = HouseholdEnv(key)
    for seed in range(30):
        env.reset(seed=seed)
        world = env.world
        cells = [
            o.pos
            for o in world.objects
            if not o.furniture
            and o.pos is not None
            and world.furn[o.pos[0]][o.pos[1]] is world.by_name[container]
        ]
        assert len(cells) == len(set(cells)) >= 2, f"seed {seed}: {cells}"


def test_nextto_demands_keep_room_around_the_sink():
    spec = load_task("thawing_frozen_food")
    (demand,) = goal_demands(spec, load_catalog())
    assert demand.relation == "nextto" and demand.furniture == "sink_0" and len(demand.atoms) == 6
    env = HouseholdEnv("thawing_frozen_food")
    free_counts = []
    for seed in range(20):
        env.reset(seed=seed)
        sink = env.world.by_name["sink_0"]
        ring = {(x + dx, y + dy) for x, y in sink.cells for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))}
        free_counts.append(sum(env.world.is_empty(*c) for c in ring - set(sink.cells)))
    assert min(free_counts) >= 6 + 1, free_counts  # six goal items and one spare cell
    assert np.mean(free_counts) >= 7


@pytest.mark.parametrize(
    "entry",
    [
        "(forall (?s - shoe) (and (onfloor ?s) (dusty ?s) (not (stained ?s))))",
        "(and (forall (?s - shoe) (onfloor ?s)) (forall (?s - shoe) (and (dusty ?s) (not (stained ?s)))))",
        "(forall (?s - shoe) (forall (?t - shoe) (and (onfloor ?s) (dusty ?t))))",
    ],
    ids=["forall over a conjunction", "conjunction of foralls", "nested forall"],
)
def test_init_quantifier_forms_ground_into_the_planned_literals(entry):
    """The documented init forms (docs/architecture.md): each grounds into literals the sampler makes true."""
    text = (
        "key: shoes\nversion: 0\ndescription: two shoes\nroom: {size: 8}\nmax_steps: 30\n"
        f"objects: {{shoe: 2, towel: 1}}\ninit:\n  - {entry!r}\ngoal: (forall (?s - shoe) (not (dusty ?s)))\n"
    )
    (spec,) = parse_task_file("shoes.yaml", text=text)
    plan = plan_init(spec, load_catalog())
    assert plan.placement == {"shoe_0": ("onfloor", None), "shoe_1": ("onfloor", None)}
    states = set(plan.states)
    assert {("dusty", "shoe_0", True), ("dusty", "shoe_1", True)} <= states
    assert "stained" not in entry or {("stained", "shoe_0", False), ("stained", "shoe_1", False)} <= states
    world = sample_world(spec, load_catalog(), np.random.default_rng(0), plan)
    assert all(world.by_name[f"shoe_{i}"].states["dusty"] for i in range(2))
