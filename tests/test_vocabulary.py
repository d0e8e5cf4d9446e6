"""One canonical vocabulary: the engine, the catalog and the tasks use exactly the names of spec/vocabulary.py."""

from __future__ import annotations

import inspect

from conftest import CATALOG, SPECS, make_world

from minibehavior_abil.env import predicates
from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.observations import OBJECT_FEATURES
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.vocabulary import (
    ABILITIES,
    INIT_PREDICATES,
    OBJECT_ACTIONS,
    PREDICATE_ARITY,
    ROLES,
)

MINIBEHAVIOR_ACTIONS = {
    "left": 0,
    "right": 1,
    "forward": 2,
    "toggle": 3,
    "open": 4,
    "close": 5,
    "slice": 6,
    "cook": 7,
    "drop_in": 8,
    "pickup_0": 9,
    "pickup_1": 10,
    "pickup_2": 11,
    "drop_0": 12,
    "drop_1": 13,
    "drop_2": 14,
}


def test_every_predicate_is_implemented_and_vice_versa():
    implemented = {
        **{name: 2 for name in predicates.BINARY},
        **{name: 1 for name in predicates.UNARY},
        **{name: 0 for name in predicates.NULLARY},
        **{name: 1 for name in ABILITIES},
    }
    assert implemented == PREDICATE_ARITY
    for table, arity in ((predicates.BINARY, 2), (predicates.UNARY, 1), (predicates.NULLARY, 0)):
        for name, fn in table.items():
            assert len(inspect.signature(fn).parameters) == arity + 1, name  # world + arguments


def test_holds_answers_every_predicate():
    world = make_world("cabinet", "book", size=10)
    world.put_furniture(world.by_name["cabinet_0"], 4, 3)
    world.put_item(world.by_name["book_0"], 2, 2, 0)
    for pred, arity in PREDICATE_ARITY.items():
        args = ("book_0", "cabinet_0")[:arity]
        assert isinstance(predicates.holds(world, (pred, *args)), bool)
        assert (pred, *args) in predicates.all_facts(world) or not predicates.holds(world, (pred, *args))


def test_vocabulary_has_no_duplicates():
    for names in (ABILITIES, OBJECT_ACTIONS, ROLES, INIT_PREDICATES):
        assert len(names) == len(set(names))
    assert set(INIT_PREDICATES) - {"inroom"} <= set(PREDICATE_ARITY)


def test_catalog_uses_only_vocabulary_names():
    for category in CATALOG.categories.values():
        assert set(category.abilities) <= set(ABILITIES), category.name
        assert set(category.actions) <= set(OBJECT_ACTIONS), category.name
        assert set(category.roles) <= set(ROLES), category.name
        assert category.color in CATALOG.colors, category.name


def test_every_role_ability_and_action_is_used_by_the_catalog():
    used_roles = {r for c in CATALOG.categories.values() for r in c.roles}
    used_abilities = {a for c in CATALOG.categories.values() for a in c.abilities}
    used_actions = {a for c in CATALOG.categories.values() for a in c.actions}
    assert used_roles == set(ROLES)
    assert used_abilities == set(ABILITIES)
    assert used_actions == set(OBJECT_ACTIONS)


def test_observation_columns_cover_every_ability():
    assert OBJECT_FEATURES[-len(ABILITIES) :] == ABILITIES


def test_action_names_and_indices_match_minibehavior():
    assert {a.name: a.value for a in Action} == MINIBEHAVIOR_ACTIONS
    assert len({a.name for a in Action}) == len({a.value for a in Action}) == 15
    assert sorted(a.value for a in Action) == list(range(15))


def test_every_task_category_exists_and_every_catalog_category_is_used():
    used = {category for spec in SPECS for category, _ in spec.objects}
    assert used <= set(CATALOG.names())
    assert set(CATALOG.names()) - used == set(), "catalog categories no task uses"


def test_task_formulas_use_vocabulary_predicates():
    for spec in SPECS:
        for expr in (spec.goal, *spec.init):
            for atom in logic.iter_atoms(expr):
                assert atom.pred in PREDICATE_ARITY or atom.pred == "inroom", (spec.gym_id, atom)
