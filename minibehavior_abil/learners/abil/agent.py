"""The ABIL agent and its learners: ``abil-bc``, ``abil-dt`` and the diagnostic ``abil-oracle``.

At run time: f -> state filter (current FSM state) -> the edge the expert would take (the first knowledge-base
edge whose objects are observable and whose precondition holds, its arguments the nearest; :mod:`.choice`) ->
that operator's policy (BC or DT head, restricted to the operator's actions, conditioned on its argument
objects, with a loop breaker that never forces an interaction away from the target) -> primitive action.

The learners' hyperparameters (:class:`AbilConfig` and one subclass per learner row) come first.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import torch
from pydantic.dataclasses import dataclass as pydantic_dataclass

from minibehavior_abil.learners.abil.choice import (
    choose_edge,
    front_mask,
    loop_breaker_mask,
    observable,
    target_in_front,
)
from minibehavior_abil.learners.abil.operators import (
    OperatorPolicies,
    train_operator_policies,
    with_roles,
)
from minibehavior_abil.learners.abil.perception import PerceptionVocabulary, make_perception, predict_atoms
from minibehavior_abil.learners.abil.state_filter import StateFilter
from minibehavior_abil.learners.abil.symbolic import SymbolicModel, build_symbolic_model
from minibehavior_abil.learners.abil.training import abduce_and_segment
from minibehavior_abil.learners.base import LearnerConfig, ProgressFn
from minibehavior_abil.learners.checkpoints import load_checkpoint, save_checkpoint
from minibehavior_abil.learners.modules import resolve_device
from minibehavior_abil.learners.settings import STRICT, Count, Depth, LearningRate, NonNegative
from minibehavior_abil.learners.switches import Grounding

Head = Literal["bc", "dt"]


@pydantic_dataclass(frozen=True, config=STRICT)
class AbilConfig(LearnerConfig):
    """Hyperparameters of ABIL (perception, abduction rounds, operator policies); the shared ones (widths,
    optimiser, the epoch budget of every operator head) are :class:`~minibehavior_abil.learners.base.LearnerConfig`'s.

    The runs behind the defaults are in benchmarks/README.md, "Why the ABIL defaults are what they are".
    """

    head: Head = "bc"
    """Operator policy head: ``bc`` or ``dt`` (see ``operators.HEADS``)."""
    oracle: bool = False
    """Use the true atoms instead of perception (the ``abil-oracle`` diagnostic row)."""
    rounds: Count = 3
    """Abduction rounds (abduce, then refit perception) per start."""
    max_rounds: Count = 10
    """Rounds a start may have in all: past ``rounds`` it goes on while its held-out loss is above
    ``restart_loss`` and still falls by a tenth or more per round. Why: a grounding that converges slowly is
    then given the rounds it needs instead of being judged failed at ``rounds``; 10 bounds what a loss that
    creeps down can cost."""
    restarts: Depth = 3
    """Fresh perception starts tried after the first while the kept start failed: its last held-out loss is
    above ``restart_loss``, or its abduction leaves an operator the demonstrations carry out unexplained
    (:mod:`.coverage`). The start explaining the most operators, then with the lowest loss, is kept. Why:
    abduction from an untrained f can settle on labels that no f fits, or on self-consistent labels that skip
    an optional edge, and a fresh start (other initial weights) usually does not; a start that converges ends
    the search, so the restarts cost nothing on the usual fit, and 3 make a failure in every start rare."""
    restart_loss: NonNegative = 0.05
    """Held-out perception loss (mean binary cross-entropy on the abduced labels of the held-out training
    demonstrations) above which a start counts as failed. Why 0.05: it lies in the gap between the losses of
    converged fits and of failed groundings, which are several times apart."""
    facing_weight: NonNegative = 1.0
    """Abduction evidence: cost of an edge firing while the agent does not face the operator's object."""
    firing_bonus: NonNegative = 0.9
    """Abduction evidence: cost taken off an edge firing on a step that evidences it (its operator's completing
    action while the agent faces its object). Without it staying is free and an uninformed f abduces the path
    with the fewest firings; below 1 (one atom wrong for one step), so the true atoms' path stays the best."""
    forward_filter: bool = True
    """Whether the run-time state filter never moves back past an observed effect (only descendants of its
    current best state stay possible). Off, a perception that later doubts an effect it saw can send the agent
    back to redo it. On by default, so that perception's late doubt cannot undo progress the agent saw."""
    perception_max_epochs: Count = 100
    """Epoch bound of each perception fit (one per round; early stopping on the held-out demonstrations
    usually ends it sooner). 100, the heads' ``max_epochs``: a tighter bound cut fits that were still
    improving."""
    layers: Depth = 0
    """Set-attention blocks in the operator heads' encoders (0: rows pooled without interacting, the argument
    rows read out directly). 0 by default: a block made training slower without more validation success, and
    a head reading only its argument rows does not depend on how many other objects there are."""
    context: Count = 10
    """DT head: timesteps per context window."""
    kb_perturbation: str = ""
    """Abduce and act with the task's KB perturbed by ``KIND:SEVERITY:SEED`` (``knowledge/_perturbations.yaml``;
    empty: the KB as written). The demonstrations still come from the expert with the correct KB."""
    grounding: Grounding = "spec"
    """What the knowledge base is grounded on (a switch to the paper's, :mod:`..switches`): ``spec``, the
    task variant's declared instances; or ``observed``, the instances and categories the first observation
    shows (:mod:`.observed`: an item hidden in a closed container is unknown to ABIL). ``spec`` by default:
    the instance list is what the knowledge base quantifies over, and every row of an observation is one of
    them (``observed`` is there to measure what knowing them is worth)."""


@pydantic_dataclass(frozen=True, config=STRICT)
class AbilBCConfig(AbilConfig):
    """ABIL with behaviour-cloning operator heads (``abil-bc``)."""


@pydantic_dataclass(frozen=True, config=STRICT)
class AbilDTConfig(AbilConfig):
    """ABIL with Decision-Transformer operator heads (``abil-dt``)."""

    head: Head = "dt"
    lr: LearningRate = 1e-3
    batch_size: Count = 64


@pydantic_dataclass(frozen=True, config=STRICT)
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
        self._spec: Any = None  # observed grounding: the episodes' TaskSpec, until the first observation
        self._count = 0
        self._correct = self._total = 0
        self._by_predicate: dict[str, list[int]] = {}  # predicate -> [correct, total]
        self._episodes: list[EpisodeMemory] = []
        self.diagnostics: dict[str, Any] = {}
        self.vocabulary = PerceptionVocabulary()  # perception's (default: Mini-BEHAVIOR's)

    def use_true_atoms(self) -> None:
        """From now on feed the state filter the true atoms (privileged) instead of perception's probabilities.

        The operator policies stay this policy's own, so the difference to its normal evaluation is what
        perception's errors cost (``abil-bench eval --true-atoms``); ``abil-oracle`` also trains on the true
        atoms.
        """
        self.config = dataclasses.replace(self.config, oracle=True)

    def reset(self, task: Any | None = None) -> None:
        """Ground the knowledge base on the episode's task variant (object counts may differ from training)."""
        self.reset_many(task, 1)

    def reset_many(self, task: Any | None, count: int) -> None:
        """Start ``count`` episodes of ``task`` (one task variant) evaluated in lockstep."""
        from minibehavior_abil.spec.perturb.apply import knowledge_for

        if self.config.grounding == "observed":  # grounded on the first observation (act_many)
            if task is None and self._spec is None:
                raise ValueError("AbilPolicy.reset(task) needs the episode's TaskSpec the first time")
            self._spec, self.model, self._count = task or self._spec, None, count
            self._episodes = []
            return
        if task is not None and (self.model is None or self._task != (task.key, task.variant)):
            self.model = build_symbolic_model(knowledge_for(task.key, self.config.kb_perturbation), task)
            self._task = (task.key, task.variant)
        self._episodes = [self._memory() for _ in range(count)]

    def _memory(self) -> EpisodeMemory:
        return EpisodeMemory(
            StateFilter(self._grounded(), self.config.facing_weight, self.config.forward_filter)
        )

    def _ground_observed(self, observations: Sequence[dict]) -> None:
        """Observed grounding: the knowledge base grounded on what the episodes' first observation shows."""
        from minibehavior_abil.learners.abil.observed import observed_task

        seen = [observed_task(self._spec, obs) for obs in observations]
        if any(s.key != seen[0].key for s in seen):
            raise ValueError(
                "grounding='observed': the lockstep episodes' first observations show other rows"
            )
        self.model = ground_observed(self._spec, self.config, seen[0])
        self._episodes = [self._memory() for _ in range(self._count)]

    def _grounded(self) -> SymbolicModel:
        """The knowledge base grounded on the current task variant (by ``reset``)."""
        if self.model is None:
            raise ValueError(
                "AbilPolicy.reset(task) needs the episode's TaskSpec the first time (to ground the KB)"
            )
        return self.model

    def act(self, obs: dict, info: dict | None = None) -> int:
        """One primitive action."""
        return self.act_many([0], [obs], [info])[0]

    def act_many(
        self, slots: Sequence[int], observations: Sequence[dict], infos: Sequence[dict | None]
    ) -> list[int]:
        """One primitive action for each of the episodes ``slots``."""
        if self.config.grounding == "observed" and self.model is None:
            self._ground_observed(observations)
        model = self._grounded()
        episodes = [self._episodes[i] for i in slots]
        infos = list(infos) if infos is not None else [None] * len(slots)
        states, probs = self._states(episodes, observations, infos)
        for episode, state, p, obs in zip(episodes, states, probs, observations, strict=True):
            lost = episode.edge >= 0 and not observable(obs, model.edge_args[episode.edge])
            if state != episode.state or episode.edge < 0 or lost:
                episode.state, episode.tried, episode.heads = state, {}, {}
                episode.edge = choose_edge(model, state, obs, model.believed(state, p > 0.5))
        actions = [0] * len(episodes)  # an episode with no edge left (accepting, or stuck) turns left
        groups: dict[str, list[int]] = {}
        for i, episode in enumerate(episodes):
            if episode.edge >= 0:
                groups.setdefault(model.edge_operator[episode.edge], []).append(i)
        for operator, members in groups.items():
            views = [with_roles(observations[i], model.edge_args[episodes[i].edge]) for i in members]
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
        model = self._grounded()
        if self.config.oracle and all(info is not None and "facts" in info for info in infos):
            probs = np.array([model.atom_truth(info["facts"]) for info in infos], dtype=np.float64)
        else:
            stacked = {k: np.stack([np.asarray(o[k]) for o in observations]) for k in observations[0]}
            probs = predict_atoms(self.perception, stacked, model.atom_index, self.device)  # (B, A)
            for p, info in zip(probs, infos, strict=True):
                if info is not None and "facts" in info:  # diagnostics only: never used to act
                    self._score(p, info["facts"])
        states = []
        for episode, p, obs in zip(episodes, probs, observations, strict=True):
            cost = ((p[None, :] - model.truth) ** 2).sum(axis=1) + model.prior()
            states.append(episode.filter.update(cost, episode.last_action, episode.previous_obs, obs))
        return states, probs

    def _untried(self, episode: EpisodeMemory, operator: str, key: bytes, obs: dict) -> np.ndarray | None:
        """The legal-action mask (None: all) in this observation: the loop breaker's, without interactions
        before the target is in front where the model says they act in front only (:mod:`.choice`)."""
        tried = episode.tried.setdefault(key, set())
        model = self._grounded()
        in_front = target_in_front(model, episode.edge, obs)
        allowed = self.operators.masks.get(operator)
        mask = loop_breaker_mask(allowed, tried, in_front)
        if mask is None:  # nothing tried, or everything: start over rather than stall
            tried.clear()
        return front_mask(model, episode.edge, allowed, mask, in_front)

    def _score(self, probs: np.ndarray, facts) -> None:
        model = self._grounded()
        truth = model.atom_truth(facts)
        right = (probs > 0.5) == truth
        self._correct += int(right.sum())
        self._total += truth.size
        for atom, ok in zip(model.atoms, right, strict=True):
            counts = self._by_predicate.setdefault(atom[0], [0, 0])
            counts[0] += int(ok)
            counts[1] += 1

    def pop_grounding_accuracy(self) -> float:
        """Share of atoms f got right against the true atoms since the last call (NaN if none); resets the count."""
        value = self._correct / self._total if self._total else math.nan
        self._correct = self._total = 0
        return value

    def pop_grounding_by_predicate(self) -> dict[str, float]:
        """Per predicate, the share of its atoms f got right since the last call; resets the counts."""
        out = {pred: right / total for pred, (right, total) in sorted(self._by_predicate.items()) if total}
        self._by_predicate = {}
        return out


def _key(obs: dict) -> bytes:
    return b"".join(np.ascontiguousarray(obs[k]).tobytes() for k in ("objects", "agent", "carrying"))


def ground_observed(spec: Any, config: AbilConfig, seen: Any) -> SymbolicModel:
    """The knowledge base grounded on the instances of ``seen`` (an :class:`.observed.ObservedTask`).

    Raises:
        ValueError: one line, when the knowledge base cannot be grounded on what was observed (e.g. every goal
            object starts hidden in a closed container).
    """
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.perturb.apply import knowledge_for

    try:
        return build_symbolic_model(
            knowledge_for(spec.key, config.kb_perturbation), seen.spec, seen.rows, seen.labels
        )
    except SpecError as exc:
        shown = ", ".join(seen.rows) or "nothing"
        raise ValueError(
            f"grounding='observed': the knowledge base of {spec.key} cannot be grounded on what the first "
            f"observation shows ({shown}): {exc}"
        ) from None


def observed_model(task: Any, config: AbilConfig, episodes: Sequence) -> tuple[SymbolicModel, list, int]:
    """Observed grounding for a fit: the model of what most demonstrations' first observation shows, the
    demonstrations that show it, and how many showed other rows (none on the suite's tasks: what is hidden at
    reset is the task's init)."""
    from collections import Counter

    from minibehavior_abil.learners.abil.observed import first_observation, observed_task

    seen = [observed_task(task, first_observation(ep)) for ep in episodes]
    if not seen:
        raise ValueError("no demonstrations to ground the knowledge base on")
    common = Counter(s.key for s in seen).most_common(1)[0][0]
    chosen = next(s for s in seen if s.key == common)
    kept = [ep for ep, s in zip(episodes, seen, strict=True) if s.key == common]
    return ground_observed(task, config, chosen), kept, len(episodes) - len(kept)


class _AbilLearner:
    name = "abil"
    config_cls: type = AbilConfig

    def fit(
        self, episodes: Sequence, config: AbilConfig, progress: ProgressFn | None = None, task: Any = None
    ) -> AbilPolicy:
        """Abduce, ground, segment and train the operator policies on the demonstrations of ``task``.

        A held-out slice of the demonstrations picks every network's epoch: perception's by the abduced labels
        of the held-out episodes, each operator head's by their abduced segments. Perception takes the first
        40% of the progress, the operator heads the rest. Demonstrations the (possibly perturbed) knowledge
        base cannot explain are dropped; the fit diagnostics say how many and why.
        """
        from minibehavior_abil.learners.abil.fit import fit_diagnostics, usable_demonstrations
        from minibehavior_abil.spec.perturb.apply import knowledge_for

        if task is None:
            raise ValueError("ABIL needs the task spec to ground its knowledge base")
        device = resolve_device(config.device)
        unseen = 0
        if config.grounding == "observed":
            model, episodes, unseen = observed_model(task, config, episodes)
        else:
            model = build_symbolic_model(knowledge_for(task.key, config.kb_perturbation), task)
        fit = fit_diagnostics(episodes, model, config.facing_weight)  # privileged: reported, never trained on
        episodes = usable_demonstrations(episodes, model)
        split = 0.0 if config.oracle else 0.4
        abduced = abduce_and_segment(episodes, model, config, device, progress, (0.0, split))
        operators, curves = train_operator_policies(
            abduced.parts, abduced.held_parts, model.operator_actions, config, device, progress, (split, 1.0)
        )
        policy = AbilPolicy(task.key, config, abduced.perception, operators)
        policy.vocabulary = PerceptionVocabulary.of(model)
        policy.diagnostics = {
            "abduction_agreement": abduced.agreement,
            "perception_start_losses": abduced.start_losses,
            "unexplained_operators": list(abduced.unexplained),
            "segments": len(abduced.parts),
            "curves": [c.to_dict() for c in [*abduced.curves, *curves]],
            "demos_used": len(episodes),
            **fit,
            **({"demos_showing_other_rows": unseen} if config.grounding == "observed" else {}),
        }
        return policy

    def save(self, policy: AbilPolicy, path: str | Path, meta: dict | None = None) -> None:
        """Write perception and operator weights with the config and the diagnostics (training curves)."""
        state = {"perception": policy.perception.state_dict(), **policy.operators.state_dicts()}
        extra = {**(meta or {}), "kb": policy.kb_key, "operators": policy.operators.spec()}
        extra.update(policy.vocabulary.to_meta())
        save_checkpoint(path, state, policy.config, {**extra, "diagnostics": policy.diagnostics})

    def load(self, path: str | Path, device: str = "cpu") -> AbilPolicy:
        """The policy saved by :meth:`save`."""
        ckpt = load_checkpoint(path)
        fields = {f.name for f in dataclasses.fields(self.config_cls)}
        config = self.config_cls(**{k: v for k, v in ckpt.config.items() if k in fields})
        config = dataclasses.replace(config, device=device)
        vocabulary = PerceptionVocabulary.from_meta(ckpt.meta)
        perception = make_perception(config, torch.device(device), vocabulary)
        perception.load_state_dict(ckpt.state_dict["perception"])
        operators = OperatorPolicies.from_state(
            ckpt.meta["operators"], ckpt.state_dict, config, torch.device(device)
        )
        policy = AbilPolicy(ckpt.meta["kb"], config, perception.eval(), operators)
        policy.vocabulary = vocabulary
        policy.diagnostics = ckpt.meta.get("diagnostics", {})
        return policy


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
