"""Synthetic observations and episodes in the observation contract's format, and small learner configs, for the
learner model tests (``test_learner_models*.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from minibehavior_abil.learners.bc import BCConfig
from minibehavior_abil.learners.dt import DTConfig

NUM_CAT = 12
"""Categories the random observations draw from."""
SMALL_BC = BCConfig(
    d_model=32, max_epochs=150, patience=150, holdout=0.0, batch_size=16, lr=3e-3, device="cpu"
)
SMALL_DT = DTConfig(
    d_model=32,
    context=4,
    max_epochs=150,
    patience=150,
    holdout=0.0,
    batch_size=8,
    lr=3e-3,
    dropout=0.0,
    device="cpu",
)


@dataclass(frozen=True)
class FakeEpisode:
    """The fields learners read from ``data.episode.Episode``."""

    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray


def random_obs(rng: np.random.Generator, n: int, carrying: int = -1, roles: int = 0) -> dict[str, np.ndarray]:
    """One observation dict in the contract's format, with random contents."""
    objects = np.zeros((n, 15), dtype=np.int16)
    objects[:, 0] = rng.integers(0, NUM_CAT, n)
    objects[:, 1:3] = rng.integers(0, 8, (n, 2))
    objects[:, 3] = rng.integers(0, 3, n)
    objects[:, 4:6] = rng.integers(1, 3, (n, 2))
    objects[:, 7:] = rng.integers(0, 2, (n, 8))
    if carrying >= 0:
        objects[carrying, 1:4] = -1
        objects[carrying, 6] = 1
    obs = {
        "objects": objects,
        "mask": np.ones(n, dtype=np.int8),
        "agent": np.array([rng.integers(0, 8), rng.integers(0, 8), rng.integers(0, 4)], dtype=np.int16),
        "carrying": np.array([carrying], dtype=np.int16),
    }
    if roles:
        obs["roles"] = rng.integers(0, 2, (n, roles)).astype(np.float32)
    return obs


def random_episode(rng: np.random.Generator, n: int, t: int) -> FakeEpisode:
    steps = [random_obs(rng, n) for _ in range(t + 1)]
    observations = {k: np.stack([s[k] for s in steps]) for k in steps[0]}
    rewards = np.zeros(t, dtype=np.float32)
    rewards[-1] = 1.0
    return FakeEpisode(observations, rng.integers(0, 15, t), rewards)


def with_padding_row(obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The same observation plus one masked row of junk."""
    junk = np.full((1, 15), 3, dtype=np.int16)
    out = dict(obs)
    out["objects"] = np.concatenate([obs["objects"], junk])
    out["mask"] = np.concatenate([obs["mask"], np.zeros(1, dtype=np.int8)])
    return out
