"""Shared learner plumbing: the Policy/Learner protocols, checkpoints, devices, seeding and one train loop.

This file knows nothing about any particular model (the minGPT ``trainer.py`` idea): every learner builds its
model, then hands :func:`train_loop` a batch sampler and a loss.
"""

from __future__ import annotations

import dataclasses
import io
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
import torch
from torch import nn

ProgressFn = Callable[[int, float], None]
"""Called as ``progress(step, loss)`` after every optimisation step (``step`` counts from 1)."""


@runtime_checkable
class Policy(Protocol):
    """Acts in one episode at a time; ``reset`` starts a new episode."""

    def reset(self, task: Any | None = None) -> None:
        """Forget the episode history; ``task`` is the episode's TaskSpec (ABIL grounds its knowledge on it)."""
        ...

    def act(self, obs: dict, info: dict | None = None) -> int:
        """The primitive action for the observation dict of architecture.md section 3.2.

        ``info`` is the env's info dict; it holds privileged facts that only oracle and expert rows may read.
        """
        ...


class EpisodeLike(Protocol):
    """What learners read from a demonstration (``data.episode.Episode`` satisfies it).

    ``observations`` maps the observation keys (``objects``, ``mask``, ``agent``, ``carrying`` and optionally
    ``roles``) to arrays with one leading row per state (T or T + 1 rows); ``actions`` and ``rewards`` have T rows.
    """

    observations: Mapping[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray


class Learner(Protocol):
    """Turns demonstrations into a policy."""

    def fit(self, episodes: Sequence[EpisodeLike], config: Any) -> Policy:
        """Train on ``episodes`` with the learner's config dataclass and return the trained policy."""
        ...


def resolve_device(device: str | torch.device = "auto") -> torch.device:
    """Map ``"auto"`` to CUDA when available, else CPU; pass anything else to :class:`torch.device`.

    >>> resolve_device("cpu")
    device(type='cpu')
    """
    if isinstance(device, torch.device):
        return device
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(device)


def init_parameters(module: nn.Module, seed: int) -> nn.Module:
    """Re-initialise every parameter from an explicit seed (GPT-2 style), without the global torch RNG.

    Linear and Embedding weights are N(0, 0.02), biases zero, LayerNorm weight one and bias zero. Parameters
    are visited in ``named_parameters`` order, so the same architecture and seed give identical weights.
    """
    gen = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for name, param in module.named_parameters():
            leaf = name.rsplit(".", 1)[-1]
            owner = module.get_submodule(name.rsplit(".", 1)[0]) if "." in name else module
            if isinstance(owner, nn.LayerNorm):
                param.fill_(1.0 if leaf == "weight" else 0.0)
            elif leaf == "bias":
                param.zero_()
            else:
                noise = torch.randn(param.shape, generator=gen) * 0.02
                param.copy_(noise.to(param.device, param.dtype))
    return module


def train_loop(
    model: nn.Module,
    batches_fn: Callable[[torch.Generator], Any],
    loss_fn: Callable[[nn.Module, Any], torch.Tensor],
    steps: int,
    lr: float,
    weight_decay: float,
    seed: int,
    progress: ProgressFn | None = None,
    grad_clip: float | None = 1.0,
) -> list[float]:
    """Optimise ``model`` with AdamW for ``steps`` steps and return the loss of every step.

    Args:
        model: the module to train (already on its device); left in ``train()`` mode during, ``eval()`` after.
        batches_fn: ``batches_fn(gen)`` draws one minibatch using the ``torch.Generator`` it is given.
        loss_fn: ``loss_fn(model, batch)`` returns a scalar loss tensor.
        steps: number of optimisation steps.
        lr, weight_decay: AdamW settings (weight decay applies to Linear weights only).
        seed: seeds the batch generator and, inside ``torch.random.fork_rng``, dropout; the caller's global
            RNG state is restored afterwards.
        progress: optional ``progress(step, loss)`` callback.
        grad_clip: max gradient norm, or None for no clipping.
    """
    decay: list[nn.Parameter] = []
    no_decay: list[nn.Parameter] = []
    for module in model.modules():  # minGPT's rule: decay Linear weights only
        for name, param in module.named_parameters(recurse=False):
            if param.requires_grad:
                (decay if isinstance(module, nn.Linear) and name == "weight" else no_decay).append(param)
    groups = [{"params": decay, "weight_decay": weight_decay}, {"params": no_decay, "weight_decay": 0.0}]
    optimizer = torch.optim.AdamW(groups, lr=lr)
    gen = torch.Generator().manual_seed(seed)
    device = next(model.parameters()).device
    fork_devices = [device] if device.type == "cuda" else []
    losses: list[float] = []
    with torch.random.fork_rng(devices=fork_devices):
        torch.manual_seed(seed)
        model.train()
        for step in range(1, steps + 1):
            loss = loss_fn(model, batches_fn(gen))
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            if grad_clip is not None:
                nn.utils.clip_grad_norm_(model.parameters(), grad_clip)
            optimizer.step()
            losses.append(float(loss.detach()))
            if progress is not None:
                progress(step, losses[-1])
    model.eval()
    return losses


@dataclass(frozen=True)
class Checkpoint:
    """A loaded checkpoint: weights, the config as a plain dict (rebuild with ``Config(**config)``), metadata."""

    state_dict: dict[str, torch.Tensor]
    config: dict[str, Any]
    meta: dict[str, Any]


def save_checkpoint(
    path: str | Path, state_dict: Mapping[str, Any], config: Any, meta: Mapping[str, Any]
) -> None:
    """Write a checkpoint atomically (temporary file in the same directory, then ``os.replace``).

    Args:
        path: destination file; parent directories are created.
        state_dict: ``model.state_dict()`` (tensors are copied to CPU).
        config: a dataclass instance (stored as a dict) or a mapping.
        meta: extra JSON-like information (e.g. ``num_roles``, task key); plain Python values only.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    config_dict = dataclasses.asdict(config) if dataclasses.is_dataclass(config) else dict(config)
    payload = {
        "format": 1,
        "state_dict": {k: v.detach().cpu() if torch.is_tensor(v) else v for k, v in state_dict.items()},
        "config": config_dict,
        "meta": dict(meta),
    }
    from minibehavior_abil.files import atomic_write_bytes

    buffer = io.BytesIO()
    torch.save(payload, buffer)
    atomic_write_bytes(path, buffer.getvalue())


def load_checkpoint(path: str | Path, map_location: str | torch.device = "cpu") -> Checkpoint:
    """Read a checkpoint written by :func:`save_checkpoint` (``weights_only`` loading: no pickled code)."""
    payload = torch.load(Path(path), map_location=map_location, weights_only=True)
    if not isinstance(payload, dict) or payload.get("format") != 1:
        raise ValueError(f"{path}: not a minibehavior_abil checkpoint (format 1)")
    return Checkpoint(state_dict=payload["state_dict"], config=payload["config"], meta=payload["meta"])


def save_model(path: str | Path, model: nn.Module, meta: Mapping[str, Any] | None = None) -> None:
    """Checkpoint a learner network built as ``cls(config, num_actions, num_roles)`` (BC, DT heads)."""
    info = {"class": type(model).__name__, "num_actions": model.num_actions, "num_roles": model.num_roles}
    save_checkpoint(path, model.state_dict(), model.config, {**info, **(meta or {})})


def load_model(
    path: str | Path, model_cls: type[nn.Module], config_cls: type, device: str = "cpu"
) -> nn.Module:
    """Rebuild (in eval mode, on ``device``) a network saved by :func:`save_model`."""
    ckpt = load_checkpoint(path)
    if ckpt.meta.get("class") != model_cls.__name__:
        raise ValueError(f"{path} holds a {ckpt.meta.get('class')!r}, not a {model_cls.__name__}")
    model = model_cls(config_cls(**ckpt.config), ckpt.meta["num_actions"], ckpt.meta["num_roles"])
    model.load_state_dict(ckpt.state_dict)
    return model.to(resolve_device(device)).eval()
