"""Expert demonstrations: one run of the knowledge-driven expert recorded as an episode with privileged labels.

:func:`expert_episode` is the ``generate`` function of :func:`minibehavior_abil.data.demos.get_or_create_demos`.
Besides the true facts (always recorded), every state carries the expert's labels: ``fsm_state`` (index into the
ground FSM's ``states``), ``fsm_node``, ``operator`` and ``args`` (the operator being executed in that state,
``None`` and ``[]`` once the goal holds).

>>> from minibehavior_abil.spec.task import load_task
>>> ep = expert_episode(load_task("installing_a_printer"), seed=0)
>>> ep.success, ep.privileged["operator"][0], ep.privileged["fsm_node"][-1]
(True, 'pick', 'done')
"""

from __future__ import annotations

from minibehavior_abil.data.episode import Episode
from minibehavior_abil.data.rollout import record_episode
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.env.world import World
from minibehavior_abil.experts.expert import ExpertError, KnowledgeExpert
from minibehavior_abil.spec.task import TaskSpec


def expert_episode(spec: TaskSpec, seed: int) -> Episode:
    """Reset ``spec``'s environment with ``seed`` and record the expert until the goal holds.

    The greedy expert first; on a layout where it reaches a dead end, the careful expert
    (:mod:`minibehavior_abil.experts.expert`), so what the greedy expert solves is recorded as it always was.

    Raises:
        ExpertError: neither expert reached the goal within the task's ``max_steps`` (never expected: the
            tests check every task and variant on hundreds of seeds).
    """
    try:
        return _recorded(spec, seed, careful=False)
    except ExpertError:
        return _recorded(spec, seed, careful=True)


def _recorded(spec: TaskSpec, seed: int, careful: bool) -> Episode:
    env = HouseholdEnv(spec)
    expert = KnowledgeExpert.for_spec(spec, careful=careful)
    expert.reset()
    episode = record_episode(
        env, lambda e: expert.act(_world(e)), seed, label_fn=lambda e: expert.labels(_world(e))
    )
    if not episode.success:
        raise ExpertError(
            f"{spec.key}/{spec.variant} seed {seed}: the {'careful' if careful else 'greedy'} expert did not "
            f"reach the goal within {spec.max_steps} steps"
        )
    return episode


def _world(env: HouseholdEnv) -> World:
    """The world of ``env`` while an episode is recorded (after its ``reset``)."""
    assert env.world is not None, "record_episode resets the env before it asks the actor"
    return env.world
