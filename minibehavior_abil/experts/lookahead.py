"""What a step of the expert leads to: the targets of an edge, the world after a step, and a look ahead.

:class:`StepModel` holds what these need of a task (its knowledge base, ground FSM and goal) and nothing of
an episode, so one instance serves every decision of :class:`~minibehavior_abil.experts.expert.KnowledgeExpert`.
"""

from __future__ import annotations

from itertools import groupby

import numpy as np

from minibehavior_abil.env.reachability import cuts_off_floor, solvable
from minibehavior_abil.env.sampler import goal_demands
from minibehavior_abil.env.world import World
from minibehavior_abil.experts import execute
from minibehavior_abil.experts.future import needed_objects
from minibehavior_abil.experts.navigation import Navigator
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.fsm.model import GroundFsm
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase
from minibehavior_abil.spec.task import TaskSpec

UNREACHABLE = 10_000
"""Lookahead cost of a successor state in which no edge has a reachable target."""


class StepModel:
    """The effects of candidate steps in one (task, variant), simulated on copies of the world."""

    def __init__(self, kb: KnowledgeBase, fsm: GroundFsm, spec: TaskSpec) -> None:
        self.fsm = fsm
        self._demands = goal_demands(spec, load_catalog())
        self._needed = needed_objects(kb, fsm)
        self._names = frozenset(name for name, _ in spec.instances())
        self._edges = {edge.index: edge for edge in kb.edges}
        self._accepting = frozenset(fsm.accepting_states)
        self._rng = np.random.default_rng(0)  # drop_in has a single choice when containers fill bottom-up

    def edge_groups(self, state: int) -> list[list[int]]:
        """The ground out-edges of ``state`` in knowledge-base priority, one list per lifted edge (its groundings,
        which differ only in which objects they bind)."""
        edges = self.fsm.out_edge_indices(state)
        return [list(group) for _, group in groupby(edges, key=lambda e: self.fsm.edges[e].lifted)]

    def continues(self, world: World, state: int, depth: int) -> bool:
        """Whether the next ``depth`` decisions from ``world`` (in ``state``, the agent where it stands) can be
        realised, each step safe as :meth:`outcome` checks (cutting floor off allowed, as a last resort is)."""
        if depth == 0 or state in self._accepting:
            return True
        nav = Navigator(world)
        start = nav.pose(world.agent_pos, world.agent_dir)
        for group in self.edge_groups(state):
            options = self.options(world, nav, group)
            cells = set(options)
            for pose in nav.hits(start, cells):
                cell, walled_in = nav.front(pose), False
                for e, action in options[cell]:
                    twin, safe = self.outcome(world, nav, pose, action, self.fsm.edges[e].dst, 0)
                    walled_in |= twin is not None and not safe
                    if twin is not None and safe and self.continues(twin, self.fsm.edges[e].dst, depth - 1):
                        return True
                if not walled_in:
                    cells.discard(cell)
        return False

    def options(self, world: World, nav: Navigator, edges: list[int]) -> dict[int, list[tuple[int, int]]]:
        """Target cell -> the (edge, effect primitive) pairs that might realise an edge there (unverified)."""
        options: dict[int, list[tuple[int, int]]] = {}
        for e in edges:
            ground = self.fsm.edges[e]
            for (x, y), action in execute.targets(world, self._edges[ground.lifted], dict(ground.binding)):
                options.setdefault(nav.cell(x, y), []).append((e, action))
        return options

    def outcome(
        self, world: World, nav: Navigator, pose: int, action: int, dst: int, open_floor: int
    ) -> tuple[World | None, bool]:
        """The world after ``action`` from ``pose`` if it reaches exactly state ``dst`` (else ``None``), and
        whether it is safe: every object a later edge faces stays faceable, the goal keeps its room, and (when
        ``open_floor`` > 0) no free floor is cut off from the agent."""
        twin = execute.simulate(world, nav.unpose(pose), action, self._rng)
        if twin is None or execute.project(twin, self.fsm.atoms) != self.fsm.states[dst]:
            return None, False
        if not solvable(twin, self._demands, self._names - self._needed[dst]):
            return twin, False
        front = nav.front(pose)
        cell = (front % nav.width, front // nav.width)
        return twin, not (open_floor and cuts_off_floor(world, twin, cell, open_floor))

    def next_cost(
        self, world: World, nav: Navigator, start: int, state: int, hidden: frozenset[str] = frozenset()
    ) -> int:
        """Steps from ``start`` to the nearest (unverified) target of the first edge group of ``state``.

        Targets on objects in ``hidden`` do not count, and a group whose targets are all hidden costs 0 (the
        agent cannot know where they are). Otherwise the expert would open a cabinet from the cell of the item
        inside it, which no learner can see: its demonstrations would walk past cells from which the cabinet
        is in reach, for a reason absent from the observations (making_tea's refrigerator and lemon).
        """
        if state in self._accepting:
            return 0
        for group in self.edge_groups(state):
            cells, unseen = set(), False
            for e in group:
                ground = self.fsm.edges[e]
                edge, binding = self._edges[ground.lifted], dict(ground.binding)
                if binding[edge.execute.var] in hidden:
                    unseen = True
                    continue
                cells.update(nav.cell(x, y) for (x, y), _ in execute.targets(world, edge, binding))
            for pose in nav.hits(start, cells):
                return len(nav.path(pose)) + 1
            if unseen:
                return 0
        return UNREACHABLE
