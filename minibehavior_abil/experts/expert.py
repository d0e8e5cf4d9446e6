"""The knowledge-driven expert: follow the task's FSM, realise each edge's operator with shortest paths.

At every step the expert reads the world's true facts (it is privileged), projects them onto the knowledge
base's tracked atoms and finds its symbolic state. It keeps emitting its current plan while the symbolic state
and the agent's pose are as planned; otherwise it decides again: among the edges enabled in the state (KB edge
order is the priority), it takes the first KB edge that can be realised. One breadth-first search over poses
serves all of that edge's bindings: the nearest target fixes the binding (what: the nearest object that still
needs the operator), and among the binding's cells the one minimising its path plus the distance on to the next
edge's target wins (where). That lookahead sees only what the agent sees: an item inside a closed container is
no target of it, so the expert does not open a cabinet from the cell of the item inside, which no learner could
imitate (``tests/test_expert_observability.py``). A target counts only if simulating the effect primitive
there yields exactly the edge's successor state and leaves every object a later edge may face faceable (and
room for what the goal still puts next to a piece of furniture:
:func:`~minibehavior_abil.env.reachability.solvable`), so a drop never walls in what the rest of the task
needs. The plan is the path to face the target, then the effect primitive. No task-specific
code: everything comes from ``knowledge/*.yaml``.

Realising an operator reads the operator's ``execute`` (docs/knowledge.md): ``face: ?x`` targets the cells of
object ``?x``; ``face_free_floor_next_to: ?q`` the empty floor cells edge-adjacent to ``?q``. ``then`` names the
primitive: ``pickup`` (``pickup_k`` at the item's level), ``drop_on`` (``drop_k`` at the first free level above
the target), ``drop_under`` (below the furniture's lowest level), ``drop_in``, ``drop_0``, ``open``, ``close``,
``toggle``, ``slice`` or ``cook`` (:func:`targets`); :func:`simulate` runs a primitive on a copy of the world,
so the expert only commits to a target whose outcome is exactly the edge's successor state. It refuses a step
that leaves an object it may still need unfaceable (walled in by dropped items; :func:`needed_objects`: the
face targets of every ground edge reachable in the FSM); the others (placed for good, distractors, furniture it
only drops things next to) may be walled in. :class:`StepModel` holds what the look ahead needs of a task (its
knowledge base, ground FSM and goal) and nothing of an episode, so one instance serves every decision.

The greedy expert (:class:`KnowledgeExpert`) checks only that each step keeps
every object it still needs reachable. On a few layouts (thawing_frozen_food: 4 of 3,100 seeds) a step it takes
leaves the next fish no cell by the sink two decisions later, and it stops with an :class:`ExpertError`. The
careful expert checks that far ahead, at a few times the cost per decision. A layout is given the careful
expert only when the greedy one does not solve it, so every demonstration the greedy expert makes stays as it
was: :func:`expert_episode <minibehavior_abil.data.expert_episodes.expert_episode>` records again with the
careful expert after a failure, and :class:`ExpertPolicy` (which cannot
replay an episode) first runs the greedy expert on a copy of the world (:class:`LayoutExperts`).

The expert as a learner row (``expert`` in the leaderboard's diagnostics): :class:`ExpertLearner` follows the
learner protocol of :mod:`minibehavior_abil.learners` (``fit``, ``save``, ``load``) so the runner can evaluate
the expert like any method, with no training; its policy reads the simulator itself (``bind(env)``) and the
privileged facts in ``info``.

>>> import numpy as np
>>> from minibehavior_abil.env.household import HouseholdEnv
>>> env = HouseholdEnv("installing_a_printer")
>>> _, info = env.reset(seed=0)
>>> expert = KnowledgeExpert.for_task("installing_a_printer")
>>> done = False
>>> while not done:
...     _, _, done, truncated, info = env.step(expert.act(env.world, info["facts"]))
>>> info["success"], expert.decision.operator
(True, 'toggle_on')
"""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import groupby
from pathlib import Path
from typing import Any

import numpy as np

from minibehavior_abil.env import actions, dynamics, predicates
from minibehavior_abil.env.actions import Action, drop_in_levels, drop_levels
from minibehavior_abil.env.reachability import cuts_off_floor, reachable_cells, solvable
from minibehavior_abil.env.sampler import goal_demands
from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World
from minibehavior_abil.experts.navigation import Navigator, pose_after
from minibehavior_abil.spec.catalog import load_catalog
from minibehavior_abil.spec.fsm.machine import ground_fsm, load_fsm
from minibehavior_abil.spec.fsm.model import GroundFsm
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.knowledge.kb import Edge, KnowledgeBase, load_knowledge
from minibehavior_abil.spec.task import TaskSpec, load_task, variant_names

Fact = tuple[str, ...]
Target = tuple[tuple[int, int], int]
"""A cell to face and the effect primitive to emit there."""

_SIMPLE = {
    "open": Action.open,
    "close": Action.close,
    "toggle": Action.toggle,
    "slice": Action.slice,
    "cook": Action.cook,
    "drop_in": Action.drop_in,
}


def _drop_level(world: World, cell: tuple[int, int], target: Obj, then: str) -> int | None:
    levels = drop_levels(world, *cell)
    if then == "drop_on":
        top = target.category.top_level if target.furniture else target.level
        above = [lv for lv in levels if lv > top]
        return min(above) if above else None
    if then == "drop_under":
        below = [lv for lv in levels if lv < target.category.bottom_level] if target.furniture else []
        return min(below) if below else None
    return 0 if 0 in levels and world.furn[cell[0]][cell[1]] is None else None


def _face_cells(world: World, target: Obj, mode: str) -> list[tuple[int, int]]:
    if mode == "face":
        return list(target.cells)
    own = set(target.cells)
    out = []
    for x, y in target.cells:
        for dx, dy in DIR_TO_VEC:
            cell = (x + dx, y + dy)
            if cell not in own and cell not in out and world.in_bounds(*cell) and world.is_empty(*cell):
                out.append(cell)
    return out


def targets(world: World, edge: Edge, binding: dict[str, str]) -> list[Target]:
    """Every (cell, primitive) that could realise ``edge`` under ``binding`` in ``world`` (unverified)."""
    target = world.by_name[binding[edge.execute.var]]
    if target.pos is None:
        return []
    then = edge.execute.then
    out: list[Target] = []
    for cell in _face_cells(world, target, edge.execute.mode):
        if then == "pickup":
            action = Action.pickup_0 + target.level
        elif then in _SIMPLE:
            if then == "drop_in" and not drop_in_levels(world, *cell):
                continue
            action = _SIMPLE[then]
        else:
            level = _drop_level(world, cell, target, then)
            if level is None:
                continue
            action = Action.drop_0 + level
        if action in edge.effect_actions:
            out.append((cell, int(action)))
    return out


def project(world: World, atoms: Sequence[Fact]) -> frozenset[Fact]:
    """The tracked atoms that hold in ``world``."""
    holds = predicates.holds
    return frozenset(atom for atom in atoms if holds(world, atom))


def simulate(
    world: World, pose: tuple[tuple[int, int], int], action: int, rng: np.random.Generator
) -> World | None:
    """A copy of ``world`` after emitting ``action`` from ``pose`` (``None`` if the action would fail)."""
    twin = world.copy()
    twin.agent_pos, twin.agent_dir = pose
    if not actions.apply(twin, action, rng):
        return None
    dynamics.update(twin, dynamics.build_index(twin))
    return twin


FACE = "face"


def needed_objects(kb: KnowledgeBase, fsm: GroundFsm) -> tuple[frozenset[str], ...]:
    """Per FSM state: the objects some ground edge reachable from it (itself included) must face.

    A backward fixed point over the ground transitions, with object sets as bit masks.
    """
    lifted = {edge.index: edge for edge in kb.edges}
    names: dict[str, int] = {}
    own = [0] * len(fsm.states)
    into: dict[int, list[int]] = {}
    for ground in fsm.edges:
        execute = lifted[ground.lifted].execute
        if execute.mode == FACE:
            target = dict(ground.binding)[execute.var]
            own[ground.src] |= 1 << names.setdefault(target, len(names))
        into.setdefault(ground.dst, []).append(ground.src)
    needed = list(own)
    queue = deque(range(len(needed)))
    while queue:
        state = queue.popleft()
        for src in into.get(state, ()):
            merged = needed[src] | needed[state]
            if merged != needed[src]:
                needed[src] = merged
                queue.append(src)
    by_bit = sorted(names, key=names.__getitem__)
    return tuple(frozenset(n for i, n in enumerate(by_bit) if mask >> i & 1) for mask in needed)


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
            for (x, y), action in targets(world, self._edges[ground.lifted], dict(ground.binding)):
                options.setdefault(nav.cell(x, y), []).append((e, action))
        return options

    def outcome(
        self, world: World, nav: Navigator, pose: int, action: int, dst: int, open_floor: int
    ) -> tuple[World | None, bool]:
        """The world after ``action`` from ``pose`` if it reaches exactly state ``dst`` (else ``None``), and
        whether it is safe: every object a later edge faces stays faceable, the goal keeps its room, and (when
        ``open_floor`` > 0) no free floor is cut off from the agent."""
        twin = simulate(world, nav.unpose(pose), action, self._rng)
        if twin is None or project(twin, self.fsm.atoms) != self.fsm.states[dst]:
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
            cells: set[int] = set()
            unseen = False
            for e in group:
                ground = self.fsm.edges[e]
                edge, binding = self._edges[ground.lifted], dict(ground.binding)
                if binding[edge.execute.var] in hidden:
                    unseen = True
                    continue
                cells.update(nav.cell(x, y) for (x, y), _ in targets(world, edge, binding))
            for pose in nav.hits(start, cells):
                return len(nav.path(pose)) + 1
            if unseen:
                return 0
        return UNREACHABLE


IDLE = int(Action.left)
"""What the expert emits in an accepting state (the goal already holds at reset: one step ends the episode)."""


CAREFUL_DEPTH = 2
"""How many decisions past a step a careful expert checks can still be realised (see :class:`KnowledgeExpert`)."""


class ExpertError(RuntimeError):
    """The expert cannot continue: the world left the FSM, or no enabled edge can be realised."""


@dataclass(frozen=True)
class Decision:
    """What the expert is doing: the ground edge (index into ``fsm.edges``, -1 if idle) and its plan."""

    state: int
    edge: int
    operator: str | None
    args: tuple[str, ...]
    plan: tuple[int, ...] = field(default=())


class KnowledgeExpert:
    """Generic expert for one (task, variant); :meth:`act` returns the next primitive action.

    ``careful``: also reject a step after which the next :data:`CAREFUL_DEPTH` decisions cannot all be realised
    (e.g. a first plate dropped where every cell left for the second walls in an apple). It changes a decision
    only where the greedy expert would reach a dead end that soon, and costs a few times more per decision, so
    it is used only on layouts the greedy expert does not solve (:mod:`.careful`).
    """

    def __init__(
        self, kb: KnowledgeBase, fsm: GroundFsm, spec: TaskSpec | None = None, careful: bool = False
    ) -> None:
        self.kb, self.fsm, self.careful = kb, fsm, careful
        self._steps = StepModel(kb, fsm, spec or load_task(fsm.task, fsm.variant))
        self._accepting = frozenset(fsm.accepting_states)
        self.decision: Decision | None = None
        self._plan: list[int] = []
        self._valid_for: tuple[int, tuple[tuple[int, int], int]] | None = None

    @classmethod
    def for_task(cls, key: str, variant: str = BASE, careful: bool = False) -> KnowledgeExpert:
        """The expert of ``(key, variant)`` with its cached knowledge base and ground FSM."""
        return cls(load_knowledge(key), load_fsm(key, variant), careful=careful)

    @classmethod
    def for_spec(cls, spec: TaskSpec, careful: bool = False) -> KnowledgeExpert:
        """The expert of a resolved task spec (cached ground FSM when the spec is a registered variant)."""
        if spec.variant in variant_names(spec.key) and load_task(spec.key, spec.variant) == spec:
            return cls.for_task(spec.key, spec.variant, careful)
        kb = load_knowledge(spec.key)  # a spec built outside the registry: ground it directly
        return cls(kb, ground_fsm(kb, spec), spec, careful)

    def reset(self) -> None:
        """Forget the current plan (call at the start of every episode)."""
        self.decision, self._plan, self._valid_for = None, [], None

    def state(self, world: World, facts: Iterable[Fact] | None = None) -> int:
        """The symbolic state index of the world (from ``facts`` when given: cheaper)."""
        symbolic = project(world, self.fsm.atoms) if facts is None else self.fsm.symbolic_state(facts)
        index = self.fsm.index_of(symbolic)
        if index is None:
            raise ExpertError(
                f"{self.fsm.task}/{self.fsm.variant}: the world left the FSM: {sorted(symbolic)}"
            )
        return index

    def prepare(self, world: World, facts: Iterable[Fact] | None = None) -> Decision:
        """Make sure a plan exists for ``world`` (deciding again if the world is not as planned); return it.

        Idempotent: a label function may call it before :meth:`act` to read the decision of this step.
        """
        state = self.state(world, facts)
        pose = (world.agent_pos, world.agent_dir)
        if not self._plan or self._valid_for != (state, pose):
            self._decide(world, state)
            self._valid_for = (state, pose)
        assert self.decision is not None
        return self.decision

    def act(self, world: World, facts: Iterable[Fact] | None = None) -> int:
        """The next primitive action for ``world`` (``facts``: its true facts, if already computed)."""
        self.prepare(world, facts)
        assert self._valid_for is not None
        state, pose = self._valid_for
        action = self._plan.pop(0)
        self._valid_for = (state, pose_after(pose, action))
        return action

    def labels(self, world: World, facts: Iterable[Fact] | None = None) -> dict[str, object]:
        """Privileged labels of the current step: FSM state and node, operator and arguments (``None``: idle)."""
        decision = self.prepare(world, facts)
        return {
            "fsm_state": decision.state,
            "fsm_node": self.fsm.node_of_state[decision.state],
            "operator": decision.operator,
            "args": list(decision.args),
        }

    # ------------------------------------------------------------------------------------------ deciding
    def _decide(self, world: World, state: int) -> None:
        if state in self._accepting:
            self.decision = Decision(state, -1, None, (), (IDLE,))
            self._plan = [IDLE]
            return
        nav = Navigator(world)
        start = nav.pose(world.agent_pos, world.agent_dir)
        for group_edges in self._steps.edge_groups(state):
            found = None
            for keep_open, careful in self._rules():
                found = found or self._realise(world, nav, start, group_edges, keep_open, careful)
            if found is not None:
                edge_index, plan = found
                edge = self.fsm.edges[edge_index]
                self.decision = Decision(state, edge_index, edge.operator, edge.args, tuple(plan))
                self._plan = plan
                return
        node = self.fsm.node_of_state[state]
        raise ExpertError(
            f"{self.fsm.task}/{self.fsm.variant}: no enabled edge can be realised in node {node!r} "
            f"(state {state}, {len(self.fsm.out_edge_indices(state))} enabled edges)"
        )

    def _rules(self) -> tuple[tuple[bool, bool], ...]:
        """(keep_open, careful) in the order :meth:`_decide` tries them: a careful expert falls back to the
        greedy rules when no step passes its check (the dead end may be unavoidable from here)."""
        greedy = ((True, False), (False, False))
        return ((True, True), (False, True), *greedy) if self.careful else greedy

    def _realise(
        self, world: World, nav: Navigator, start: int, edges: list[int], keep_open: bool, careful: bool
    ) -> tuple[int, list[int]] | None:
        """The best realisable (edge, plan) among ``edges`` (bindings of one KB edge), or ``None``.

        ``keep_open``: only steps that cut no free floor off from the agent (an item dropped on the floor
        blocks its cell); the expert tries these first, then any step that still walls in nothing it needs.
        ``careful``: only steps after which :meth:`.StepModel.continues` finds the next decisions realisable.

        Targets come nearest first; a target counts only if simulating its effect primitive gives exactly the
        edge's successor state. The nearest valid target fixes the binding (which objects). Among the target
        cells of that binding (e.g. the six cells of a cabinet), the one minimising its own cost plus the
        distance from there to the next edge's target wins (one step of lookahead over where, not what). The
        lookahead sees only what the agent can see now: an object inside a closed container is not a target
        of it, though the step may open the container (:meth:`.StepModel.next_cost`).
        """
        hidden = frozenset(obj.name for obj in world.objects if world.closed_container(obj))
        options = self._steps.options(world, nav, edges)
        cells = set(options)
        best: tuple[int, int, list[int]] | None = None
        open_floor = len(reachable_cells(world)) if keep_open else 0  # 0: cutting floor off is allowed
        for pose in nav.hits(start, cells):
            path = nav.path(pose)
            if best is not None and len(path) + 1 >= best[0]:
                break
            cell = nav.front(pose)
            better, walled_in = self._at_pose(
                world, nav, pose, path, options[cell], best, (open_floor, hidden, careful)
            )
            best = better or best
            if not walled_in:  # try a cell again from another pose only when this pose walled the agent in
                cells.discard(cell)
        return None if best is None else (best[1], best[2])

    def _at_pose(
        self,
        world: World,
        nav: Navigator,
        pose: int,
        path: list[int],
        options: list[tuple[int, int]],
        best: tuple[int, int, list[int]] | None,
        seen: tuple[int, frozenset[str], bool],
    ) -> tuple[tuple[int, int, list[int]] | None, bool]:
        """The first option realised from ``pose`` (its cost, edge and plan when it beats ``best``, else
        ``None``), and whether the outcome was right but the agent would wall itself in from this pose.

        ``seen``: the free floor the agent reaches now (0: walling floor off is allowed), the objects it
        cannot see now (hidden in closed containers), which the lookahead does not target, and whether the
        step must pass :meth:`.StepModel.continues`."""
        open_floor, hidden, careful = seen
        cell = nav.front(pose)
        walled_in = False
        for e, action in options:
            if best is not None and e != best[1]:
                continue
            dst = self.fsm.edges[e].dst
            twin, safe = self._steps.outcome(world, nav, pose, action, dst, open_floor)
            if twin is None:
                continue
            if not safe:
                walled_in = True
                continue
            if careful and not self._steps.continues(twin, dst, CAREFUL_DEPTH):
                continue
            x, y = cell % nav.width, cell // nav.width
            after = nav.with_cell(x, y, twin.is_walkable(x, y))
            total = len(path) + 1 + self._steps.next_cost(twin, after, pose, dst, hidden)
            return ((total, e, [*path, action]) if best is None or total < best[0] else None), False
        return None, walled_in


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
            twin = simulate(twin, (twin.agent_pos, twin.agent_dir), action, rng) or twin
        return expert.state(twin) in accepting
    except ExpertError:
        return False
    finally:
        expert.reset()


class LayoutExperts:
    """The greedy and the careful expert of one task spec, built once and chosen per layout.

    Building an expert grounds its knowledge base's step model, which costs more than probing a layout; an
    evaluation of many episodes of one spec keeps one instance (:class:`~minibehavior_abil.experts.expert.ExpertPolicy`).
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
