"""Perception f's outputs on stacked states: its atom probabilities, computed in chunks without gradients."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from minibehavior_abil.learners.abil.perception import PerceptionNet
from minibehavior_abil.learners.features import index_obs, obs_to_tensors


def stack_states(episodes: Sequence) -> dict[str, np.ndarray]:
    """Every state of every episode (T + 1 rows each), concatenated."""
    keys = episodes[0].observations.keys()
    return {k: np.concatenate([np.asarray(ep.observations[k]) for ep in episodes]) for k in keys}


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


@torch.no_grad()
def predict_featurized(
    net: PerceptionNet, features: dict[str, torch.Tensor], atoms: torch.Tensor
) -> np.ndarray:
    """f's probabilities (M, A) for states already featurized by ``net.featurize`` (training)."""
    net.eval()
    n = len(features["mask"])
    out = [
        net(index_obs(features, torch.arange(i, min(n, i + 2048))), atoms).cpu().numpy()
        for i in range(0, n, 2048)
    ]
    return np.concatenate(out) if out else np.zeros((0, len(atoms)))
