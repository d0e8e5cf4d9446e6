"""Which operators the demonstrations carry out, and whether an abduction explains each of them.

With the true atoms, abduction explains every operator the expert carries out, on every task and variant of
both suites: so a learned grounding that leaves one unexplained has failed, and ABIL restarts it.
"""

from __future__ import annotations

import numpy as np
import pytest
from expert_demos import demos
from grounding_runs import ground

from minibehavior_abil.babyai.expert import babyai_expert_episode
from minibehavior_abil.babyai.task import all_babyai_specs
from minibehavior_abil.learners.abil.coverage import (
    binding_label,
    evidenced_bindings,
    evidenced_operators,
    unexplained_operators,
)
from minibehavior_abil.learners.abil.fit import true_atoms
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.learners.abil.training import abduce_episode
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.task import TaskSpec, load_task

DEMOS = 3


def _collect_problem():
    """collect_misplaced_items: its optional ``open`` edge changes an atom no FSM node reads."""
    spec = load_task("collect_misplaced_items")
    return list(demos(spec.key, "base", DEMOS)), build_symbolic_model(load_knowledge(spec.key), spec)


def _true_paths(episodes, model) -> list:
    return [abduce_episode(true_atoms(ep, model), ep, model, 1.0) for ep in episodes]


def _explains_what_it_carries_out(spec, episodes) -> None:
    model = build_symbolic_model(load_knowledge(spec.key), spec)
    evidenced = evidenced_operators(episodes, model)
    assert evidenced, "every task's expert carries out some operator"
    assert evidenced <= set(model.edge_operator)
    assert unexplained_operators(evidenced, _true_paths(episodes, model), model) == ()


def test_true_atoms_explain_every_operator_the_expert_carries_out(spec: TaskSpec) -> None:
    _explains_what_it_carries_out(spec, list(demos(spec.key, spec.variant, DEMOS)))


@pytest.mark.parametrize("level_spec", all_babyai_specs(), ids=lambda s: s.gym_id)
def test_true_atoms_explain_every_operator_the_babyai_bot_carries_out(level_spec) -> None:
    _explains_what_it_carries_out(
        level_spec, [babyai_expert_episode(level_spec, seed) for seed in range(DEMOS)]
    )


def test_an_abduction_that_skips_the_open_edge_leaves_open_unexplained() -> None:
    """The failure seen at 1,000 demonstrations (seed 1): f says ``open(cabinet)`` is false everywhere, so
    abduction stays in the closed-cabinet states and never fires ``open``; pick and place still fire."""
    episodes, model = _collect_problem()
    evidenced = evidenced_operators(episodes, model)
    assert evidenced == {"open", "pick", "place_on"}
    opened = [i for i, atom in enumerate(model.atoms) if atom[0] == "open"]
    paths = []
    for ep in episodes:
        probs = true_atoms(ep, model).astype(float)
        probs[:, opened] = 0.0
        paths.append(abduce_episode(probs, ep, model, 1.0))
    assert unexplained_operators(evidenced, paths, model) == ("open",)
    assert unexplained_operators(evidenced, _true_paths(episodes, model), model) == ()


def test_no_demonstration_evidences_nothing() -> None:
    _, model = _collect_problem()
    assert evidenced_operators([], model) == frozenset()
    assert unexplained_operators(frozenset({"open"}), [], model) == ("open",)


def test_a_start_that_never_fires_open_is_replaced_by_one_that_grounds_open() -> None:
    """collect_misplaced_items, learner seed 1, 20 demonstrations (about 10 s): with torch 2.13 the first start
    learns that the cabinet is never open (held-out loss 0.0, so only the coverage check notices); the start
    kept fires ``open`` and grounds ``open(cabinet)``. Without the firing bonus: with it, the first start already
    fires ``open`` (:func:`test_the_firing_bonus_grounds_open_in_the_first_start`)."""
    grounding = ground("collect_misplaced_items", 1, 20, firing_bonus=0.0)
    assert len(grounding.result.start_losses) == 2, "the first start should fail on coverage alone"
    assert grounding.result.unexplained == ()
    opened = np.array([atom[0] == "open" for atom in grounding.model.atoms])
    assert grounding.truth[:, opened].any() and grounding.accuracy(opened) >= 0.99


def test_the_firing_bonus_grounds_open_in_the_first_start() -> None:
    """The same demonstrations with the default config: the evidenced ``open`` firings are taken from the first
    round on, so no restart is needed."""
    grounding = ground("collect_misplaced_items", 1, 20)
    assert len(grounding.result.start_losses) == 1 and grounding.result.unexplained == ()
    opened = np.array([atom[0] == "open" for atom in grounding.model.atoms])
    assert grounding.accuracy(opened) >= 0.99


def test_true_atoms_explain_every_binding_of_a_faced_object(spec: TaskSpec) -> None:
    """Bindings named by the faced object (``open``, ``pick``, ...) are all fired by the true path."""
    episodes = list(demos(spec.key, spec.variant, DEMOS))
    model = build_symbolic_model(load_knowledge(spec.key), spec)
    evidenced = evidenced_bindings(episodes, model)
    assert unexplained_operators(evidenced, _true_paths(episodes, model), model) == ()


def test_an_abduction_that_opens_one_container_of_two_leaves_the_other_unexplained() -> None:
    """preparing_salad, seed 0, 100 demonstrations: abduction fired ``open`` for the cabinet but never for the
    refrigerator (every episode then stalled opening it); operator-level coverage saw ``open`` fire, the binding
    check sees ``open(electric_refrigerator_0)``."""
    spec = load_task("preparing_salad")
    episodes = list(demos(spec.key, "base", DEMOS))
    model = build_symbolic_model(load_knowledge(spec.key), spec)
    fridge = [
        e for e in range(len(model.edges)) if binding_label(model, e) == "open(electric_refrigerator_0)"
    ]
    assert fridge
    paths = []
    for states, fired in _true_paths(episodes, model):
        paths.append((states, np.where(np.isin(fired, fridge), -1, fired)))
    evidenced = evidenced_operators(episodes, model)
    assert unexplained_operators(evidenced, paths, model) == ()
    bindings = evidenced_bindings(episodes, model)
    assert unexplained_operators(evidenced | bindings, paths, model) == ("open(electric_refrigerator_0)",)
