"""The ABIL agent and its learners: ``abil-bc``, ``abil-dt`` and the diagnostic ``abil-oracle``.

At run time: f -> state filter (current FSM state) -> the edge the expert would take (the first knowledge-base
edge whose objects are observable and whose precondition holds, its arguments the nearest; :mod:`.choice`) ->
that operator's policy (BC or DT head, restricted to the operator's actions, conditioned on its argument
objects, with a loop breaker that never forces an interaction away from the target) -> primitive action.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from minibehavior_abil.learners.abil.choice import choose_edge, loop_breaker_mask, observable, target_in_front
from minibehavior_abil.learners.abil.operators import OperatorPolicies, train_operator_policies
from minibehavior_abil.learners.abil.symbolic import StateFilter, SymbolicModel, build_symbolic_model
from minibehavior_abil.learners.abil.training import (
    NUM_ROLES,
    abduction_rounds,
    make_perception,
    predict_atoms,
    segments,
    with_roles,
)
from minibehavior_abil.learners.base import load_checkpoint, resolve_device, save_checkpoint


@dataclass(frozen=True)
class AbilConfig:
    """Hyperparameters of ABIL (perception, abduction rounds, operator policies)."""

    head: str = "bc"
    """Operator policy head: ``bc`` or ``dt``."""
    oracle: bool = False
    """Use the true atoms instead of perception (the ``abil-oracle`` diagnostic row)."""
    rounds: int = 3
    """Abduction rounds (abduce, then refit perception)."""
    facing_weight: float = 1.0
    """Abduction evidence: cost of an edge firing while the agent does not face the operator's object."""
    forward_filter: bool = True
    """Run-time state filter never moves back past an observed effect (only descendants of its current best
    state stay possible). On by default: with 100 demonstrations it took Throw 1 -> 3 from 0.53 to 0.62 and
    changed no other measured task (Open 1 -> 3, sorting_books, making_tea, installing_a_printer, the oracle on
    collect_misplaced_items); off, a perception that later doubts an effect can send the agent back."""
    perception_steps: int = 300
    """Perception optimisation steps per round."""
    steps: int = 600
    """Optimisation steps of each operator policy."""
    d_model: int = 64
    """Width of every encoder."""
    layers: int = 1
    """Set-attention blocks in the encoders."""
    n_head: int = 2
    """Attention heads."""
    context: int = 10
    """DT head: timesteps per context window."""
    lr: float = 1e-3
    """AdamW learning rate."""
    batch_size: int = 64
    """Minibatch size (DT head: windows)."""
    seed: int = 0
    """Seeds every initialisation and minibatch."""
    device: str = "auto"
    """``auto`` (CUDA if available, else CPU), ``cpu`` or ``cuda[:i]``."""
    kb_perturbation: str = ""
    """Abduce and act with the task's KB perturbed by ``KIND:SEVERITY:SEED`` (``knowledge/_perturbations.yaml``;
    empty: the KB as written). The demonstrations still come from the expert with the correct KB."""


@dataclass(frozen=True)
class AbilBCConfig(AbilConfig):
    """ABIL with behaviour-cloning operator heads (``abil-bc``)."""


@dataclass(frozen=True)
class AbilDTConfig(AbilConfig):
    """ABIL with Decision-Transformer operator heads (``abil-dt``)."""

    head: str = "dt"
    batch_size: int = 32


@dataclass(frozen=True)
class AbilOracleConfig(AbilConfig):
    """ABIL with the true atoms in place of perception (diagnostic upper bound)."""

    oracle: bool = True


@dataclass
class EpisodeMemory:
    """What the agent remembers within one episode."""

    filter: StateFilter
    state: int = -1
    edge: int = -1
    last_action: int | None = None
    previous_obs: dict | None = None
    tried: dict[bytes, set[int]] = field(default_factory=dict)
    heads: dict[str, Any] = field(default_factory=dict)  # per-operator head state (DT contexts)


class AbilPolicy:
    """Perceive -> track the FSM state -> choose an operator and arguments -> act with its policy.

    Several episodes can run in lockstep (``reset_many`` / ``act_many``): perception and each operator head then
    make one forward pass for all of them.
    """

    def __init__(self, kb_key: str, config: AbilConfig, perception, operators: OperatorPolicies) -> None:
        self.kb_key, self.config, self.perception, self.operators = kb_key, config, perception, operators
        self.device = resolve_device(config.device)
        self.model: SymbolicModel | None = None
        self._task: tuple[str, str] | None = None
        self._correct = self._total = 0
        self._by_predicate: dict[str, list[int]] = {}  # predicate -> [correct, total]
        self._episodes: list[EpisodeMemory] = []

    def reset(self, task: Any | None = None) -> None:
        """Ground the knowledge base on the episode's task variant (object counts may differ from training)."""
        self.reset_many(task, 1)

    def reset_many(self, task: Any | None, count: int) -> None:
        """Start ``count`` episodes of ``task`` (one task variant) evaluated in lockstep."""
        from minibehavior_abil.spec.perturb.apply import knowledge_for

        if task is not None and (self.model is None or self._task != (task.key, task.variant)):
            self.model = build_symbolic_model(knowledge_for(task.key, self.config.kb_perturbation), task)
            self._task = (task.key, task.variant)
        if self.model is None:
            raise ValueError(
                "AbilPolicy.reset(task) needs the episode's TaskSpec the first time (to ground the KB)"
            )
        self._episodes = [
            EpisodeMemory(StateFilter(self.model, self.config.facing_weight, self.config.forward_filter))
            for _ in range(count)
        ]

    def act(self, obs: dict, info: dict | None = None) -> int:
        """One primitive action."""
        return self.act_many([0], [obs], [info])[0]

    def act_many(
        self, slots: Sequence[int], observations: Sequence[dict], infos: Sequence[dict | None]
    ) -> list[int]:
        """One primitive action for each of the episodes ``slots``."""
        episodes = [self._episodes[i] for i in slots]
        infos = list(infos) if infos is not None else [None] * len(slots)
        states, probs = self._states(episodes, observations, infos)
        for episode, state, p, obs in zip(episodes, states, probs, observations, strict=True):
            lost = episode.edge >= 0 and not observable(obs, self.model.edge_args[episode.edge])
            if state != episode.state or episode.edge < 0 or lost:
                episode.state, episode.tried, episode.heads = state, {}, {}
                episode.edge = choose_edge(self.model, state, obs, p > 0.5)
        actions = [0] * len(episodes)  # an episode with no edge left (accepting, or stuck) turns left
        groups: dict[str, list[int]] = {}
        for i, episode in enumerate(episodes):
            if episode.edge >= 0:
                groups.setdefault(self.model.edge_operator[episode.edge], []).append(i)
        for operator, members in groups.items():
            views = [with_roles(observations[i], self.model.edge_args[episodes[i].edge]) for i in members]
            keys = [_key(observations[i]) for i in members]
            legal = [
                self._untried(episodes[i], operator, key, observations[i])
                for i, key in zip(members, keys, strict=True)
            ]
            heads = [
                episodes[i].heads.setdefault(operator, self.operators.new_state(operator)) for i in members
            ]
            chosen = self.operators.act_many(operator, heads, views, legal)
            for i, key, action in zip(members, keys, chosen, strict=True):
                episodes[i].tried.setdefault(key, set()).add(action)
                actions[i] = action
        for episode, obs, action in zip(episodes, observations, actions, strict=True):
            episode.last_action, episode.previous_obs = action, obs
        return actions

    def _states(
        self, episodes: Sequence[EpisodeMemory], observations: Sequence[dict], infos: Sequence
    ) -> tuple[list[int], np.ndarray]:
        """The current FSM state of each episode (perception, one batched pass, then its state filter) and the
        atom probabilities (B, A) it was computed from.

        The oracle feeds the filter the true atoms instead of perception's probabilities, so a situation the
        knowledge base has no state for (say, a plate picked up by mistake) maps to the nearest state, as it
        would for a perfect perception.
        """
        model = self.model
        if self.config.oracle and all(info is not None and "facts" in info for info in infos):
            probs = np.array([model.atom_truth(info["facts"]) for info in infos], dtype=np.float64)
        else:
            stacked = {k: np.stack([np.asarray(o[k]) for o in observations]) for k in observations[0]}
            probs = predict_atoms(self.perception, stacked, model.atom_index, self.device)  # (B, A)
            for p, info in zip(probs, infos, strict=True):
                if info is not None and "facts" in info:  # diagnostics only: never used to act
                    self._score(p, info["facts"])
        states = []
        for episode, p in zip(episodes, probs, strict=True):
            cost = ((p[None, :] - model.truth) ** 2).sum(axis=1)
            states.append(episode.filter.update(cost, episode.last_action, episode.previous_obs))
        return states, probs

    def _untried(self, episode: EpisodeMemory, operator: str, key: bytes, obs: dict) -> np.ndarray | None:
        """The loop breaker's legal-action mask (None: all) in this observation (:mod:`.choice`)."""
        tried = episode.tried.setdefault(key, set())
        in_front = target_in_front(self.model, episode.edge, obs)
        mask = loop_breaker_mask(self.operators.masks.get(operator), tried, in_front)
        if mask is None:  # nothing tried, or everything: start over rather than stall
            tried.clear()
        return mask

    def _score(self, probs: np.ndarray, facts) -> None:
        truth = self.model.atom_truth(facts)
        right = (probs > 0.5) == truth
        self._correct += int(right.sum())
        self._total += truth.size
        for atom, ok in zip(self.model.atoms, right, strict=True):
            counts = self._by_predicate.setdefault(atom[0], [0, 0])
            counts[0] += int(ok)
            counts[1] += 1

    def grounding_accuracy(self) -> float:
        """Share of atoms f got right against the true atoms since the last call (NaN if none)."""
        value = self._correct / self._total if self._total else math.nan
        self._correct = self._total = 0
        return value

    def grounding_by_predicate(self) -> dict[str, float]:
        """Per predicate, the share of its atoms f got right since the last call (then reset)."""
        out = {pred: right / total for pred, (right, total) in sorted(self._by_predicate.items()) if total}
        self._by_predicate = {}
        return out


def _key(obs: dict) -> bytes:
    return b"".join(np.ascontiguousarray(obs[k]).tobytes() for k in ("objects", "agent", "carrying"))


class _AbilLearner:
    name = "abil"
    config_cls: type = AbilConfig

    def fit(self, episodes: Sequence, config: AbilConfig, progress=None, task=None) -> AbilPolicy:
        """Abduce, ground, segment and train the operator policies on the demonstrations of ``task``."""
        from minibehavior_abil.learners.abil.fit import fit_diagnostics, usable_demonstrations
        from minibehavior_abil.spec.perturb.apply import knowledge_for

        if task is None:
            raise ValueError("ABIL needs the task spec to ground its knowledge base")
        device = resolve_device(config.device)
        model = build_symbolic_model(knowledge_for(task.key, config.kb_perturbation), task)
        fit = fit_diagnostics(episodes, model, config.facing_weight)  # privileged: reported, never trained on
        episodes = usable_demonstrations(episodes, model)
        report = (
            (lambda stage, frac: progress(int(frac * config.steps), math.nan))
            if progress
            else (lambda s, f: None)
        )
        if episodes:
            perception, paths, history = abduction_rounds(episodes, model, config, device, report)
            parts = segments(episodes, paths, model)
        else:  # the KB explains no demonstration: nothing to learn from (the policy only turns)
            perception, parts, history = make_perception(config, device), [], []
        operators = train_operator_policies(parts, model.operator_actions, config, device)
        policy = AbilPolicy(task.key, config, perception, operators)
        policy.diagnostics = {
            "abduction_agreement": history,
            "segments": len(parts),
            "demos_used": len(episodes),
            **fit,
        }
        return policy

    def save(self, policy: AbilPolicy, path: str | Path, meta: dict | None = None) -> None:
        """Write perception and operator weights with the config."""
        state = {"perception": policy.perception.state_dict(), **policy.operators.state_dicts()}
        extra = {**(meta or {}), "kb": policy.kb_key, "operators": policy.operators.spec()}
        save_checkpoint(path, state, policy.config, extra)

    def load(self, path: str | Path, device: str = "cpu") -> AbilPolicy:
        """The policy saved by :meth:`save`."""
        ckpt = load_checkpoint(path)
        fields = {f.name for f in dataclasses.fields(self.config_cls)}
        config = self.config_cls(**{k: v for k, v in ckpt.config.items() if k in fields})
        config = dataclasses.replace(config, device=device)
        perception = make_perception(config, torch.device(device))
        perception.load_state_dict(ckpt.state_dict["perception"])
        operators = OperatorPolicies.from_state(
            ckpt.meta["operators"], ckpt.state_dict, config, torch.device(device)
        )
        return AbilPolicy(ckpt.meta["kb"], config, perception.eval(), operators)


class AbilBCLearner(_AbilLearner):
    """``abil-bc``."""

    name = "abil-bc"
    config_cls = AbilBCConfig


class AbilDTLearner(_AbilLearner):
    """``abil-dt``."""

    name = "abil-dt"
    config_cls = AbilDTConfig


class AbilOracleLearner(_AbilLearner):
    """``abil-oracle``: true atoms instead of perception, in training and at run time."""

    name = "abil-oracle"
    config_cls = AbilOracleConfig


__all__ = ["NUM_ROLES", "AbilBCLearner", "AbilDTLearner", "AbilOracleLearner", "AbilPolicy"]
