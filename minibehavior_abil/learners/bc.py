"""Behaviour cloning: object-set encoder -> logits over the 15 primitive actions, trained by cross-entropy.

Reads top to bottom: :class:`BCConfig`, the network :class:`BCNet`, data (:func:`transitions`,
:class:`Transitions`), training (:func:`train_bc`: epochs, early stopping on held-out demonstrations), the greedy :class:`BCPolicy`, the :class:`BCLearner` entry point and checkpoints. ABIL-BC
reuses :class:`BCNet` as a per-operator head (``num_roles`` marks the operator's argument rows and
``action_mask`` restricts it to the operator's primitives).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from pydantic.dataclasses import dataclass as pydantic_dataclass
from torch import Tensor, nn

from minibehavior_abil.learners.action_set import allowed_actions, mask_from_meta, mask_meta
from minibehavior_abil.learners.settings import STRICT, Depth
from minibehavior_abil.learners.switches import ActionSet

from .base import EpisodeLike, LearnerConfig, ProgressFn
from .checkpoints import load_checkpoint, load_model, save_model
from .features import index_obs, obs_to_tensors
from .fitting import TrainingCurve, fit_epochs, holdout_split, training_config
from .modules import (
    NUM_ACTIONS,
    ObjectSetEncoder,
    combine_masks,
    init_parameters,
    mask_logits,
    mlp,
    resolve_device,
)


@pydantic_dataclass(frozen=True, config=STRICT)
class BCConfig(LearnerConfig):
    """Hyperparameters of behaviour cloning (YAML keys match the field names; the shared ones are
    :class:`~.base.LearnerConfig`'s)."""

    layers: Depth = 0
    """Set-attention blocks in the encoder (0: rows are pooled without interacting). 0 by default: a block
    made training slower without making BC more successful on validation seeds (the runs are in
    benchmarks/README.md, "Learner configs")."""
    action_set: ActionSet = "all"
    """The actions BC chooses among (a switch to the paper's, :mod:`.switches`): ``all`` 15 primitives, or
    ``paper``, the task's subset that the paper's BC script allowed (:mod:`.action_set`). ``all`` by default:
    a subset is knowledge of the task that the other learners are not given."""


class BCNet(nn.Module):
    """``ObjectSetEncoder`` -> MLP -> action logits (B, num_actions).

    Args:
        config: the hyperparameters (``d_model``, ``layers``, ``n_head``, ``num_categories``, ``seed``).
        num_actions: size of the action space (15 primitives).
        num_roles: per-row role flags read from ``obs["roles"]`` (ABIL operator arguments; 0 for plain BC).
    """

    def __init__(self, config: BCConfig, num_actions: int = NUM_ACTIONS, num_roles: int = 0) -> None:
        super().__init__()
        self.config, self.num_actions, self.num_roles = config, num_actions, num_roles
        self.encoder = ObjectSetEncoder(
            config.num_categories,
            config.d_model,
            num_roles=num_roles,
            layers=config.layers,
            n_head=config.n_head,
            inputs=config.inputs,
        )
        self.head = mlp([config.d_model, config.d_model, num_actions])
        init_parameters(self, config.seed)

    def forward(self, obs: Mapping[str, Tensor], action_mask: Tensor | None = None) -> Tensor:
        """Logits (B, num_actions); entries outside ``action_mask`` ((A,) or (B, A) bool) are -inf."""
        return mask_logits(self.head(self.encoder(obs)), action_mask)


def transitions(
    episodes: Sequence[EpisodeLike], device: torch.device | str | None = None
) -> tuple[dict[str, Tensor], Tensor]:
    """Stack the (observation, action) pairs of every episode: obs tensors (M, ...) and actions long (M,).

    The observation of step t is row t of ``episode.observations`` (the final observation, if stored, is
    dropped). Episodes may have different numbers of object rows; they are padded.
    """
    obs, actions = [], []
    for ep in episodes:
        t = len(ep.actions)
        obs.append({k: np.asarray(v)[:t] for k, v in ep.observations.items()})
        actions.append(np.asarray(ep.actions, dtype=np.int64))
    if not obs:
        raise ValueError("no episodes to learn from")
    return obs_to_tensors(obs, device), torch.from_numpy(np.concatenate(actions)).to(device)


@dataclass(frozen=True)
class Transitions:
    """(state, action) samples with the encoder's features precomputed: a :class:`~.fitting.Samples`."""

    features: dict[str, Tensor]
    """:meth:`~.modules.ObjectSetEncoder.featurize` of every state, (M, ...)."""
    actions: Tensor
    """long (M,) demonstrated actions."""

    def __len__(self) -> int:
        return len(self.actions)

    def batch(self, index: Tensor) -> tuple[dict[str, Tensor], Tensor]:
        """Features and actions of samples ``index``."""
        index = index.to(self.actions.device)
        return index_obs(self.features, index), self.actions[index]


def within(samples: Transitions, mask: Tensor | None) -> Transitions:
    """``samples`` without the steps whose demonstrated action lies outside ``mask`` (None: all kept)."""
    if mask is None:
        return samples
    keep = torch.nonzero(mask[samples.actions]).squeeze(1)
    return Transitions(index_obs(samples.features, keep), samples.actions[keep])


def transition_set(net: BCNet, obs: Mapping[str, Tensor], actions: Tensor) -> Transitions:
    """The samples of :func:`transitions` (or any obs tensors and actions) featurized for ``net``."""
    device = next(net.parameters()).device
    features = net.encoder.featurize({k: v.to(device) for k, v in obs.items()})
    return Transitions(features, actions.to(device))


def train_bc(
    net: BCNet,
    train: Transitions,
    heldout: Transitions | None = None,
    action_mask: Tensor | None = None,
    progress: ProgressFn | None = None,
    stage: str = "bc",
    span: tuple[float, float] = (0.0, 1.0),
) -> TrainingCurve:
    """Fit ``net`` by cross-entropy with ``net.config``'s epoch budget, early-stopped on ``heldout``.

    Args:
        net: the network (its config gives the budget, batch size, optimiser and seed).
        train, heldout: samples from :func:`transition_set`.
        action_mask: optional (A,) bool subset the net chooses from; every action must lie in it.
        progress, stage, span: reporting, see :func:`~.fitting.fit_epochs`.
    """
    device = next(net.parameters()).device
    if action_mask is not None:
        action_mask = action_mask.to(device)
        for part in (train, heldout):
            if part is not None and len(part) and not bool(action_mask[part.actions].all()):
                raise ValueError("some demonstrated actions lie outside action_mask")

    def loss_fn(model: nn.Module, batch: tuple[dict[str, Tensor], Tensor]) -> Tensor:
        return F.cross_entropy(model(batch[0], action_mask), batch[1])

    return fit_epochs(net, train, heldout, loss_fn, net.config, stage, progress, span=span)


class BCPolicy:
    """Greedy policy: the arg-max action of :class:`BCNet` (within ``action_mask`` if given)."""

    def __init__(
        self, net: BCNet, action_mask: Tensor | None = None, curves: Sequence[dict] | None = None
    ) -> None:
        self.net, self.action_mask = net.eval(), action_mask
        self.device = next(net.parameters()).device
        self.diagnostics: dict[str, object] = {"curves": list(curves)} if curves else {}

    def reset(self, task: object | None = None) -> None:
        """BC is memoryless: nothing to forget."""

    def act(self, obs: dict, info: dict | None = None, legal_action_mask: Tensor | None = None) -> int:
        """Arg-max action for one observation dict; ``legal_action_mask`` further restricts the choice."""
        legal = None if legal_action_mask is None else [legal_action_mask]
        return self.act_many([0], [obs], None, legal)[0]

    def reset_many(self, task: object | None, count: int) -> None:
        """Batched evaluation of ``count`` episodes in lockstep (nothing to remember)."""

    @torch.no_grad()
    def act_many(
        self,
        slots: Sequence[int],
        observations: Sequence[dict],
        infos: Sequence[dict] | None = None,
        legal: Sequence[Tensor | np.ndarray | None] | None = None,
    ) -> list[int]:
        """One forward pass for many episodes: the arg-max action of each observation (within its mask)."""
        if not observations:
            return []
        masks = [
            combine_masks(self.action_mask, m, device=self.device) for m in (legal or [None] * len(slots))
        ]
        logits = self.net(obs_to_tensors(list(observations), self.device))
        out = []
        for row, mask in zip(logits, masks, strict=True):
            out.append(int((row if mask is None else row.masked_fill(~mask, float("-inf"))).argmax()))
        return out


class BCLearner:
    """The ``bc`` learner: :meth:`fit` trains a :class:`BCNet` on every transition of the demonstrations."""

    name = "bc"

    config_cls = BCConfig

    def fit(
        self,
        episodes: Sequence[EpisodeLike],
        config: BCConfig,
        progress: ProgressFn | None = None,
        task: object | None = None,
    ) -> BCPolicy:
        """Train on ``episodes`` (a held-out slice of them picks the epoch) and return the greedy policy."""
        device = resolve_device(config.device)
        allowed = allowed_actions(config, task)
        mask = None if allowed is None else torch.from_numpy(allowed).to(device)
        train_episodes, heldout_episodes = holdout_split(
            episodes, training_config(config).holdout, config.seed
        )
        obs, actions = transitions(train_episodes, device)
        net = BCNet(config, num_roles=obs["roles"].shape[-1] if "roles" in obs else 0).to(device)
        train = within(transition_set(net, obs, actions), mask)
        heldout = (
            within(transition_set(net, *transitions(heldout_episodes, device)), mask)
            if heldout_episodes
            else None
        )
        curve = train_bc(net, train, heldout, action_mask=mask, progress=progress)
        policy = BCPolicy(net, action_mask=mask, curves=[curve.to_dict()])
        if mask is not None:
            policy.diagnostics["outside_action_set"] = int((~mask[actions]).sum())
        return policy

    def save(self, policy: BCPolicy, path: str | Path, meta: Mapping[str, object] | None = None) -> None:
        """Write the policy's network, config and training curves atomically."""
        allowed = None if policy.action_mask is None else policy.action_mask.cpu().numpy()
        extra = {"curves": policy.diagnostics.get("curves", []), **mask_meta(allowed)}
        save_bc(path, policy.net, {**(meta or {}), **extra})

    def load(self, path: str | Path, device: str = "cpu") -> BCPolicy:
        """The policy saved by :meth:`save`."""
        meta = load_checkpoint(path).meta
        allowed = mask_from_meta(meta)
        mask = None if allowed is None else torch.from_numpy(allowed).to(device)
        return BCPolicy(load_bc(path, device), action_mask=mask, curves=meta.get("curves", []))


def save_bc(path: str | Path, net: BCNet, meta: Mapping[str, object] | None = None) -> None:
    """Write ``net`` (weights, config, action/role counts and ``meta``) atomically to ``path``."""
    save_model(path, net, meta)


def load_bc(path: str | Path, device: str = "cpu") -> BCNet:
    """Rebuild the :class:`BCNet` saved by :func:`save_bc`."""
    return load_model(path, BCNet, BCConfig, device)
