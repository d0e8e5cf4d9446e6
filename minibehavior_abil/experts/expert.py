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

from collections.abc import Iterable
from dataclasses import dataclass, field

from minibehavior_abil.env.actions import Action
from minibehavior_abil.env.reachability import reachable_cells
from minibehavior_abil.env.world import World
from minibehavior_abil.experts import execute
from minibehavior_abil.experts.lookahead import StepModel
from minibehavior_abil.experts.navigation import Navigator, pose_after
from minibehavior_abil.spec.fsm.machine import ground_fsm, load_fsm
from minibehavior_abil.spec.fsm.model import GroundFsm
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase, load_knowledge
from minibehavior_abil.spec.task import TaskSpec, load_task, variant_names

Fact = tuple[str, ...]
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
        symbolic = execute.project(world, self.fsm.atoms) if facts is None else self.fsm.symbolic_state(facts)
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
