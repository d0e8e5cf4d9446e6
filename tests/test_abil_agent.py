"""The ABIL agent's choices (learners/abil/choice.py): edges chosen as the expert does, and a loop breaker
that never forces an interaction away from the operator's target.

collect_misplaced_items is the case that needs it: its gym shoe starts inside the closed cabinet (``mask`` 0),
so the pick of the shoe cannot be realised until the cabinet is opened.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest

from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.learners.abil.agent import AbilOracleConfig, AbilPolicy
from minibehavior_abil.learners.abil.choice import (
    INTERACTIONS,
    choose_edge,
    distance,
    loop_breaker_mask,
    realisable,
    target_in_front,
)
from minibehavior_abil.learners.abil.state_filter import StateFilter, descendants
from minibehavior_abil.learners.abil.symbolic import NUM_ACTIONS, SymbolicModel, build_symbolic_model
from minibehavior_abil.spec.knowledge.kb import load_knowledge

TASK = "collect_misplaced_items"
ITEMS = ("necklace_0", "notebook_0", "sock_0", "sock_1")  # every misplaced item but the shoe


@pytest.fixture(scope="module")
def world() -> tuple[HouseholdEnv, dict, dict, SymbolicModel, list[str]]:
    env = HouseholdEnv(TASK)
    obs, info = env.reset(seed=0)
    names = [name for name, _ in env.task.instances()]
    assert obs["mask"][names.index("gym_shoe_0")] == 0, "the shoe should start hidden in the closed cabinet"
    return env, obs, info, build_symbolic_model(load_knowledge(TASK), env.task), names


def _state(model: SymbolicModel, atoms: set) -> int:
    return model.state_of[frozenset(atoms)]


def _describe(model: SymbolicModel, edge: int, names: Sequence[str]) -> tuple:
    return (model.edge_operator[edge], *(names[r] for r in model.edge_args[edge]))


def test_hidden_objects_are_unreachable(world) -> None:
    _, obs, _, _, names = world
    assert distance(obs, [names.index("gym_shoe_0")]) == math.inf
    assert math.isfinite(distance(obs, [names.index("sock_0")]))


def test_an_edge_on_a_hidden_object_is_skipped_for_the_next_one(world) -> None:
    """Only the shoe is left to pick and it is hidden: the agent opens the cabinet, as the expert does."""
    _, obs, _, model, names = world
    state = _state(model, {("handsfree",), *(("ontop", item, "table_0") for item in ITEMS)})
    atoms = model.truth[state]
    outgoing = [_describe(model, e, names) for e in model.outgoing(state)]
    assert outgoing[0] == ("pick", "gym_shoe_0"), "the KB's first edge is the pick the agent must skip"
    assert _describe(model, choose_edge(model, state, obs, atoms), names) == ("open", "cabinet_0")


def test_the_pick_comes_back_once_the_object_is_seen(world) -> None:
    _, obs, _, model, names = world
    shoe, cabinet = names.index("gym_shoe_0"), names.index("cabinet_0")
    state = _state(
        model, {("handsfree",), ("open", "cabinet_0"), *(("ontop", item, "table_0") for item in ITEMS)}
    )
    seen = {k: np.array(v, copy=True) for k, v in obs.items()}
    seen["mask"][shoe] = 1
    seen["objects"][shoe, 1:4] = (*obs["objects"][cabinet, 1:3], 0)
    assert _describe(model, choose_edge(model, state, seen, model.truth[state]), names) == (
        "pick",
        "gym_shoe_0",
    )


def test_an_edge_whose_precondition_fails_is_skipped(world) -> None:
    """With the hands perceived full, no pick is realisable, and a visible object is still preferred."""
    _, obs, _, model, names = world
    state = model.initial[0]
    picks = [e for e in model.outgoing(state) if model.edge_operator[e] == "pick"]
    full_hands = model.truth[state].copy()
    full_hands[model.atoms.index(("handsfree",))] = False
    assert picks and not any(realisable(model, e, obs, full_hands) for e in picks)
    chosen = choose_edge(model, state, obs, model.truth[state])
    assert model.edge_operator[chosen] == "pick" and names[model.edge_args[chosen][0]] != "gym_shoe_0"


def test_loop_breaker_allows_only_movements_away_from_the_target() -> None:
    allowed = np.zeros(NUM_ACTIONS, dtype=bool)
    allowed[[Action.left, Action.right, Action.forward, Action.pickup_0, Action.pickup_1]] = True
    assert loop_breaker_mask(allowed, set(), in_front=False) is None  # nothing tried: the policy decides
    away = loop_breaker_mask(allowed, {int(Action.forward)}, in_front=False)
    assert away is not None and not (away & INTERACTIONS).any()
    assert away.tolist() == [i in (Action.left, Action.right) for i in range(NUM_ACTIONS)]
    facing = loop_breaker_mask(allowed, {int(Action.pickup_0)}, in_front=True)
    assert facing is not None and facing[Action.pickup_1] and not facing[Action.pickup_0]
    assert loop_breaker_mask(allowed, {0, 1, 2}, in_front=False) is None  # nothing left: start over


def test_target_in_front_for_facing_and_beside_operators(world) -> None:
    _, obs, _, model, names = world
    pick_sock = next(e for e in range(len(model.edges)) if _describe(model, e, names) == ("pick", "sock_1"))
    x, y = (int(v) for v in obs["objects"][names.index("sock_1"), 1:3])
    facing = dict(obs, agent=np.array([x - 1, y, 0], dtype=np.int16))
    assert target_in_front(model, pick_sock, facing)
    assert not target_in_front(model, pick_sock, dict(obs, agent=np.array([x - 1, y, 2], dtype=np.int16)))
    beside = dict(model.__dict__)
    beside["edge_beside"] = np.ones(len(model.edges), dtype=bool)
    model_beside = SymbolicModel(**beside)
    walkable = dict(facing, agent=np.array([x - 2, y, 0], dtype=np.int16), surroundings=np.ones(4))
    assert target_in_front(model_beside, pick_sock, walkable)  # faces the floor cell left of the sock
    assert not target_in_front(model_beside, pick_sock, facing)  # faces the sock itself
    blocked = dict(walkable, surroundings=np.zeros(4))
    assert not target_in_front(model_beside, pick_sock, blocked)


class PreferenceOperators:
    """A stand-in for the trained operator heads: always the first legal action of a fixed preference."""

    def __init__(self, preference: Sequence[int]) -> None:
        self.preference = [int(a) for a in preference]
        mask = np.zeros(NUM_ACTIONS, dtype=bool)
        mask[self.preference] = True
        self.masks = {"pick": mask, "place_on": mask, "open": mask}

    def new_state(self, operator: str) -> None:
        return None

    def act_many(self, operator, states, observations, legal) -> list[int]:
        return [next(a for a in self.preference if m is None or m[a]) for m in legal]


def test_the_loop_breaker_never_forces_an_interaction(world) -> None:
    """A policy whose move made no progress: the breaker takes its next-best movement, not its pickup."""
    env, obs, info, model, _ = world
    preference = [Action.forward, Action.pickup_0, Action.left, Action.right]
    policy = AbilPolicy(TASK, AbilOracleConfig(device="cpu"), None, PreferenceOperators(preference))
    policy.reset(env.task)
    first = policy.act(obs, info)
    assert first == Action.forward
    edge = policy._episodes[0].edge
    assert not target_in_front(model, edge, obs), "the test needs the target away from the agent"
    again = policy.act(obs, info)  # the same observation: the forward step made no progress
    assert again == Action.left  # the old breaker chose pickup_0, a wrong-object interaction


@pytest.mark.parametrize("forward_only", [False, True])
def test_forward_filter_never_moves_back_past_an_observed_effect(forward_only: bool) -> None:
    """Perception sees the package open right after ``open``, then doubts it: plain Viterbi falls back to
    "nothing opened"; the forward-only filter stays in the opened state."""
    env = HouseholdEnv("opening_packages", "n1")
    model = build_symbolic_model(load_knowledge("opening_packages"), env.task)
    closed, opened = model.initial[0], model.state_of[frozenset({("open", "package_0")})]

    def cost(p_open: float) -> np.ndarray:
        return ((np.array([p_open]) - model.truth) ** 2).sum(axis=1)

    state_filter = StateFilter(model, forward_only=forward_only)
    assert state_filter.update(cost(0.0), None) == closed
    assert state_filter.update(cost(1.0), int(Action.open)) == opened
    later = [state_filter.update(cost(0.0), int(Action.left)) for _ in range(3)]
    assert later == ([opened] * 3 if forward_only else [closed] * 3)


def test_descendants_follow_the_edges() -> None:
    env = HouseholdEnv("opening_packages", "base")
    model = build_symbolic_model(load_knowledge("opening_packages"), env.task)
    start = model.initial[0]
    assert descendants(model, start).all()  # every state is reachable from the start
    for accepting in model.accepting:
        reach = descendants(model, accepting)
        assert reach[accepting] and not reach[start]
