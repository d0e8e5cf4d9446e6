"""Whether an abduction explains every operator the demonstrations carry out.

An operator is *evidenced* by a demonstration when the demonstrated action is one that completes it and the
agent faces the operator's object (where it has one): the evidence :func:`.fit.abduce_demonstration` uses for
where its edges may fire. Abduction may still explain those steps without the operator when the knowledge base
lets an edge be skipped at no cost. An optional ``open`` edge whose atom no FSM node reads, for instance, is
skipped whenever f's untrained output for that atom is below 0.5. f then learns the atom is always false, and
the next abductions agree. The held-out loss cannot see it (the labels are self-consistent), but the agent has
no policy for that operator. A start that leaves an evidenced operator unexplained therefore counts as failed
(:func:`.training.abduction_rounds`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from minibehavior_abil.learners.abil.abduction import edge_allowed_from_actions
from minibehavior_abil.learners.abil.facing import step_facing_cost
from minibehavior_abil.learners.abil.symbolic import SymbolicModel


def evidenced_operators(episodes: Sequence, model: SymbolicModel) -> frozenset[str]:
    """The operators some demonstration carries out: an edge of theirs is permitted by the demonstrated action
    while the agent faces its object (facing evidence at full weight, whatever abduction's ``facing_weight``)."""
    evidenced: set[str] = set()
    for episode in episodes:
        actions = np.asarray(episode.actions)
        if not len(actions):
            continue
        allowed = edge_allowed_from_actions(actions, model.edge_actions)
        faced = step_facing_cost(model, episode.observations, len(actions), 1.0) == 0.0
        evidenced.update(model.edge_operator[e] for e in np.flatnonzero((allowed & faced).any(axis=0)))
    return frozenset(evidenced)


def unexplained_operators(
    evidenced: frozenset[str], paths: Sequence[tuple[np.ndarray, np.ndarray]], model: SymbolicModel
) -> tuple[str, ...]:
    """The evidenced operators that no abduced path (``(states, fired)`` per episode) fires, sorted."""
    fired = {model.edge_operator[e] for _, edges in paths for e in np.asarray(edges) if e >= 0}
    return tuple(sorted(evidenced - fired))
