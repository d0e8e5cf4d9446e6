"""Whether an abduction explains every operator the demonstrations carry out.

An operator is *evidenced* by a demonstration when the demonstrated action is one that completes it and the
agent faces the operator's object (where it has one): the evidence :func:`.fit.abduce_demonstration` uses for
where its edges may fire. Abduction may still explain those steps without the operator when the knowledge base
lets an edge be skipped at no cost. An optional ``open`` edge whose atom no FSM node reads, for instance, is
skipped whenever f's untrained output for that atom is below 0.5. f then learns the atom is always false, and
the next abductions agree. The held-out loss cannot see it (the labels are self-consistent), but the agent has
no policy for that operator. A start that leaves an evidenced operator unexplained therefore counts as failed
(:func:`.training.abduction_rounds`).

The same can happen to one *binding* of an operator that fires for others: abduction may explain ``open`` of
a cabinet and never of a refrigerator, and every episode then stalls opening a refrigerator perception believes
closed (the runs are in benchmarks/README.md, "Why the ABIL defaults are what they are"). Where an edge's only
argument is the object it faces (``open``, ``pick``, ``toggle_on``), the faced object names the binding the
demonstration carries out, so :func:`evidenced_bindings` checks those too.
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


def evidenced_bindings(episodes: Sequence, model: SymbolicModel) -> frozenset[str]:
    """The bindings (:func:`binding_label`) some demonstration carries out, of the edges whose only argument is
    the object they face: as :func:`evidenced_operators`, the faced object naming the binding."""
    single = np.array([model.edge_args[e] == (int(model.edge_face[e]),) for e in range(len(model.edges))])
    evidenced: set[str] = set()
    for episode in episodes:
        actions = np.asarray(episode.actions)
        if not len(actions) or not single.any():
            continue
        allowed = edge_allowed_from_actions(actions, model.edge_actions)
        faced = step_facing_cost(model, episode.observations, len(actions), 1.0) == 0.0
        edges = np.flatnonzero((allowed & faced).any(axis=0) & single)
        evidenced.update(binding_label(model, int(e)) for e in edges)
    return frozenset(evidenced)


def binding_label(model: SymbolicModel, edge: int) -> str:
    """``operator(object, ...)``: the edge's operator on its argument objects (named as in the atoms)."""
    names = _row_names(model)
    args = ", ".join(names.get(row, str(row)) for row in model.edge_args[edge])
    return f"{model.edge_operator[edge]}({args})"


def _row_names(model: SymbolicModel) -> dict[int, str]:
    """Object row -> name, read off the grounded atoms (their arguments and rows)."""
    names: dict[int, str] = {}
    for atom, index in zip(model.atoms, np.asarray(model.atom_index), strict=True):
        for name, row in zip(atom[1:], index[1:], strict=False):
            if row >= 0:
                names.setdefault(int(row), name)
    return names


def unexplained_operators(
    evidenced: frozenset[str], paths: Sequence[tuple[np.ndarray, np.ndarray]], model: SymbolicModel
) -> tuple[str, ...]:
    """The evidenced operators (and bindings, :func:`evidenced_bindings`) that no abduced path
    (``(states, fired)`` per episode) fires, sorted."""
    edges = {int(e) for _, fired in paths for e in np.asarray(fired) if e >= 0}
    fired = {model.edge_operator[e] for e in edges}
    if any("(" in key for key in evidenced):
        fired |= {binding_label(model, e) for e in edges}
    return tuple(sorted(evidenced - fired))
