"""Checkpoints: weights, the config as a dict and JSON-like metadata, written atomically, loaded weights-only.

Training curves (:class:`~.fitting.TrainingCurve` as dicts) travel in the metadata under ``curves``, so every
checkpoint records how it was trained.
"""

from __future__ import annotations

import dataclasses
import io
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import torch
from torch import nn

from .modules import resolve_device

ModelT = TypeVar("ModelT", bound=nn.Module)


@dataclass(frozen=True)
class Checkpoint:
    """A loaded checkpoint: weights, the config as a plain dict (rebuild with ``Config(**config)``), metadata."""

    state_dict: dict[str, Any]
    """The weights: tensors by name, or (ABIL) one such dict per network."""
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
    is_instance = dataclasses.is_dataclass(config) and not isinstance(config, type)
    config_dict = dataclasses.asdict(config) if is_instance else dict(config)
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


def load_model(path: str | Path, model_cls: type[ModelT], config_cls: type, device: str = "cpu") -> ModelT:
    """Rebuild (in eval mode, on ``device``) a network saved by :func:`save_model`."""
    ckpt = load_checkpoint(path)
    if ckpt.meta.get("class") != model_cls.__name__:
        raise ValueError(f"{path} holds a {ckpt.meta.get('class')!r}, not a {model_cls.__name__}")
    model = model_cls(config_cls(**ckpt.config), ckpt.meta["num_actions"], ckpt.meta["num_roles"])
    model.load_state_dict(ckpt.state_dict)
    return model.to(resolve_device(device)).eval()
