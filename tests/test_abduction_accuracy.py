"""ABIL's abduction diagnostics on real expert demonstrations: abduction with the true atoms recovers the expert's
states, nodes, operators and arguments exactly, and ``abduction_accuracy`` counts a late or a wrong firing.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
from expert_demos import TASK, demos

from minibehavior_abil.data.episode import str_to_fact
from minibehavior_abil.learners.abil.agent import AbilOracleConfig
from minibehavior_abil.learners.abil.diagnostics import abduction_accuracy, true_path
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.learners.abil.training import abduction_rounds
from minibehavior_abil.spec.fsm.machine import follow, load_fsm
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.task import load_task

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def _oracle_abduction(task: str, variant: str, count: int = 3):
    spec = load_task(task, variant)
    episodes = list(demos(task, variant, count))
    model = build_symbolic_model(load_knowledge(task), spec)
    config = AbilOracleConfig(perception_max_epochs=1, device="cpu")
    paths = abduction_rounds(episodes, [], model, config, torch.device("cpu")).paths
    return spec, episodes, model, paths


def test_oracle_abduction_recovers_the_expert_paths(task_key: str) -> None:
    """With the true atoms, abduction finds exactly the expert's states, nodes, operators and arguments."""
    variants = {"opening_packages": "n3"}  # several packages: bindings are not trivial
    spec, episodes, model, paths = _oracle_abduction(task_key, variants.get(task_key, "base"))
    fsm = load_fsm(spec.key, spec.variant)
    assert model.atoms == fsm.atoms and np.array_equal(model.truth, fsm.truth)  # same state indices
    names = [name for name, _ in spec.instances()]
    for episode, (states, fired) in zip(episodes, paths, strict=True):
        facts = [{str_to_fact(f) for f in step} for step in episode.privileged["facts"]]
        trace = follow(fsm, facts, episode.actions)
        assert trace.accepted
        assert tuple(fsm.node_of_state[s] for s in states) == trace.nodes
        assert states.tolist() == list(trace.states) == episode.privileged["fsm_state"].tolist()
        assert fired.tolist() == list(trace.fired_edges)
        steps = np.flatnonzero(fired >= 0)
        assert len(steps) > 0
        for t in steps:
            assert model.edge_operator[fired[t]] == episode.privileged["operator"][t]
            assert [names[r] for r in model.edge_args[fired[t]]] == episode.privileged["args"][t]
    accuracy = abduction_accuracy(episodes, paths, model, fsm.node_of_state)
    assert accuracy["state_accuracy"] == accuracy["node_accuracy"] == 1.0
    assert (
        accuracy["operator_accuracy"] == accuracy["binding_accuracy"] == accuracy["sequence_accuracy"] == 1.0
    )
    assert accuracy["episodes"] == len(episodes)
    assert accuracy["firings"] == sum(int((f >= 0).sum()) for _, f in paths)


def test_abduction_accuracy_counts_a_late_or_wrong_firing() -> None:
    spec = load_task(TASK)
    model = build_symbolic_model(load_knowledge(TASK), spec)
    episode = demos()[0]
    states, fired = true_path(episode, model)
    assert (fired >= 0).sum() >= 2 and (fired >= -1).all()
    first = int(np.flatnonzero(fired >= 0)[0])
    assert first > 0
    # fire the first edge one step early: one state and two firing steps (the early and the true one) wrong
    early_states, early_fired = states.copy(), fired.copy()
    early_states[first] = states[first + 1]
    early_fired[first - 1], early_fired[first] = fired[first], -1
    firings = int((fired >= 0).sum())
    acc = abduction_accuracy([episode, episode], [(states, fired), (early_states, early_fired)], model)
    assert acc["state_accuracy"] == pytest.approx((2 * len(states) - 1) / (2 * len(states)))
    assert acc["sequence_accuracy"] == 0.5
    assert acc["operator_accuracy"] == pytest.approx((2 * firings - 1) / (2 * firings + 1))
    assert acc["firings"] == 2 * firings
    # a firing of the right step but another operator's edge
    other = next(
        e for e in range(len(model.edges)) if model.edge_operator[e] != model.edge_operator[fired[first]]
    )
    wrong_fired = fired.copy()
    wrong_fired[first] = other
    acc = abduction_accuracy([episode], [(states, wrong_fired)], model)
    assert acc["state_accuracy"] == 1.0  # the diagnostic scores states and edges separately
    assert acc["operator_accuracy"] == pytest.approx((firings - 1) / firings)
    with pytest.raises(ValueError, match="paths"):
        abduction_accuracy([episode], [], model)
