"""Knowledge-base perturbations: every kind on every task is valid or explained, deterministic, and as described.

Parameterised over the registry (``task_key``) and over the kinds of ``knowledge/_perturbations.yaml``, so a new
task or a new kind is tested with no edits here.
"""

from __future__ import annotations

import pytest

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase, load_knowledge
from minibehavior_abil.spec.perturb.apply import (
    PerturbationError,
    grounded_signature,
    knowledge_for,
    perturb_knowledge,
    try_perturbation,
)
from minibehavior_abil.spec.perturb.kinds import Perturbation, load_kinds, parse_kinds_file
from minibehavior_abil.spec.perturb.operations import OPERATIONS, without_atom

KINDS = sorted(load_kinds().kinds)


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_on_every_task_is_valid_or_has_a_recorded_reason(task_key: str, kind: str) -> None:
    result = try_perturbation(task_key, f"{kind}:1:0")
    if isinstance(result, PerturbationError):
        assert task_key in str(result) and kind in str(result)
        assert "no site" in str(result) or result.rejected, "an impossible draw must say why"
        assert all(reason for _, reason in result.rejected)
        return
    assert isinstance(result.kb, KnowledgeBase) and len(result.applied) == 1
    # the result is a different, valid knowledge base: it grounds on every variant to other FSMs
    assert grounded_signature(result.kb) != grounded_signature(load_knowledge(task_key))
    assert knowledge_for(task_key, f"{kind}:1:0") is result.kb


@pytest.mark.parametrize("kind", KINDS)
def test_perturbations_are_deterministic_given_their_seed(kind: str) -> None:
    task = "making_tea"  # the one task where every shipped kind has a valid draw
    for seed in (0, 1):
        first = perturb_knowledge(task, Perturbation(kind, 1, seed))
        again = perturb_knowledge(task, Perturbation(kind, 1, seed))
        assert (first.text, first.applied, first.rejected) == (again.text, again.applied, again.rejected)
    twice = try_perturbation(task, f"{kind}:2:0")
    if not isinstance(twice, PerturbationError):  # severity 2 starts with severity 1's draw
        assert twice.applied[0] == perturb_knowledge(task, Perturbation(kind, 1, 0)).applied[0]


def test_seeds_draw_different_perturbations() -> None:
    results = [try_perturbation("making_tea", f"drop_condition_atom:1:{seed}") for seed in range(4)]
    drawn = {r.applied for r in results if not isinstance(r, PerturbationError)}
    assert len(drawn) > 1


def test_the_perturbed_kb_keeps_the_task_and_the_original_is_untouched() -> None:
    original = load_knowledge("installing_a_printer")
    result = perturb_knowledge("installing_a_printer", Perturbation("drop_edge", 1, 0))
    assert result.kb.task == original.task and len(result.kb.edges) == len(original.edges) - 1
    assert load_knowledge("installing_a_printer") is original and len(original.edges) == 4


def test_impossible_perturbation_names_every_rejected_draw() -> None:
    with pytest.raises(PerturbationError, match="no site") as info:
        perturb_knowledge("opening_packages", Perturbation("drop_edge", 1, 0))  # one edge: nothing optional
    assert info.value.rejected == ()
    result = try_perturbation("installing_a_printer", "drop_condition_atom:1:0")
    assert isinstance(result, PerturbationError) and len(result.rejected) >= 1


def test_without_atom_removes_one_occurrence_and_empties_to_none() -> None:
    expr = logic.parse("(forall (?p - printer) (and (toggled_on ?p) (exists (?t - table) (ontop ?p ?t))))")
    assert (
        logic.to_text(without_atom(expr, 0)) == "(forall (?p - printer) (exists (?t - table) (ontop ?p ?t)))"
    )
    assert logic.to_text(without_atom(expr, 1)) == "(forall (?p - printer) (toggled_on ?p))"
    assert without_atom(logic.parse("(not (handsfree))"), 0) is None


def test_without_atom_walks_into_counting_quantifiers() -> None:
    """Regression: ``forn`` (a ``ForN`` node) raised TypeError (setting_up_candles, drop_condition_atom:2:0)."""
    expr = logic.parse("(and (handsfree) (forn (2) (?c - candle) (ontop ?c ?t)))")
    assert logic.to_text(without_atom(expr, 0)) == "(forn (2) (?c - candle) (ontop ?c ?t))"
    assert logic.to_text(without_atom(expr, 1)) == "(handsfree)"
    result = try_perturbation("setting_up_candles", "drop_condition_atom:2:0")
    assert not isinstance(result, PerturbationError) and len(result.applied) == 2


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("drop_edge", "KIND:SEVERITY:SEED"),
        ("drop_edge:x:0", "integers"),
        ("drop_edge:0:0", "severity >= 1"),
        (":1:0", "KIND:SEVERITY:SEED"),
    ],
)
def test_perturbation_text_errors(text: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        Perturbation.parse(text)


def test_unknown_kind_lists_the_kinds() -> None:
    with pytest.raises(SpecError, match="valid choices: .*drop_edge"):
        perturb_knowledge("making_tea", Perturbation("nope", 1, 0))


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("kinds: {a: {operation: explode}}", "unknown operation 'explode'"),
        ("kinds: {a: {operation: drop_edge, params: {select: all}}}", "'all' is not one of"),
        ("kinds: {a: {operation: drop_edge, params: {colour: red}}}", "no parameter 'colour'"),
        ("kinds: {a: {operation: drop_edge, extra: 1}}", "unknown key"),
        ("max_draws: 0\nkinds: {a: {operation: drop_edge}}", "max_draws"),
    ],
)
def test_bad_kinds_files_give_one_line_errors(body: str, message: str) -> None:
    with pytest.raises(SpecError, match=message) as info:
        parse_kinds_file("knowledge/_perturbations.yaml", body)
    assert "\n" not in info.value.format()


def test_every_shipped_kind_names_a_known_operation() -> None:
    kinds = load_kinds()
    assert {kind.operation for kind in kinds.kinds.values()} <= set(OPERATIONS)
    assert len(kinds.kinds) >= 5
