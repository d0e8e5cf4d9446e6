"""ABIL diagnostics against the privileged truth: how well abduction recovered the demonstrations' FSM paths.

Abduction (:func:`~.training.abduce_episode`) returns, per demonstration, the FSM state of every step and the
edge fired after every action. :func:`true_path` reads the same two sequences from the episode's privileged
facts (the trace semantics of :func:`minibehavior_abil.spec.fsm.machine.follow`), and :func:`abduction_accuracy`
compares them. The learners never read these labels; only the diagnostics and the oracle row do.

The expert's own path is the truth, so comparing it with itself scores 1:

>>> from minibehavior_abil.spec.knowledge.kb import load_knowledge
>>> from minibehavior_abil.spec.task import load_task
>>> from minibehavior_abil.data.expert_episodes import expert_episode
>>> from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
>>> spec = load_task("installing_a_printer")
>>> model = build_symbolic_model(load_knowledge(spec.key), spec)
>>> ep = expert_episode(spec, 0)
>>> acc = abduction_accuracy([ep], [true_path(ep, model)], model)
>>> acc["state_accuracy"], acc["operator_accuracy"], acc["firings"]
(1.0, 1.0, 3)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from minibehavior_abil.learners.abil.symbolic import SymbolicModel

OUTSIDE = -1
"""True state of a step whose facts are not a state of the grounded FSM."""
UNEXPLAINED = -2
"""True edge of a step whose state change no edge permitted by the action explains."""


def true_path(episode: Any, model: SymbolicModel) -> tuple[np.ndarray, np.ndarray]:
    """The true ``(states (T+1,), fired (T,))`` of a demonstration, from ``episode.privileged["facts"]``.

    ``states[t]`` is the FSM state whose truth assignment equals the true atoms (:data:`OUTSIDE` if none);
    ``fired[t]`` is -1 if the state did not change between ``t`` and ``t + 1``, else the lowest-index edge from
    ``states[t]`` to ``states[t + 1]`` that ``actions[t]`` can make fire (:data:`UNEXPLAINED` if none), as in
    :func:`minibehavior_abil.spec.fsm.machine.follow`.
    """
    from minibehavior_abil.data.episode import str_to_fact

    privileged = getattr(episode, "privileged", None) or {}
    if "facts" not in privileged:
        raise ValueError("the episode has no privileged facts to compare against")
    actions = np.asarray(episode.actions, dtype=np.int64)
    states = np.array(
        [
            s if (s := model.state_from_facts({str_to_fact(f) for f in facts})) is not None else OUTSIDE
            for facts in privileged["facts"]
        ],
        dtype=np.int64,
    )
    fired = np.full(len(actions), -1, dtype=np.int64)
    for t, action in enumerate(actions):
        src, dst = states[t], states[t + 1]
        if src == dst:
            continue
        candidates = np.flatnonzero(
            (model.edges[:, 0] == src) & (model.edges[:, 1] == dst) & model.edge_actions[:, action]
        )
        fired[t] = candidates[0] if len(candidates) and src >= 0 and dst >= 0 else UNEXPLAINED
    return states, fired


@dataclass
class _Tally:
    """Running counts of :func:`abduction_accuracy` over the episodes compared so far."""

    episodes: int = 0
    steps: int = 0
    state_hits: int = 0
    node_hits: int = 0
    exact: int = 0
    """Episodes whose whole state sequence is right."""
    union: int = 0
    """Steps where the true or the abduced path fires an edge."""
    firings: int = 0
    op_hits: int = 0
    bind_hits: int = 0

    def rates(self, with_nodes: bool) -> dict[str, float]:
        """The shares and counts that :func:`abduction_accuracy` returns."""
        out = {
            "state_accuracy": self.state_hits / self.steps if self.steps else float("nan"),
            "sequence_accuracy": self.exact / self.episodes if self.episodes else float("nan"),
            "operator_accuracy": self.op_hits / self.union if self.union else 1.0,
            "binding_accuracy": self.bind_hits / self.union if self.union else 1.0,
            "episodes": self.episodes,
            "steps": self.steps,
            "firings": self.firings,
        }
        if with_nodes:
            out["node_accuracy"] = self.node_hits / self.steps if self.steps else float("nan")
        return out


def abduction_accuracy(
    episodes: Sequence[Any],
    abduced_paths: Sequence[tuple[np.ndarray, np.ndarray]],
    model: SymbolicModel,
    node_of_state: Sequence[str] | None = None,
) -> dict[str, float]:
    """Compare abduced paths with the true ones (:func:`true_path`) over every demonstration.

    Args:
        episodes: the demonstrations (with ``privileged["facts"]``; ``privileged["operator"]``, the expert's
            label of the operator executing in each state, is used as the reference operator when present).
        abduced_paths: ``(states (T+1,), fired (T,))`` per episode, as returned by
            :func:`~.training.abduction_rounds` or :func:`~.training.abduce_episode`.
        model: the symbolic model the paths index into.
        node_of_state: optional FSM node name of every state (``GroundFsm.node_of_state``; the model's state
            indices are the ground FSM's) to also report ``node_accuracy``.

    Returns:
        ``state_accuracy``: share of steps (T + 1 per episode) whose abduced state is the true state;
        ``sequence_accuracy``: share of episodes whose whole state sequence is right;
        ``operator_accuracy``: over the steps where the true or the abduced path fires an edge, the share where
        both fire and the abduced edge's operator is the reference operator;
        ``binding_accuracy``: the same, also requiring the abduced edge's argument rows to be the true edge's;
        ``node_accuracy`` (with ``node_of_state``): share of steps in the true state's node; and the counts
        ``episodes``, ``steps`` and ``firings`` (true firings). The module docstring has an example.
    """
    if len(episodes) != len(abduced_paths):
        raise ValueError(f"{len(episodes)} episodes but {len(abduced_paths)} abduced paths")
    tally = _Tally(episodes=len(episodes))
    for episode, (states, fired) in zip(episodes, abduced_paths, strict=True):
        states, fired = np.asarray(states, dtype=np.int64), np.asarray(fired, dtype=np.int64)
        true_states, true_fired = true_path(episode, model)
        _check_shapes(states, fired, true_states, true_fired)
        _count_states(tally, states, true_states, node_of_state)
        labels = (getattr(episode, "privileged", None) or {}).get("operator")
        _count_firings(tally, fired, true_fired, labels, model)
    return tally.rates(with_nodes=node_of_state is not None)


def _check_shapes(
    states: np.ndarray, fired: np.ndarray, true_states: np.ndarray, true_fired: np.ndarray
) -> None:
    """An abduced path must cover the same steps as the episode's true path."""
    if states.shape != true_states.shape or fired.shape != true_fired.shape:
        raise ValueError(
            f"abduced path shapes {states.shape}, {fired.shape} do not match the episode's "
            f"{true_states.shape}, {true_fired.shape}"
        )


def _count_states(
    tally: _Tally, states: np.ndarray, true_states: np.ndarray, node_of_state: Sequence[str] | None
) -> None:
    """Add one episode's state hits (and node hits, given the states' nodes) to ``tally``."""
    match = states == true_states
    tally.state_hits += int(match.sum())
    tally.steps += len(states)
    tally.exact += bool(match.all())
    if node_of_state is not None:
        tally.node_hits += sum(
            t >= 0 and node_of_state[a] == node_of_state[t]
            for a, t in zip(states.tolist(), true_states.tolist(), strict=True)
        )


def _count_firings(
    tally: _Tally,
    fired: np.ndarray,
    true_fired: np.ndarray,
    labels: Sequence[str] | None,
    model: SymbolicModel,
) -> None:
    """Add one episode's operator and binding hits, over the steps where either path fires, to ``tally``."""
    for t in np.flatnonzero((fired >= 0) | (true_fired != -1)):
        tally.union += 1
        ref = int(true_fired[t])
        tally.firings += ref != -1
        edge = int(fired[t])
        if edge < 0 or ref == -1:
            continue  # only one of the two paths fires here: a miss
        if model.edge_operator[edge] == _reference_operator(labels, model, int(t), ref):
            tally.op_hits += 1
            tally.bind_hits += ref >= 0 and tuple(model.edge_args[edge]) == tuple(model.edge_args[ref])


def _reference_operator(
    labels: Sequence[str] | None, model: SymbolicModel, step: int, ref: int
) -> str | None:
    """The operator executing at ``step``: the expert's label if the episode has them, else the true edge's
    (None where no edge explains the true change, :data:`UNEXPLAINED`)."""
    if labels is not None:
        return labels[step]
    return model.edge_operator[ref] if ref >= 0 else None
