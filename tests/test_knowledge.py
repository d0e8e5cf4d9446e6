"""Knowledge files: every KB loads and matches a task; malformed files are rejected with clear messages."""

from __future__ import annotations

from pathlib import Path

import pytest

from minibehavior_abil.env.actions import Action
from minibehavior_abil.resources import knowledge_dir
from minibehavior_abil.spec.checks import validate_paths
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.fsm.machine import check_knowledge_file
from minibehavior_abil.spec.knowledge.domain import load_domain, parse_domain_file
from minibehavior_abil.spec.knowledge.kb import (
    KnowledgeBase,
    knowledge_files,
    load_knowledge,
    parse_knowledge_file,
)
from minibehavior_abil.spec.task import task_keys
from minibehavior_abil.spec.vocabulary import ACTION_NAMES, PREDICATE_ARITY

KB_FILES = knowledge_files()
SORTING = (knowledge_dir() / "sorting_books.yaml").read_text(encoding="utf-8")
DOMAIN = (knowledge_dir() / "_domain.yaml").read_text(encoding="utf-8")


@pytest.mark.parametrize("path", KB_FILES, ids=[p.stem for p in KB_FILES])
def test_every_knowledge_file_loads(path: Path) -> None:
    kb = parse_knowledge_file(path)
    assert isinstance(kb, KnowledgeBase)
    assert kb.task == path.stem
    assert kb.initial in kb.node_names and set(kb.accepting) <= set(kb.node_names)


def test_knowledge_and_task_stems_match() -> None:
    assert [p.stem for p in KB_FILES] == task_keys()


def test_domain_matches_vocabulary_and_actions() -> None:
    domain = load_domain()
    assert set(domain.predicates) == set(PREDICATE_ARITY)
    assert all(len(domain.predicates[p]) == n for p, n in PREDICATE_ARITY.items())
    assert tuple(a.name for a in Action) == ACTION_NAMES
    for op in domain.operators.values():
        assert set(op.effect_actions) <= set(op.actions)


def test_validate_command_accepts_the_knowledge_folder() -> None:
    assert validate_paths([knowledge_dir()]) == []


def test_load_knowledge_is_cached_and_rejects_unknown_tasks() -> None:
    assert load_knowledge("sorting_books") is load_knowledge("sorting_books")
    with pytest.raises(SpecError, match="no knowledge base for task 'cooking'"):
        load_knowledge("cooking")


def _replace(old: str, new: str, text: str = SORTING) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


MALFORMED = {
    "unknown predicate": (
        _replace("(inhand ?b - book hardback)", "(holding ?b - book hardback)"),
        "unknown predicate 'holding'",
    ),
    "wrong arity": (
        _replace("(inhand ?b - book hardback)", "(inhand ?b - book ?s - shelf)"),
        "(inhand ...) takes 1 argument(s), got 2",
    ),
    "unknown operator": (_replace("operator: pick", "operator: grab"), "unknown operator 'grab'"),
    "unreachable node": (
        _replace("  free: (handsfree)\n", "  free: (handsfree)\n  lost: (handsfree)\n"),
        "node 'lost' is unreachable",
    ),
    "no reachable accepting node": (
        _replace("to: [free, done]", "to: free"),
        "no accepting node is reachable from the initial node 'free'",
    ),
    "action forbidden by the domain": (
        _replace(
            "initial: free",
            "operators:\n  pick:\n    actions: [left, right, forward, pickup_0, drop_in]\ninitial: free",
        ),
        "action 'drop_in' is not allowed for operator 'pick' by the domain",
    ),
    "accepting does not imply the goal": (
        _replace(
            "done: (forall (?b - book hardback) (exists (?s - shelf) (ontop ?b ?s)))",
            "done: (exists (?b - book hardback) (exists (?s - shelf) (ontop ?b ?s)))",
        ),
        "accepting node 'done' does not imply the task goal",
    ),
    "unknown category": (
        _replace("(inhand ?b - book hardback)", "(inhand ?b - book hardbak)"),
        "unknown category 'hardbak'",
    ),
    "unknown key": (SORTING + "colour: red\n", "unknown key"),
    "edge lands in the wrong node": (
        _replace("to: [free, done]", "to: [holding, done]"),
        "leads from node 'holding' to node 'free', not 'holding' or 'done'",
    ),
    "goal atom not tracked": (
        _replace("(ontop ?b - book hardback ?s - shelf)", "(ontop ?b - book ?s - shelf)"),
        "the goal atom (ontop hardback_0 shelf_0) is not tracked",
    ),
    "furniture where an item is expected": (
        _replace("(inhand ?b - book hardback)", "(inhand ?b - shelf)"),
        "category 'shelf' is furniture, but inhand expects an item",
    ),
    "missing ability": (
        _replace("- (handsfree)", "- (handsfree)\n  - (open ?b - book)"),
        "category 'book' has no ability 'open'",
    ),
    "untracked predicate in a node": (
        _replace("free: (handsfree)", "free: (onfloor book_0)"),
        "predicate 'onfloor' is not tracked",
    ),
    "unbound variable in a guard": (
        _replace("if: (not (exists (?s - shelf) (ontop ?b ?s)))", "if: (not (ontop ?b ?s))"),
        "variable ?s is not bound",
    ),
    "too few operator arguments": (
        _replace("args: (?b - book hardback ?s - shelf)", "args: (?b - book)"),
        "operator 'place_on' takes 2 argument(s)",
    ),
    "effect on an untracked predicate": (
        _replace("operator: place_on\n", "operator: place_on\n    add: (onfloor ?b)\n"),
        "effect on 'onfloor', which this knowledge base does not track",
    ),
    "unknown task": (_replace("task: sorting_books", "task: sorting_bookz"), "unknown task 'sorting_bookz'"),
    "malformed s-expression": (_replace("free: (handsfree)", "free: (handsfree"), "malformed s-expression"),
    "inreach cannot be tracked": (
        _replace("- (handsfree)", "- (handsfree)\n  - (inreach ?b - book)"),
        "inreach changes with every move",
    ),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_knowledge_is_rejected(case: str) -> None:
    text, message = MALFORMED[case]
    with pytest.raises(SpecError) as caught:
        check_knowledge_file("bad_kb.yaml", text=text)
    assert message in str(caught.value), str(caught.value)
    assert str(caught.value).startswith("bad_kb.yaml")


def test_errors_name_file_line_and_key() -> None:
    with pytest.raises(SpecError) as caught:
        check_knowledge_file("bad_kb.yaml", text=_replace("operator: pick", "operator: grab"))
    error = caught.value
    assert error.key == "edges.0.operator"
    assert error.line == SORTING.splitlines().index("    operator: pick") + 1
    assert "place_on" in (error.choices or [])


def test_dead_ends_and_unreachable_accepting_states_are_rejected() -> None:
    tea = (knowledge_dir() / "making_tea.yaml").read_text(encoding="utf-8")
    unguarded = _replace("    if: (exists (?c - cabinet) (open ?c))\n", "", tea)
    unguarded = _replace("    if: (exists (?f - electric_refrigerator) (open ?f))\n", "", unguarded)
    # now the knife may be taken and used with every container closed, and then it can never be put away
    with pytest.raises(SpecError, match="dead end: state .*cannot reach an accepting state"):
        check_knowledge_file("bad_kb.yaml", text=unguarded)
    dishes = (knowledge_dir() / "putting_away_dishes_after_cleaning.yaml").read_text(encoding="utf-8")
    edges = dishes.split("edges:\n")[1].split("  - from: ")
    never_open = (
        dishes.split("edges:\n")[0]
        + "edges:\n"
        + "".join("  - from: " + e for e in edges[1:] if "operator: open" not in e)
    )
    with pytest.raises(SpecError, match="no accepting state is reachable from the initial states"):
        check_knowledge_file("bad_kb.yaml", text=never_open)


def test_operator_preconditions_must_be_tracked() -> None:
    text = _replace("  - (handsfree)\n", "")
    text = text.replace("free: (handsfree)", "free: (not (exists (?b - book hardback) (inhand ?b)))")
    with pytest.raises(SpecError, match="precondition of operator 'pick' uses 'handsfree'"):
        check_knowledge_file("bad_kb.yaml", text=text)


MALFORMED_DOMAIN = {
    "unknown action": (
        DOMAIN.replace("actions: [left, right, forward, drop_in]", "actions: [left, right, forward, dropin]"),
        "unknown action 'dropin'",
    ),
    "effect action not allowed": (
        DOMAIN.replace("effect_actions: [drop_in]", "effect_actions: [drop_0]"),
        "effect action(s) drop_0 not in actions",
    ),
    "no navigation": (
        DOMAIN.replace("actions: [left, right, forward, open]", "actions: [open]"),
        "include left, right, forward",
    ),
    "unknown effect kind": (DOMAIN.replace("then: drop_in", "then: throw"), "unknown effect kind 'throw'"),
    "missing vocabulary predicate": (
        DOMAIN.replace("  frozen: [object]\n", ""),
        "missing predicate(s) of the vocabulary: frozen",
    ),
    "bad parameter type": (
        DOMAIN.replace("parameters: (?x - object)", "parameters: (?x - thing)", 1),
        "type must be one of item, furniture, object",
    ),
}


@pytest.mark.parametrize("case", sorted(MALFORMED_DOMAIN))
def test_malformed_domain_is_rejected(case: str) -> None:
    text, message = MALFORMED_DOMAIN[case]
    assert text != DOMAIN
    with pytest.raises(SpecError, match=None) as caught:
        parse_domain_file("_domain.yaml", text=text)
    assert message in str(caught.value), str(caught.value)
