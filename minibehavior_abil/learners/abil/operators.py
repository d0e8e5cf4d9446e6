"""One behaviour policy per knowledge-base operator, trained on the abduced segments.

Each policy is restricted to its operator's primitive actions and sees the operator's argument objects through
the ``roles`` observation. The head is behaviour cloning (``abil-bc``) or a Decision Transformer (``abil-dt``);
everything that differs between the two lives in one :class:`OperatorHead` each, in :data:`HEADS`. Every head
trains with the epoch budget of :mod:`minibehavior_abil.learners.fitting`, early-stopped on the segments of the
held-out demonstrations.

The policies' data and inputs live here too: demonstrations cut into operator segments at their abduced edge
firings (:func:`segments`), and the operator's view of an observation, its argument objects marked and every
other object anonymous (:func:`with_roles`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import numpy as np
import torch

from minibehavior_abil.learners.abil.symbolic import SymbolicModel
from minibehavior_abil.learners.base import LearnerConfig, ProgressFn
from minibehavior_abil.learners.bc import BCConfig, BCNet, BCPolicy, train_bc, transition_set, transitions
from minibehavior_abil.learners.dt import (
    DecisionTransformer,
    DTConfig,
    DTContext,
    DTState,
    build_windows,
    train_dt,
)
from minibehavior_abil.learners.fitting import TrainingCurve

NUM_ROLES = 2
"""Role flags per object row in an operator's view: its first and second argument objects."""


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
            actions = np.asarray(ep.actions[start : t + 1])
            steps = np.arange(start, t + 1)
            out.append(Segment(obs, actions, rewards, steps, model.edge_operator[edge], args))
            start = t + 1
    return out


Span = tuple[float, float]


def _shared(config: Any) -> dict[str, Any]:
    """The :class:`LearnerConfig` fields of an ABIL config (widths, optimiser, budget, seed, device)."""
    return {f.name: getattr(config, f.name) for f in dataclasses.fields(LearnerConfig)}


def _train_bc_head(
    net: BCNet, parts: Sequence, heldout: Sequence, mask: torch.Tensor, progress, stage: str, span: Span
) -> TrainingCurve:
    device = next(net.parameters()).device
    held = transition_set(net, *transitions(heldout, device)) if heldout else None
    train = transition_set(net, *transitions(parts, device))
    return train_bc(net, train, held, mask, progress, stage, span)


def _train_dt_head(
    net: DecisionTransformer, parts: Sequence, heldout: Sequence, mask: torch.Tensor, progress, stage, span
) -> TrainingCurve:
    device, context = next(net.parameters()).device, net.config.context
    held = build_windows(heldout, context, device) if heldout else None
    return train_dt(net, build_windows(parts, context, device), held, mask, progress, stage, span)


NetT = TypeVar("NetT", bound=torch.nn.Module)


@dataclass(frozen=True)
class OperatorHead(Generic[NetT]):
    """How one kind of operator head (its network a ``NetT``) is built, trained and run."""

    build: Callable[[Any], NetT]
    """``build(abil_config)``: a fresh network reading ``NUM_ROLES`` role flags."""
    train: Callable[..., TrainingCurve]
    """``train(net, segments, heldout_segments, action_mask, progress, stage, span)``."""
    runner: Callable[[NetT, torch.Tensor], Any]
    """``runner(net, action_mask)``: the greedy policy of a trained network."""
    new_state: Callable[[], Any]
    """Fresh per-episode state (a DT context; nothing for BC)."""
    act: Callable[[Any, Sequence[Any], Sequence[dict], Sequence[torch.Tensor | None]], list[int]]
    """``act(runner, states, observations, legal)``: one batched step for several episodes."""


HEADS: dict[str, OperatorHead[Any]] = {
    "bc": OperatorHead[BCNet](
        build=lambda c: BCNet(BCConfig(**_shared(c), layers=c.layers), num_roles=NUM_ROLES),
        train=_train_bc_head,
        runner=lambda net, mask: BCPolicy(net, mask),
        new_state=lambda: None,
        act=lambda runner, states, obs, legal: runner.act_many(range(len(obs)), obs, None, legal),
    ),
    "dt": OperatorHead[DecisionTransformer](
        build=lambda c: DecisionTransformer(
            DTConfig(**_shared(c), context=c.context, encoder_layers=c.layers), num_roles=NUM_ROLES
        ),
        train=_train_dt_head,
        runner=lambda net, mask: DTContext(net, action_mask=mask),
        new_state=DTState,
        act=lambda runner, states, obs, legal: runner.step(states, obs, legal),
    ),
}
"""The operator heads by ``AbilConfig.head``."""


class OperatorPolicies:
    """Operator name -> trained head, with the per-episode state of the DT contexts."""

    def __init__(
        self, head: str, nets: dict[str, torch.nn.Module], masks: dict[str, np.ndarray], device
    ) -> None:
        self.head, self.nets, self.masks, self.device = head, nets, masks, device
        self.kind = HEADS[head]
        self.runners = {
            name: self.kind.runner(net, torch.as_tensor(masks[name], device=device))
            for name, net in nets.items()
        }

    def new_state(self, operator: str) -> Any:
        """Fresh per-episode state of one operator's head (a DT context; nothing for BC)."""
        return self.kind.new_state()

    def act_many(
        self,
        operator: str,
        states: Sequence[Any],
        observations: Sequence[dict],
        legal: Sequence[np.ndarray | None],
    ) -> list[int]:
        """The operator head's actions for several episodes in one forward pass (within each ``legal``)."""
        runner = self.runners.get(operator)
        if runner is None:  # an operator never seen in the demonstrations: turn
            return [0] * len(observations)
        masks = [None if m is None else torch.as_tensor(m, device=self.device) for m in legal]
        return self.kind.act(runner, states, observations, masks)

    def state_dicts(self) -> dict[str, Any]:
        """Weights of every head, keyed ``op/<name>``."""
        return {f"op/{name}": net.state_dict() for name, net in self.nets.items()}

    def spec(self) -> dict[str, Any]:
        """What :meth:`from_state` needs besides the weights."""
        return {"head": self.head, "masks": {name: mask.tolist() for name, mask in self.masks.items()}}

    @classmethod
    def from_state(cls, spec: dict[str, Any], state: dict[str, Any], config: Any, device) -> OperatorPolicies:
        """Rebuild from :meth:`spec` and :meth:`state_dicts`."""
        nets = {}
        for name in spec["masks"]:
            net = HEADS[spec["head"]].build(config).to(device)
            net.load_state_dict(state[f"op/{name}"])
            nets[name] = net.eval()
        masks = {name: np.asarray(mask, dtype=bool) for name, mask in spec["masks"].items()}
        return cls(spec["head"], nets, masks, device)


def _by_operator(segments: Sequence) -> dict[str, list]:
    out: dict[str, list] = {}
    for segment in segments:
        out.setdefault(segment.operator, []).append(segment)
    return out


def train_operator_policies(
    segments: Sequence,
    heldout_segments: Sequence,
    operator_actions: dict[str, np.ndarray],
    config: Any,
    device: torch.device,
    progress: ProgressFn | None = None,
    span: Span = (0.0, 1.0),
) -> tuple[OperatorPolicies, list[TrainingCurve]]:
    """Train one head per operator that occurs in the segments; the held-out segments pick each one's epoch.

    Returns the policies and one training curve per operator. ``span`` is this phase's share of the whole fit,
    divided between the operators by their number of training steps.
    """
    kind = HEADS[config.head]
    by_operator, held = _by_operator(segments), _by_operator(heldout_segments)
    sizes = {name: sum(len(p.actions) for p in parts) for name, parts in by_operator.items()}
    total, done = max(1, sum(sizes.values())), 0
    nets, masks, curves = {}, {}, []
    for name, parts in sorted(by_operator.items()):
        mask = operator_actions[name].copy()
        for part in parts:  # a demonstration may use an action the schema lists elsewhere: keep it learnable
            mask[np.asarray(part.actions)] = True
        held_parts = [p for p in held.get(name, []) if mask[np.asarray(p.actions)].all()]
        share = (
            span[0] + (span[1] - span[0]) * done / total,
            span[0] + (span[1] - span[0]) * (done + sizes[name]) / total,
        )
        net = kind.build(config).to(device)
        mask_tensor = torch.as_tensor(mask, device=device)
        curves.append(kind.train(net, parts, held_parts, mask_tensor, progress, f"operator {name}", share))
        nets[name], masks[name] = net.eval(), mask
        done += sizes[name]
    return OperatorPolicies(config.head, nets, masks, device), curves
