"""The knowledge bases agree with the engine: expert trajectories follow each task's FSM, edge for edge.

For every (task, variant) and seed, the true facts of the expert's trajectory must follow the ground FSM from an
initial to an accepting state (:func:`follow` never leaves), every fired edge must be the one the expert was
executing (same operator and arguments, fired by one of its effect actions), and the expert may only use the
actions its operator allows. Plus: bounded state spaces, exact abduction recovers the path from perfect
perception, and property tests of :func:`follow` on small synthetic FSMs.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.experts.expert import Decision, KnowledgeExpert
from minibehavior_abil.learners.abil.abduction import abduce, edge_allowed_from_actions
from minibehavior_abil.spec.fsm.machine import follow, load_fsm
from minibehavior_abil.spec.fsm.model import GroundEdge, GroundFsm
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.task import TaskSpec, load_task

SEEDS = range(10)
MAX_STATES = 20_000


def _trajectory(spec: TaskSpec, seed: int) -> tuple[list, list[int], list[Decision]]:
    """True facts (T + 1), actions (T) and the expert's decision at every step of one expert episode."""
    env = HouseholdEnv(spec)
    expert = KnowledgeExpert.for_spec(spec)
    _, info = env.reset(seed=seed)
    expert.reset()
    facts, actions, decisions = [info["facts"]], [], []
    done = False
    while not done:
        action = expert.act(env.world, info["facts"])
        assert expert.decision is not None
        decisions.append(expert.decision)
        _, _, terminated, truncated, info = env.step(action)
        facts.append(info["facts"])
        actions.append(action)
        done = terminated or truncated
    assert info["success"], f"{spec.key}/{spec.variant} seed {seed}: expert failed"
    return facts, actions, decisions


def test_expert_trajectories_follow_the_fsm(spec: TaskSpec) -> None:
    fsm, kb = load_fsm(spec.key, spec.variant), load_knowledge(spec.key)
    for seed in SEEDS:
        facts, actions, decisions = _trajectory(spec, seed)
        trace = follow(fsm, facts, actions)
        assert trace.left_at is None, f"seed {seed}: left the FSM at step {trace.left_at}"
        assert trace.accepted and trace.states[0] in fsm.initial_states
        assert list(trace.states[:-1]) == [d.state for d in decisions]
        for t, (edge, decision) in enumerate(zip(trace.fired_edges, decisions, strict=True)):
            if decision.edge >= 0:
                assert actions[t] in kb.edges[fsm.edges[decision.edge].lifted].actions
            if edge < 0:
                continue
            fired = fsm.edges[edge]
            assert (fired.operator, fired.args) == (decision.operator, decision.args), f"seed {seed} step {t}"
            assert edge == decision.edge and actions[t] in fired.effect_actions


def test_ground_state_spaces_are_small_and_consistent(spec: TaskSpec) -> None:
    fsm = load_fsm(spec.key, spec.variant)
    assert 1 <= len(fsm.states) < MAX_STATES
    assert fsm.truth.shape == (len(fsm.states), len(fsm.atoms))
    assert fsm.edge_action_matrix().shape == (len(fsm.edges), 15)
    assert all(src != dst for src, dst in fsm.edge_pairs())
    for s, state in enumerate(fsm.states):
        assert {fsm.atoms[a] for a in np.flatnonzero(fsm.truth[s])} == set(state)
        assert fsm.classify(state) == fsm.node_of_state[s]
    assert set(fsm.node_of_state[s] for s in fsm.accepting_states) <= set(load_knowledge(spec.key).accepting)


@pytest.mark.parametrize("key", ["sorting_books", "making_tea", "laying_wood_floors", "cleaning_shoes"])
def test_abduction_recovers_the_expert_path_from_perfect_perception(key: str) -> None:
    fsm = load_fsm(key)
    facts, actions, _ = _trajectory(load_task(key), seed=3)
    trace = follow(fsm, facts, actions)
    observed = np.array([[a in f for a in fsm.atoms] for f in facts], dtype=float)
    cost = ((observed[:, None, :] - fsm.truth[None, :, :].astype(float)) ** 2).sum(-1)
    allowed = edge_allowed_from_actions(np.array(actions), fsm.edge_action_matrix())
    result = abduce(cost, fsm.edge_pairs(), allowed, list(fsm.initial_states), list(fsm.accepting_states))
    assert result.total_cost == 0.0
    assert result.states.tolist() == list(trace.states)


# ------------------------------------------------------------------------------------------ synthetic FSMs
@st.composite
def _walks(draw: st.DrawFn) -> tuple[GroundFsm, list[int], list[int], list[int]]:
    """A random FSM over subsets of a few atoms, and a random walk (states, fired edges, actions) on it."""
    num_atoms = draw(st.integers(2, 5))
    atoms = tuple(("p", f"o{i}") for i in range(num_atoms))
    size = draw(st.integers(2, min(2**num_atoms, 8)))
    states = tuple(frozenset(atoms[j] for j in range(num_atoms) if i >> j & 1) for i in range(size))
    pairs = draw(
        st.lists(
            st.tuples(st.integers(0, size - 1), st.integers(0, size - 1)).filter(lambda p: p[0] != p[1]),
            min_size=1,
            max_size=12,
            unique=True,
        )
    )
    edges = tuple(
        GroundEdge(a, b, f"op{e}", (f"o{e}",), frozenset(draw(st.sets(st.integers(3, 14), min_size=1))))
        for e, (a, b) in enumerate(pairs)
    )
    tracked = (*atoms, ("q", "never"))  # a tracked atom that no state contains
    fsm = GroundFsm("synthetic", "base", tracked, states, ("n",), ("n",) * size, edges, (0,), (size - 1,))
    walk, fired, actions = [0], [], []
    for _ in range(draw(st.integers(0, 10))):
        out = fsm.out_edge_indices(walk[-1])
        if out and draw(st.booleans()):
            e = draw(st.sampled_from(out))
            fired.append(e)
            actions.append(draw(st.sampled_from(sorted(edges[e].effect_actions))))
            walk.append(edges[e].dst)
        else:
            fired.append(-1)
            actions.append(draw(st.integers(0, 14)))
            walk.append(walk[-1])
    return fsm, walk, fired, actions


@settings(max_examples=150, deadline=None)
@given(_walks())
def test_follow_recovers_random_walks(case: tuple[GroundFsm, list[int], list[int], list[int]]) -> None:
    fsm, walk, fired, actions = case
    noise = {("untracked", "x")}
    facts = [set(fsm.states[s]) | noise for s in walk]
    trace = follow(fsm, facts, actions)
    assert trace.left_at is None
    assert list(trace.states) == walk and list(trace.fired_edges) == fired
    assert list(trace.bindings) == [None if e < 0 else fsm.edges[e].args for e in fired]
    assert trace.accepted == (walk[-1] == len(fsm.states) - 1)
    assert follow(fsm, facts).states == trace.states  # without actions the same (edges are unique per pair)


@settings(max_examples=100, deadline=None)
@given(_walks(), st.data())
def test_follow_reports_where_a_sequence_leaves(case: tuple, data: st.DataObject) -> None:
    fsm, walk, fired, actions = case
    facts = [set(fsm.states[s]) for s in walk]
    cut = data.draw(st.integers(0, len(walk) - 1))
    facts[cut] = facts[cut] | {("q", "never")}  # a symbolic state outside the FSM
    assert follow(fsm, facts, actions).left_at == cut
    changes = [t for t, e in enumerate(fired) if e >= 0]
    if changes:
        t = data.draw(st.sampled_from(changes))
        wrong = [a for a in range(15) if a not in fsm.edges[fired[t]].effect_actions]
        if wrong and len(fsm.edges_between(walk[t], walk[t + 1])) == 1:
            bad = list(actions)
            bad[t] = wrong[0]
            assert follow(fsm, [set(fsm.states[s]) for s in walk], bad).left_at == t + 1
