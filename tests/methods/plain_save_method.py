"""A test double for issue 27.4: a learner written from docs/custom_method.md alone, whose ``save`` opens its
path with plain ``open(path, "wb")`` and so relies on the runner having made the checkpoint's folder.

Scored with ``--methods plain_save_method:PlainSaveLearner`` and ``tests/methods`` on ``PYTHONPATH``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class PlainSaveConfig:
    """No hyperparameters but the learner seed."""

    seed: int = 0


class TurnLeftPolicy:
    """Always turns left."""

    def reset(self, task=None) -> None:
        """Nothing to forget."""

    def act(self, obs: dict, info: dict | None = None) -> int:
        """``left``."""
        return 0


class PlainSaveLearner:
    """Trains instantly on no demonstrations; writes its checkpoint without creating any folder."""

    name = "plain-save"
    config_cls = PlainSaveConfig
    needs_demos = False

    def fit(self, episodes, config: PlainSaveConfig, progress=None, task=None) -> TurnLeftPolicy:
        """The constant policy."""
        return TurnLeftPolicy()

    def save(self, policy: TurnLeftPolicy, path: Path, meta: dict) -> None:
        """Write ``meta`` as JSON into ``path``, whose folder the runner made (FileNotFoundError otherwise)."""
        with open(path, "wb") as handle:
            handle.write(json.dumps({"meta": meta}).encode("utf-8"))

    def load(self, path: Path) -> TurnLeftPolicy:
        """The constant policy (the file is read to show it is there)."""
        json.loads(Path(path).read_bytes())
        return TurnLeftPolicy()
