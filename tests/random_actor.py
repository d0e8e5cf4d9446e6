"""A reproducible actor of uniformly random actions, for recording episodes that no expert made."""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np


def random_actor(seed: int, num_actions: int = 15) -> Callable[[gym.Env], int]:
    """An actor choosing uniformly random actions from its own generator (``record_episode``'s ``actor``)."""
    rng = np.random.default_rng(seed)

    def act(env: gym.Env) -> int:
        return int(rng.integers(num_actions))

    return act
