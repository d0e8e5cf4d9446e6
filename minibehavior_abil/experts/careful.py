"""Which expert a layout gets: the greedy expert, or the careful one where the greedy expert reaches a dead end.

The greedy expert (:class:`~minibehavior_abil.experts.expert.KnowledgeExpert`) checks only that each step keeps
every object it still needs reachable. On a few layouts (thawing_frozen_food: 4 of 3,100 seeds) a step it takes
leaves the next fish no cell by the sink two decisions later, and it stops with an :class:`ExpertError`. The
careful expert checks that far ahead, at a few times the cost per decision. A layout is given the careful
expert only when the greedy one does not solve it, so every demonstration the greedy expert makes stays as it
was: :func:`expert_episode <minibehavior_abil.data.expert_episodes.expert_episode>` records again with the
careful expert after a failure, and :class:`~minibehavior_abil.experts.policy.ExpertPolicy` (which cannot
replay an episode) first runs the greedy expert on a copy of the world (:class:`LayoutExperts`).
"""

from __future__ import annotations

import numpy as np

from minibehavior_abil.env.world import World
from minibehavior_abil.experts import execute
from minibehavior_abil.experts.expert import ExpertError, KnowledgeExpert
from minibehavior_abil.spec.task import TaskSpec


def solves(expert: KnowledgeExpert, world: World, steps: int) -> bool:
    """Whether ``expert`` reaches an accepting state of its FSM from ``world`` within ``steps`` actions, acting
    on a copy (``world`` is not changed; the expert is reset before and after)."""
    expert.reset()
    twin, rng = world.copy(), np.random.default_rng(0)
    accepting = set(expert.fsm.accepting_states)
    try:
        for _ in range(steps):
            if expert.prepare(twin).state in accepting:
                return True
            action = expert.act(twin)
            twin = execute.simulate(twin, (twin.agent_pos, twin.agent_dir), action, rng) or twin
        return expert.state(twin) in accepting
    except ExpertError:
        return False
    finally:
        expert.reset()


class LayoutExperts:
    """The greedy and the careful expert of one task spec, built once and chosen per layout.

    Building an expert grounds its knowledge base's step model, which costs more than probing a layout; an
    evaluation of many episodes of one spec keeps one instance (:class:`~minibehavior_abil.experts.policy.ExpertPolicy`).
    """

    def __init__(self, spec: TaskSpec) -> None:
        self.spec = spec
        self._greedy = KnowledgeExpert.for_spec(spec)
        self._careful: KnowledgeExpert | None = None

    def for_layout(self, world: World) -> KnowledgeExpert:
        """The greedy expert if it solves ``world`` within the task's ``max_steps``, else the careful one."""
        if solves(self._greedy, world, self.spec.max_steps):
            return self._greedy
        if self._careful is None:
            self._careful = KnowledgeExpert.for_spec(self.spec, careful=True)
        return self._careful
