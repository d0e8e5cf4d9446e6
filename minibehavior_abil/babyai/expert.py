"""The BabyAI suite's expert: minigrid's ``BabyAIBot`` planning on the level, in the shared action indices, and
its recorded demonstrations.

The bot is a subgoal-stack planner (go next to, pick up, open, drop); with the whole 7x7 room in view its
paths are short (3 to 13 steps on these levels, ``docs/babyai.md``). It is privileged: it reads the level, not
the observation. :func:`babyai_expert_episode` records one run of it as a demonstration episode (every state's
privileged label is the bot's current subgoal): the BabyAI domain's ``generate`` function of
:func:`minibehavior_abil.data.demos.get_or_create_demos`, as
:func:`minibehavior_abil.data.expert_episodes.expert_episode` is Mini-BEHAVIOR's. ``python -m
minibehavior_abil.babyai.expert`` prints the bot's episode lengths.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
from minigrid.utils.baby_ai_bot import BabyAIBot

from minibehavior_abil.babyai.env import FROM_MINIGRID, BabyAIEnv
from minibehavior_abil.babyai.task import BabyTaskSpec, all_babyai_specs
from minibehavior_abil.data.episode import Episode
from minibehavior_abil.data.rollout import record_episode
from minibehavior_abil.experts.expert import ExpertConfig, ExpertError


def babyai_env(env: gym.Env) -> BabyAIEnv:
    """The :class:`BabyAIEnv` under ``env``'s wrappers (the bot plans on its level)."""
    unwrapped = env.unwrapped
    if not isinstance(unwrapped, BabyAIEnv):
        raise TypeError(f"the bot drives a BabyAIEnv, not {type(unwrapped).__name__}")
    return unwrapped


class BotExpert:
    """Drives a :class:`BabyAIEnv` with ``BabyAIBot``; one instance per episode (the bot keeps a plan)."""

    def __init__(self) -> None:
        self.bot: BabyAIBot | None = None
        self.last: int | None = None

    def _bot(self, env: gym.Env) -> BabyAIBot:
        if self.bot is None:
            self.bot = BabyAIBot(babyai_env(env).level)
        return self.bot

    def act(self, env: gym.Env) -> int:
        """The bot's next action as a shared primitive index (its ``done`` becomes the no-op ``open``)."""
        native = self._bot(env).replan(self.last)
        self.last = int(native)
        return FROM_MINIGRID.get(int(native), 4)

    def labels(self, env: gym.Env) -> dict[str, str]:
        """Privileged label of the current state: the bot's current subgoal (``done`` once its stack is empty)."""
        stack = self._bot(env).stack
        return {"subgoal": type(stack[-1]).__name__ if stack else "done"}


class BotPolicy:
    """The bot as an evaluated policy (the ``bot`` diagnostic row): it acts on the bound env's level."""

    def __init__(self) -> None:
        self._env: BabyAIEnv | None = None
        self._expert = BotExpert()
        self.diagnostics: dict[str, Any] = {}

    def bind(self, env: gym.Env) -> None:
        """Attach the environment whose level the bot plans on (called by the evaluation)."""
        self._env = babyai_env(env)

    def reset(self, task: Any = None) -> None:
        """Start an episode: a fresh bot, created at the first action (after the env's reset)."""
        self._expert = BotExpert()

    def act(self, obs: dict, info: dict | None = None) -> int:
        """The bot's next action."""
        if self._env is None:
            raise RuntimeError("BotPolicy.bind(env) must be called before act()")
        return self._expert.act(self._env)


class BotLearner:
    """The ``bot`` learner: ``fit`` returns a :class:`BotPolicy` without reading any demonstration."""

    name = "bot"
    config_cls = ExpertConfig
    needs_demos = False

    def fit(
        self, episodes: Sequence[Any], config: ExpertConfig, progress: Any = None, task: Any = None
    ) -> BotPolicy:
        """No training."""
        return BotPolicy()

    def save(self, policy: BotPolicy, path: str | Path, meta: Mapping[str, Any] | None = None) -> None:
        """Write a small JSON marker file (there are no weights), as the ``expert`` learner does."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(
            json.dumps({"learner": self.name, "meta": dict(meta or {})}, sort_keys=True, default=str)
        )

    def load(self, path: str | Path) -> BotPolicy:
        """A fresh :class:`BotPolicy` (the file only marks that the row was run)."""
        return BotPolicy()


def babyai_expert_episode(spec: BabyTaskSpec, seed: int) -> Episode:
    """Reset ``spec``'s environment with ``seed`` and record the bot until the mission succeeds.

    Raises:
        ExpertError: the bot did not succeed within the task's ``max_steps`` (the tests check 200 seeds of
            every task and variant).
    """
    env = BabyAIEnv(spec)
    expert = BotExpert()
    episode = record_episode(env, expert.act, seed, label_fn=expert.labels)
    if not episode.success:
        raise ExpertError(
            f"{spec.key}/{spec.variant} seed {seed}: the bot did not succeed within {spec.max_steps} steps"
        )
    return episode


def bot_length_table(seeds: int = 200) -> str:
    """Markdown table of the bot's episode lengths on ``seeds`` seeds of every (task, variant)."""
    import numpy as np

    lines = ["| gym id | solved | mean steps | max steps |", "|:--|--:|--:|--:|"]
    for spec in all_babyai_specs():
        lengths = [len(babyai_expert_episode(spec, seed)) for seed in range(seeds)]
        lines.append(
            f"| `{spec.gym_id}` | {len(lengths)}/{seeds} | {np.mean(lengths):.2f} | {max(lengths)} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(bot_length_table())
