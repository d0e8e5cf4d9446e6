"""An example of your own method for the leaderboard: a policy that samples the demonstrations' action frequencies.

Score it with::

    PYTHONPATH=examples abil-bench run --preset smoke --methods frequency_baseline:FrequencyLearner

Anything with ``name``, ``config_cls``, ``fit``, ``save`` and ``load`` works; see docs/custom_method.md.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class FrequencyConfig:
    """Hyperparameters (every field may be overridden with ``--set frequency_baseline:FrequencyLearner.smoothing=1``)."""

    seed: int = 0
    """Seeds the action sampling."""
    smoothing: float = 0.5
    """Added to every action count (so unseen actions keep a small chance)."""


class FrequencyPolicy:
    """Samples primitive actions with the demonstrations' frequencies."""

    def __init__(self, probabilities: np.ndarray, config: FrequencyConfig) -> None:
        self.probabilities, self.config = probabilities, config
        self.rng = np.random.default_rng(config.seed)

    def reset(self, task=None) -> None:
        """Same sampling stream for every evaluation run (deterministic)."""
        self.rng = np.random.default_rng(self.config.seed)

    def act(self, obs: dict, info: dict | None = None) -> int:
        """One sampled action; observations are ignored."""
        return int(self.rng.choice(len(self.probabilities), p=self.probabilities))


class FrequencyLearner:
    """The learner object the runner calls."""

    name = "frequency"
    config_cls = FrequencyConfig

    def fit(self, episodes, config: FrequencyConfig, progress=None, task=None) -> FrequencyPolicy:
        """Count the demonstrated actions."""
        counts = np.full(15, config.smoothing)
        for episode in episodes:
            np.add.at(counts, np.asarray(episode.actions), 1.0)
        return FrequencyPolicy(counts / counts.sum(), config)

    def save(self, policy: FrequencyPolicy, path: str | Path, meta: dict | None = None) -> None:
        """Write the probabilities and config as JSON."""
        payload = {
            "probabilities": policy.probabilities.tolist(),
            "config": asdict(policy.config),
            "meta": meta,
        }
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps(payload))

    def load(self, path: str | Path) -> FrequencyPolicy:
        """Read what :meth:`save` wrote."""
        payload = json.loads(Path(path).read_text())
        return FrequencyPolicy(np.asarray(payload["probabilities"]), FrequencyConfig(**payload["config"]))
