"""ABIL training (the paper's Algorithm 1), generic over tasks: only the knowledge base and demonstrations.

1. Perception f (object rows -> atom probabilities) starts untrained.
2. Each round: abduce, for every demonstration, the FSM state sequence minimising the squared distance to
   f's outputs, with the demonstrated actions as evidence for where edges may fire (exact Viterbi); refit f
   to the abduced truth assignments. Repeat ``rounds`` times.
3. Cut every demonstration at the abduced edge firings: the steps up to a firing belong to that edge's
   operator, with its argument objects marked in a ``roles`` observation; train one policy per operator.
The oracle variant abduces with the true atoms in place of f (an upper bound of the symbolic route).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import torch

from minibehavior_abil.learners.abil.abduction import (
    abduce,
    cost_from_probabilities,
    edge_allowed_from_actions,
)
from minibehavior_abil.learners.abil.perception import PerceptionConfig, PerceptionNet, fit_perception
from minibehavior_abil.learners.abil.symbolic import PREDICATES, SymbolicModel, facing_cost, facing_rows
from minibehavior_abil.learners.modules import obs_to_tensors
from minibehavior_abil.spec.vocabulary import PREDICATE_ARITY

NUM_ROLES = 2


@dataclass
class Segment:
    """Steps ``start..stop-1`` of an episode, executing ``operator`` on the argument rows ``args``."""

    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    timesteps: np.ndarray
    operator: str
    args: tuple[int, ...]


def with_roles(obs: dict[str, np.ndarray], args: Sequence[int]) -> dict[str, np.ndarray]:
    """The operator's view: ``roles`` (T, N, 2) or (N, 2) mark its argument objects, and every other object
    keeps its geometry and state but loses its category (index 0, "some other object").

    This is the operator's focus: a policy that picks up the printer needs to know where things are, not what
    the things that are in the way are, so an unseen distractor looks like any other obstacle.
    """
    objects = np.array(obs["objects"], copy=True)
    roles = np.zeros((*objects.shape[:-1], NUM_ROLES), dtype=np.float32)
    for slot, row in enumerate(args[:NUM_ROLES]):
        roles[..., row, slot] = 1.0
    objects[..., 0] = np.where(roles.any(axis=-1), objects[..., 0], 0)
    return {**obs, "objects": objects, "roles": roles}


def stack_states(episodes: Sequence) -> dict[str, np.ndarray]:
    """Every state of every episode (T + 1 rows each), concatenated."""
    keys = episodes[0].observations.keys()
    return {k: np.concatenate([np.asarray(ep.observations[k]) for ep in episodes]) for k in keys}


def make_perception(config, device: torch.device) -> PerceptionNet:
    """A perception net sized by the ABIL config."""
    cfg = PerceptionConfig(
        d_model=config.d_model,
        lr=config.lr,
        steps=config.perception_steps,
        batch_size=config.batch_size,
        seed=config.seed,
        device=str(device),
    )
    return PerceptionNet(cfg, [PREDICATE_ARITY[p] for p in PREDICATES]).to(device)


@torch.no_grad()
def predict_atoms(
    net: PerceptionNet, obs: dict[str, np.ndarray], atom_index: np.ndarray, device
) -> np.ndarray:
    """f's probabilities (M, A) for M stacked states, in chunks."""
    atoms = torch.as_tensor(atom_index, device=device)
    n = len(obs["objects"])
    out = []
    for start in range(0, n, 512):
        chunk = {k: v[start : start + 512] for k, v in obs.items()}
        out.append(net(obs_to_tensors(chunk, device), atoms).cpu().numpy())
    return np.concatenate(out) if out else np.zeros((0, len(atom_index)))


def true_atoms(episode, model: SymbolicModel) -> np.ndarray:
    """Privileged truth (T + 1, A) of the model's atoms from the episode's stored facts (oracle only)."""
    from minibehavior_abil.data.episode import str_to_fact

    rows = [model.atom_truth({str_to_fact(f) for f in facts}) for facts in episode.privileged["facts"]]
    return np.asarray(rows, dtype=np.float32)


def abduce_episode(probs: np.ndarray, episode, model: SymbolicModel, facing_weight: float):
    """Exact abduction for one episode: (states (T+1,), fired edge per action (T,)).

    Evidence for where an edge fires: the demonstrated action must be one that completes its operator, and
    (softly, ``facing_weight``) the agent must face the operator's object in the observation it acted in.
    """
    actions = np.asarray(episode.actions)
    cost = cost_from_probabilities(probs, model.truth, np.ones_like(model.truth))
    allowed = edge_allowed_from_actions(actions, model.edge_actions)
    obs = {k: np.asarray(episode.observations[k])[: len(actions)] for k in ("objects", "mask", "agent")}
    edge_cost = facing_cost(model, facing_rows(obs), facing_weight) if facing_weight else None
    result = abduce(cost, [tuple(e) for e in model.edges], allowed, model.initial, model.accepting, edge_cost)
    return result.states, result.fired


def abduction_rounds(
    episodes: Sequence,
    model: SymbolicModel,
    config,
    device: torch.device,
    progress: Callable[[str, float], None],
) -> tuple[PerceptionNet, list[tuple[np.ndarray, np.ndarray]], list[float]]:
    """Algorithm 1: alternate exact abduction and fitting f. Returns f, the last abduction, per-round match."""
    net = make_perception(config, device)
    obs = stack_states(episodes)
    lengths = [len(ep.actions) + 1 for ep in episodes]
    bounds = np.cumsum([0, *lengths])
    atoms = torch.as_tensor(model.atom_index, device=device)
    oracle = [true_atoms(ep, model) for ep in episodes] if config.oracle else None
    history: list[float] = []
    paths: list[tuple[np.ndarray, np.ndarray]] = []
    for round_index in range(max(1, config.rounds)):
        probs = None if oracle else predict_atoms(net, obs, model.atom_index, device)
        paths = []
        for i, ep in enumerate(episodes):
            p = oracle[i] if oracle else probs[bounds[i] : bounds[i + 1]]
            paths.append(abduce_episode(p, ep, model, config.facing_weight))
        targets = np.concatenate([model.truth[states] for states, _ in paths]).astype(np.float32)
        if probs is not None:
            history.append(float(((probs > 0.5) == (targets > 0.5)).mean()))
        if config.oracle:
            break  # the oracle acts on the true atoms: perception is never used, so it is not trained
        stage = f"abduction round {round_index + 1}"
        fit_perception(net, obs_to_tensors(obs, device), atoms, torch.as_tensor(targets, device=device),
                       progress=lambda step, loss, stage=stage: progress(stage, step / config.perception_steps),
                       seed=config.seed + round_index)  # fmt: skip  # fresh minibatches every round
    return net, paths, history


def segments(
    episodes: Sequence, paths: Sequence[tuple[np.ndarray, np.ndarray]], model: SymbolicModel
) -> list[Segment]:
    """Cut each demonstration at its abduced edge firings into per-operator segments."""
    out = []
    for ep, (_, fired) in zip(episodes, paths, strict=True):
        start = 0
        for t, edge in enumerate(fired):
            if edge < 0:
                continue
            args = model.edge_args[edge]
            obs = with_roles({k: np.asarray(v)[start : t + 1] for k, v in ep.observations.items()}, args)
            rewards = np.zeros(t + 1 - start, dtype=np.float32)
            rewards[-1] = 1.0  # the operator's goal: its edge fires
            out.append(Segment(obs, np.asarray(ep.actions[start : t + 1]), rewards, np.arange(start, t + 1),
                               model.edge_operator[edge], args))  # fmt: skip
            start = t + 1
    return out
