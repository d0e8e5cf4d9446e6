"""A test double for issue 9.3: a learner that raises the project's own error on the tasks it is told to fail.

Scored with ``--methods failing_method:FailingLearner`` and ``tests/methods`` on ``PYTHONPATH``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from minibehavior_abil.spec.errors import SpecError


@dataclass(frozen=True)
class FailingConfig:
    """``fail_on``: comma-separated task keys whose training raises a :class:`SpecError`."""

    seed: int = 0
    fail_on: str = "opening_packages"


class ConstantPolicy:
    """Always turns left."""

    def reset(self, task=None) -> None:
        """Nothing to forget."""

    def act(self, obs: dict, info: dict | None = None) -> int:
        """``left``."""
        return 0


class FailingLearner:
    """Trains instantly, except on the configured tasks, where it raises (with every SpecError field set)."""

    name = "failing"
    config_cls = FailingConfig
    needs_demos = False

    def fit(self, episodes, config: FailingConfig, progress=None, task=None) -> ConstantPolicy:
        """Raise on the tasks of ``config.fail_on``."""
        if task is not None and task.key in config.fail_on.split(","):
            raise SpecError(
                task.path, "deliberate failure for the test", key="objects", line=7, choices=["a"]
            )
        return ConstantPolicy()

    def save(self, policy: ConstantPolicy, path: str | Path, meta: dict | None = None) -> None:
        """Write a small JSON file."""
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps({"meta": meta or {}}, default=str))

    def load(self, path: str | Path) -> ConstantPolicy:
        """The constant policy."""
        return ConstantPolicy()
