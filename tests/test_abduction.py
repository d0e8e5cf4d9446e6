"""Exact abduction by dynamic programming, checked against brute-force enumeration on tiny random FSMs."""

from __future__ import annotations

import numpy as np
import pytest
from brute_force import brute_force_abduce
from hypothesis import given, settings
from hypothesis import strategies as st

from minibehavior_abil.learners.abil.abduction import (
    AbductionError,
    AbductionResult,
    abduce,
    cost_from_probabilities,
    edge_allowed_from_actions,
    path_cost,
)


@st.composite
def fsms(draw: st.DrawFn) -> dict:
    """A random grounded FSM (S <= 5, E <= 8) over T <= 6 steps, with random costs and evidence."""
    s = draw(st.integers(1, 5))
    t = draw(st.integers(1, 6))
    pairs = [(a, b) for a in range(s) for b in range(s) if a != b]
    edges = draw(st.lists(st.sampled_from(pairs), max_size=8)) if pairs else []
    e = len(edges)
    finite = st.floats(0.0, 10.0, allow_nan=False, width=32)
    cost = np.array(draw(st.lists(finite, min_size=t * s, max_size=t * s)))
    forbidden = np.array(draw(st.lists(st.integers(0, 9), min_size=t * s, max_size=t * s))) == 0
    cost[forbidden] = np.inf  # about one state in ten is ruled out at a step
    allowed = np.array(draw(st.lists(st.booleans(), min_size=(t - 1) * e, max_size=(t - 1) * e)), dtype=bool)
    edge_cost = None
    if draw(st.booleans()):
        edge_cost = np.array(draw(st.lists(finite, min_size=(t - 1) * e, max_size=(t - 1) * e))).reshape(
            t - 1, e
        )
    return {
        "cost": cost.reshape(t, s),
        "edges": edges,
        "edge_allowed": allowed.reshape(t - 1, e),
        "initial": draw(st.lists(st.integers(0, s - 1), min_size=1, max_size=s, unique=True)),
        "accepting": draw(st.lists(st.integers(0, s - 1), min_size=1, max_size=s, unique=True)),
        "edge_cost": edge_cost,
    }


def assert_consistent(result: AbductionResult, problem: dict) -> None:
    """The path starts in an initial state, ends accepting, fires only allowed edges, and costs what it says."""
    states, fired = result.states, result.fired
    t = problem["cost"].shape[0]
    assert states.shape == (t,) and fired.shape == (t - 1,)
    assert states[0] in problem["initial"] and states[-1] in problem["accepting"]
    for step, edge in enumerate(fired):
        if edge < 0:
            assert states[step] == states[step + 1]
        else:
            assert tuple(problem["edges"][edge]) == (states[step], states[step + 1])
            assert problem["edge_allowed"][step, edge]
    cost = path_cost(problem["cost"], states, fired, problem["edge_cost"])
    assert np.isclose(cost, result.total_cost, rtol=1e-9, atol=1e-9)


@settings(max_examples=300, deadline=None)
@given(fsms())
def test_abduce_matches_brute_force(problem: dict) -> None:
    try:
        expected = brute_force_abduce(**problem)
    except AbductionError:
        with pytest.raises(AbductionError):
            abduce(**problem)
        return
    result = abduce(**problem)
    assert np.isclose(result.total_cost, expected.total_cost, rtol=1e-9, atol=1e-9)
    assert_consistent(result, problem)
    assert_consistent(expected, problem)
    again = abduce(**problem)  # deterministic
    assert np.array_equal(again.states, result.states) and np.array_equal(again.fired, result.fired)


@st.composite
def noisy_demonstrations(draw: st.DrawFn) -> tuple[dict, np.ndarray]:
    """An FSM, a true consistent path through it, and a cost from its truth assignments plus small noise."""
    s, a = draw(st.integers(1, 5)), 3
    t = draw(st.integers(1, 6))
    pairs = [(x, y) for x in range(s) for y in range(s) if x != y]
    edges = draw(st.lists(st.sampled_from(pairs), max_size=8)) if pairs else []
    # the true path: from a random initial state, stay or fire a random outgoing edge at each step
    state = draw(st.integers(0, s - 1))
    truth_path, allowed = [state], np.zeros((t - 1, len(edges)), dtype=bool)
    for step in range(t - 1):
        out = [i for i, (src, _) in enumerate(edges) if src == state]
        edge = draw(st.sampled_from([-1, *out]))
        if edge >= 0:
            allowed[step, edge] = True
            state = edges[edge][1]
        truth_path.append(state)
    allowed |= np.array(
        draw(st.lists(st.booleans(), min_size=allowed.size, max_size=allowed.size)), bool
    ).reshape(allowed.shape)
    # distinct truth assignments over A atoms; each state constrains all atoms
    codes = draw(st.permutations(range(2**a)))[:s]
    truth = np.array([[(c >> i) & 1 for i in range(a)] for c in codes], dtype=bool)
    noise = np.array(draw(st.lists(st.floats(-0.1, 0.1), min_size=t * a, max_size=t * a))).reshape(t, a)
    probs = np.clip(truth[truth_path].astype(float) + noise, 0.0, 1.0)
    others = draw(st.lists(st.integers(0, s - 1), max_size=s))
    problem = {
        "cost": cost_from_probabilities(probs, truth, np.ones_like(truth)),
        "edges": edges,
        "edge_allowed": allowed,
        "initial": sorted({truth_path[0], *draw(st.lists(st.integers(0, s - 1), max_size=s))}),
        "accepting": sorted({truth_path[-1], *others}),
    }
    return problem, np.array(truth_path)


@settings(max_examples=300, deadline=None)
@given(noisy_demonstrations())
def test_abduce_recovers_the_true_states_under_small_noise(case: tuple[dict, np.ndarray]) -> None:
    problem, truth_path = case
    result = abduce(**problem)
    assert np.array_equal(result.states, truth_path)
    assert_consistent(result, {**problem, "edge_cost": None})


def test_no_consistent_path_raises() -> None:
    cost = np.zeros((3, 2))
    with pytest.raises(AbductionError, match="no consistent path"):
        abduce(cost, [(0, 1)], np.zeros((2, 1), dtype=bool), initial=[0], accepting=[1])
    with pytest.raises(AbductionError):
        abduce(np.array([[np.inf, 0.0]]), [], np.zeros((0, 0), dtype=bool), initial=[0], accepting=[0, 1])
    with pytest.raises(AbductionError):
        brute_force_abduce(cost, [(0, 1)], np.zeros((2, 1), dtype=bool), initial=[0], accepting=[1])


def test_tie_breaking_prefers_staying_then_the_lower_edge() -> None:
    cost = np.zeros((3, 2))
    # two parallel edges, both allowed at both steps: the lower index fires, and staying wins every tie in
    # the backward pass, so the edge fires at its earliest possible step
    result = abduce(cost, [(0, 1), (0, 1)], np.ones((2, 2), dtype=bool), initial=[0], accepting=[1])
    assert result.states.tolist() == [0, 1, 1] and result.fired.tolist() == [0, -1]
    assert abduce(
        cost, [(0, 1)], np.ones((2, 1), dtype=bool), initial=[0], accepting=[0, 1]
    ).fired.tolist() == [
        -1,
        -1,
    ]


def test_single_step_and_edge_costs() -> None:
    result = abduce(
        np.array([[2.0, 1.0]]), [(0, 1)], np.zeros((0, 1), dtype=bool), initial=[0, 1], accepting=[0, 1]
    )
    assert result.states.tolist() == [1] and result.total_cost == 1.0
    cost = np.array([[0.0, 5.0, 5.0], [5.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    edges = [(0, 1), (0, 2)]
    edge_cost = np.array([[3.0, 1.0], [3.0, 1.0]])
    result = abduce(cost, edges, np.ones((2, 2), dtype=bool), [0], [1, 2], edge_cost)
    assert result.states.tolist() == [0, 2, 2] and result.total_cost == 1.0


@pytest.mark.parametrize(
    ("edges", "allowed", "initial", "match"),
    [
        ([(0, 0)], np.ones((1, 1), bool), [0], "self-loop"),
        ([(0, 2)], np.ones((1, 1), bool), [0], "endpoints"),
        ([(0, 1)], np.ones((2, 1), bool), [0], "edge_allowed"),
        ([(0, 1)], np.ones((1, 1), bool), [], "initial"),
    ],
)
def test_malformed_inputs_raise_value_error(edges, allowed, initial, match) -> None:
    with pytest.raises(ValueError, match=match):
        abduce(np.zeros((2, 2)), edges, allowed, initial, [1])


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 6), st.integers(1, 5), st.integers(0, 6), st.integers(0, 2**32 - 1))
def test_cost_from_probabilities_matches_a_direct_sum(t: int, s: int, a: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    probs = rng.random((t, a))
    truth, mask = rng.random((s, a)) < 0.5, rng.random((s, a)) < 0.5
    direct = np.array(
        [
            [sum((probs[i, k] - truth[j, k]) ** 2 for k in range(a) if mask[j, k]) for j in range(s)]
            for i in range(t)
        ]
    )
    np.testing.assert_allclose(cost_from_probabilities(probs, truth, mask), direct, atol=1e-12)


def test_edge_allowed_from_actions() -> None:
    edge_actions = np.zeros((2, 15), dtype=bool)
    edge_actions[0, 3] = True  # toggle
    edge_actions[1, [12, 13, 14]] = True  # drop_*
    allowed = edge_allowed_from_actions(np.array([2, 3, 13]), edge_actions)
    assert allowed.tolist() == [[False, False], [True, False], [False, True]]
