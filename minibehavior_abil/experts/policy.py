"""The expert as a learner row (``expert`` in the leaderboard's diagnostics): no training, privileged acting.

:class:`ExpertLearner` follows the learner protocol of :mod:`minibehavior_abil.learners` (``fit``, ``save``,
``load``) so the runner can evaluate the expert like any method; its policy reads the simulator itself
(``bind(env)``) and the privileged facts in ``info``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from minibehavior_abil.experts.careful import LayoutExperts
from minibehavior_abil.experts.expert import KnowledgeExpert
from minibehavior_abil.spec.task import TaskSpec


@dataclass(frozen=True)
class ExpertConfig:
    """The expert has no hyperparameters.

    Attributes:
        seed: accepted for the uniform job interface; the expert is deterministic and ignores it.
    """

    seed: int = 0


class ExpertPolicy:
    """Acts with :class:`KnowledgeExpert` on the bound environment's world (privileged)."""

    def __init__(self) -> None:
        self._env: Any = None
        self._expert: KnowledgeExpert | None = None
        self._experts: LayoutExperts | None = None  # of the last episode's spec: built once per spec
        self.diagnostics: dict[str, Any] = {}

    def bind(self, env: Any) -> None:
        """Attach the environment whose world the expert reads (called by the evaluation)."""
        self._env = env.unwrapped

    def reset(self, task: TaskSpec | None = None) -> None:
        """Start an episode of ``task`` (default: the bound environment's task)."""
        if self._env is None:
            raise RuntimeError("ExpertPolicy.bind(env) must be called before reset()")
        spec = task if task is not None else self._env.task
        if self._experts is None or self._experts.spec != spec:
            self._experts = LayoutExperts(spec)
        self._expert = self._experts.for_layout(
            self._env.world
        )  # as the demonstrations choose (greedy first)
        self._expert.reset()

    def act(self, obs: dict, info: dict | None = None) -> int:
        """The expert's next action (``info["facts"]`` saves recomputing the true facts)."""
        if self._expert is None:
            self.reset()
        assert self._expert is not None
        facts = info.get("facts") if info else None
        return self._expert.act(self._env.world, facts)


class ExpertLearner:
    """The ``expert`` learner: ``fit`` returns an :class:`ExpertPolicy` without reading any demonstration."""

    name = "expert"
    config_cls = ExpertConfig
    needs_demos = False

    def fit(
        self,
        episodes: Sequence[Any],
        config: ExpertConfig,
        progress: Any = None,
        task: TaskSpec | None = None,
    ) -> ExpertPolicy:
        """No training."""
        return ExpertPolicy()

    def save(self, policy: ExpertPolicy, path: str | Path, meta: Mapping[str, Any] | None = None) -> None:
        """Write a small JSON marker file (there are no weights)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(
            json.dumps({"learner": self.name, "meta": dict(meta or {})}, sort_keys=True, default=str)
        )

    def load(self, path: str | Path) -> ExpertPolicy:
        """A fresh :class:`ExpertPolicy` (the file only marks that the row was run)."""
        return ExpertPolicy()
