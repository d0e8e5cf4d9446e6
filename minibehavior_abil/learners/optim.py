"""The optimiser and the numerics of training, apart from the epoch loop of :mod:`.fitting` that uses them."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import torch
from torch import nn


def make_optimizer(model: nn.Module, lr: float, weight_decay: float) -> torch.optim.Optimizer:
    """AdamW with weight decay on Linear weights only (minGPT's rule), multi-tensor (``foreach``) updates."""
    decay: list[nn.Parameter] = []
    no_decay: list[nn.Parameter] = []
    for module in model.modules():
        for name, param in module.named_parameters(recurse=False):
            if param.requires_grad:
                (decay if isinstance(module, nn.Linear) and name == "weight" else no_decay).append(param)
    groups = [{"params": decay, "weight_decay": weight_decay}, {"params": no_decay, "weight_decay": 0.0}]
    return torch.optim.AdamW(groups, lr=lr, foreach=True)


@contextlib.contextmanager
def flush_denormals() -> Iterator[None]:
    """Flush denormal floats to zero while training, then restore the setting.

    Why: once an easy head's loss is near zero (a one-action operator), its gradients and Adam moments become
    denormal, and CPU matrix products on denormals run 10-100x slower (measured: an operator head at 130 ms per
    step instead of 10). Flushing changes no result that matters (values below 1e-38).
    """
    was = torch.set_flush_denormal(True)  # returns whether the CPU supports it
    try:
        yield
    finally:
        if was:
            torch.set_flush_denormal(False)
