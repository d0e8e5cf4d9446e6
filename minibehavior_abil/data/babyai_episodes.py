"""BabyAI expert demonstrations: one run of ``BabyAIBot`` recorded as an episode, and the bot's length table.

:func:`babyai_expert_episode` is the BabyAI suite's ``generate`` function of
:func:`minibehavior_abil.data.demos.get_or_create_demos` (``environment.expert`` in ``tasks/suites/babyai.yaml``),
as :func:`minibehavior_abil.data.expert_episodes.expert_episode` is Mini-BEHAVIOR's. Every state's privileged
label is the bot's current subgoal. ``python -m minibehavior_abil.data.babyai_episodes`` prints the lengths.
"""

from __future__ import annotations

from minibehavior_abil.data.episode import Episode
from minibehavior_abil.data.rollout import record_episode
from minibehavior_abil.env.babyai.env import BabyAIEnv
from minibehavior_abil.experts.babyai import BotExpert
from minibehavior_abil.experts.expert import ExpertError
from minibehavior_abil.spec.babyai import BabyTaskSpec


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

    from minibehavior_abil.spec.babyai import all_babyai_specs

    lines = ["| gym id | solved | mean steps | max steps |", "|:--|--:|--:|--:|"]
    for spec in all_babyai_specs():
        lengths = [len(babyai_expert_episode(spec, seed)) for seed in range(seeds)]
        lines.append(
            f"| `{spec.gym_id}` | {len(lengths)}/{seeds} | {np.mean(lengths):.2f} | {max(lengths)} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(bot_length_table())
