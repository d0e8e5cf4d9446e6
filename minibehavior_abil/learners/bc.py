"""Behaviour cloning: object-set encoder -> logits over the 15 primitive actions, trained by cross-entropy.

Reads top to bottom: :class:`BCConfig`, the network :class:`BCNet`, data (:func:`transitions`), training
(:func:`train_bc`), the greedy :class:`BCPolicy`, the :class:`BCLearner` entry point and checkpoints. ABIL-BC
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
from torch import Tensor, nn

from .base import EpisodeLike, ProgressFn, init_parameters, load_model, resolve_device, save_model, train_loop
from .modules import NUM_ACTIONS, ObjectSetEncoder, combine_masks, index_obs, mask_logits, mlp, obs_to_tensors


@dataclass(frozen=True)
class BCConfig:
    """Hyperparameters of behaviour cloning (YAML keys match the field names)."""

    d_model: int = 64
    """Width of the object-set encoder and the action head."""
    layers: int = 1
    """Set-attention blocks in the encoder (0: rows are pooled without interacting)."""
    n_head: int = 2
    """Attention heads in the encoder; must divide ``d_model``."""
    num_categories: int = 128
    """Size of the category embedding table; must exceed every catalog category index."""
    lr: float = 1e-3
    """AdamW learning rate."""
    weight_decay: float = 5e-4
    """AdamW weight decay on weight matrices."""
    batch_size: int = 64
    """Transitions per minibatch (sampled uniformly with replacement)."""
    steps: int = 2000
    """Optimisation steps (used instead of epochs so that cost does not grow with the dataset)."""
    seed: int = 0
    """Seeds the weight initialisation, minibatch sampling and dropout."""
    device: str = "auto"
    """``auto`` (CUDA if available, else CPU), ``cpu`` or ``cuda[:i]``."""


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


def train_bc(
    net: BCNet,
    obs: Mapping[str, Tensor],
    actions: Tensor,
    action_mask: Tensor | None = None,
    progress: ProgressFn | None = None,
) -> list[float]:
    """Fit ``net`` to the transitions by cross-entropy with ``net.config``; returns the per-step losses.

    Args:
        net: the network (its config gives steps, batch size, optimiser and seed).
        obs: observation tensors (M, ...) from :func:`transitions` / :func:`~.modules.obs_to_tensors`.
        actions: long (M,) demonstrated actions.
        action_mask: optional (A,) bool subset the net chooses from; every action must lie in it.
        progress: optional ``progress(step, loss)`` callback.
    """
    cfg = net.config
    device = next(net.parameters()).device
    obs = {k: v.to(device) for k, v in obs.items()}
    actions = actions.to(device)
    if len(actions) == 0:
        raise ValueError("no transitions to learn from")
    if action_mask is not None and not bool(action_mask.to(device)[actions].all()):
        raise ValueError("some demonstrated actions lie outside action_mask")

    def batches(gen: torch.Generator) -> tuple[dict[str, Tensor], Tensor]:
        idx = torch.randint(len(actions), (cfg.batch_size,), generator=gen).to(device)
        return index_obs(obs, idx), actions[idx]

    def loss_fn(model: nn.Module, batch: tuple[dict[str, Tensor], Tensor]) -> Tensor:
        return F.cross_entropy(model(batch[0], action_mask), batch[1])

    return train_loop(net, batches, loss_fn, cfg.steps, cfg.lr, cfg.weight_decay, cfg.seed, progress)


class BCPolicy:
    """Greedy policy: the arg-max action of :class:`BCNet` (within ``action_mask`` if given)."""

    def __init__(self, net: BCNet, action_mask: Tensor | None = None) -> None:
        self.net, self.action_mask = net.eval(), action_mask
        self.device = next(net.parameters()).device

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
        """Train on ``episodes`` and return the greedy policy."""
        device = resolve_device(config.device)
        obs, actions = transitions(episodes, device)
        net = BCNet(config, num_roles=obs["roles"].shape[-1] if "roles" in obs else 0).to(device)
        train_bc(net, obs, actions, progress=progress)
        return BCPolicy(net)

    def save(self, policy: BCPolicy, path: str | Path, meta: Mapping[str, object] | None = None) -> None:
        """Write the policy's network and config atomically."""
        save_bc(path, policy.net, meta)

    def load(self, path: str | Path, device: str = "cpu") -> BCPolicy:
        """The policy saved by :meth:`save`."""
        return BCPolicy(load_bc(path, device))


def save_bc(path: str | Path, net: BCNet, meta: Mapping[str, object] | None = None) -> None:
    """Write ``net`` (weights, config, action/role counts and ``meta``) atomically to ``path``."""
    save_model(path, net, meta)


def load_bc(path: str | Path, device: str = "cpu") -> BCNet:
    """Rebuild the :class:`BCNet` saved by :func:`save_bc`."""
    return load_model(path, BCNet, BCConfig, device)
