"""ABIL diagnostics against the privileged truth: how well abduction recovered the demonstrations' FSM paths.

Abduction (:func:`~.training.abduce_episode`) returns, per demonstration, the FSM state of every step and the
edge fired after every action. :func:`true_path` reads the same two sequences from the episode's privileged
facts (the trace semantics of :func:`minibehavior_abil.spec.fsm.machine.follow`), and :func:`abduction_accuracy`
compares them. The learners never read these labels; only the diagnostics and the oracle row do.
"""

from __future__ import annotations

from collections.abc import Sequence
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
        ``episodes``, ``steps`` and ``firings`` (true firings).

    >>> import numpy as np
    >>> from minibehavior_abil.spec.knowledge.parse import load_knowledge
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
    if len(episodes) != len(abduced_paths):
        raise ValueError(f"{len(episodes)} episodes but {len(abduced_paths)} abduced paths")
    state_hits = node_hits = steps = exact = 0
    op_hits = bind_hits = union = firings = 0
    for episode, (states, fired) in zip(episodes, abduced_paths, strict=True):
        states, fired = np.asarray(states, dtype=np.int64), np.asarray(fired, dtype=np.int64)
        true_states, true_fired = true_path(episode, model)
        if states.shape != true_states.shape or fired.shape != true_fired.shape:
            raise ValueError(
                f"abduced path shapes {states.shape}, {fired.shape} do not match the episode's "
                f"{true_states.shape}, {true_fired.shape}"
            )
        match = states == true_states
        state_hits += int(match.sum())
        steps += len(states)
        exact += bool(match.all())
        if node_of_state is not None:
            node_hits += sum(
                t >= 0 and node_of_state[a] == node_of_state[t]
                for a, t in zip(states.tolist(), true_states.tolist(), strict=True)
            )
        labels = (getattr(episode, "privileged", None) or {}).get("operator")
        for t in np.flatnonzero((fired >= 0) | (true_fired != -1)):
            union += 1
            ref = int(true_fired[t])
            firings += ref != -1
            edge = int(fired[t])
            if edge < 0 or ref == -1:
                continue
            reference_op = (
                labels[t] if labels is not None else (model.edge_operator[ref] if ref >= 0 else None)
            )
            if model.edge_operator[edge] == reference_op:
                op_hits += 1
                bind_hits += ref >= 0 and tuple(model.edge_args[edge]) == tuple(model.edge_args[ref])
    out = {
        "state_accuracy": state_hits / steps if steps else float("nan"),
        "sequence_accuracy": exact / len(episodes) if episodes else float("nan"),
        "operator_accuracy": op_hits / union if union else 1.0,
        "binding_accuracy": bind_hits / union if union else 1.0,
        "episodes": len(episodes),
        "steps": steps,
        "firings": firings,
    }
    if node_of_state is not None:
        out["node_accuracy"] = node_hits / steps if steps else float("nan")
    return out
