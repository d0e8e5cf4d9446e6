"""The layout sampler: make a task's initial atoms true on a fresh grid, deterministically from the seed.

:func:`plan_init` says what a layout must satisfy (the task's initial atoms grounded and grouped per object, and
the goal's demands: :class:`InitPlan`); :class:`Placer` places one draw (walls and doors, furniture, items on /
inside / under their targets, the agent), every random choice from the generator handed in; a placement that
cannot be made raises :class:`SamplingError` and :func:`sample_world` draws again from the same generator (never
dropped). It yields only layouts in which every object can be faced from a cell the agent can walk to, with
doorways and their neighbours kept free.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from minibehavior_abil.env.actions import drop_in_levels
from minibehavior_abil.env.predicates import holds
from minibehavior_abil.env.reachability import Demand, solvable
from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.task import TaskSpec

__all__ = ["InitPlan", "MAX_ATTEMPTS", "SamplingError", "goal_demands", "plan_init", "sample_world"]


PLACEMENTS = ("onfloor", "ontop", "inside", "under")
Fact = tuple[str, ...]


class SamplingError(RuntimeError):
    """No valid layout was found (the task's placements are impossible or too crowded)."""


@dataclass(frozen=True)
class InitPlan:
    """The grounded initial atoms of a task, grouped per object."""

    placement: dict[str, tuple[str, str | None]]  # object -> (predicate, target instance/category or None)
    rooms: dict[str, int]
    states: tuple[tuple[str, str, bool], ...]  # (state, object, value)
    demands: tuple[
        Demand, ...
    ] = ()  # what the goal puts on top of / inside / next to each piece of furniture
    goal: logic.Expr | None = None  # the grounded goal: a layout where it already holds is resampled


def plan_init(spec: TaskSpec, catalog: Catalog) -> InitPlan:
    """Ground the init entries (``and`` and ``forall`` over instances, nested) and group the literals per object."""
    placement: dict[str, tuple[str, str | None]] = {}
    rooms: dict[str, int] = {}
    states: list[tuple[str, str, bool]] = []
    for expr in spec.init:
        for atom in logic.conjuncts(logic.ground(expr, spec.objects_by_category())):
            value = not isinstance(atom, logic.Not)
            fact = (atom.item if isinstance(atom, logic.Not) else atom).fact()  # type: ignore[union-attr]
            if fact[0] == "inroom":
                rooms[fact[1]] = int(fact[2])
            elif fact[0] in PLACEMENTS:
                where = (fact[0], fact[2] if len(fact) > 2 else None)
                if placement.get(fact[1], where) != where:  # a nested forall may repeat the same placement
                    raise SamplingError(f"{spec.path}: {fact[1]} has two placements in init")
                placement[fact[1]] = where
            else:
                states.append((fact[0], fact[1], value))
    return InitPlan(placement, rooms, tuple(states), goal_demands(spec, catalog), spec.grounded_goal())


def goal_demands(spec: TaskSpec, catalog: Catalog) -> tuple[Demand, ...]:
    """The goal atoms (top-level conjuncts) that put items on top of / inside / next to each piece of furniture.

    An item the goal puts next to an item of a ``nextto`` demand counts for that demand too: it may take a
    cell of the ring around the furniture.
    """
    counts: dict[tuple[str, str], dict[str, Fact]] = {}
    furniture = {name for name, cat in spec.instances() if catalog[cat].furniture}
    atoms = [_single(part) for part in logic.conjuncts(spec.grounded_goal())]
    relations = ("ontop", "inside", "nextto")
    for part in atoms:
        if isinstance(part, logic.Atom) and part.pred in relations and part.args[1] in furniture:
            counts.setdefault((part.pred, part.args[1]), {})[part.args[0]] = part.fact()
    for part in atoms:
        if isinstance(part, logic.Atom) and part.pred == "nextto" and part.args[1] not in furniture:
            for (relation, _), items in counts.items():
                if relation == "nextto" and part.args[1] in items:
                    items.setdefault(part.args[0], part.fact())
    demands = [Demand(rel, name, tuple(items.values())) for (rel, name), items in sorted(counts.items())]
    return tuple(demands) + _counted_demands(atoms, furniture)


def _counted_demands(parts: list[logic.Expr], furniture: set[str]) -> tuple[Demand, ...]:
    """``(exactly (n) (ontop x1 f) (ontop x2 f) ...)`` (a ground ``forn``) needs room for ``n`` items at ``f``."""
    out = []
    for part in parts:
        if not isinstance(part, logic.Exactly) or not part.count:
            continue
        facts = {item.fact() for item in part.items if isinstance(item, logic.Atom)}
        targets = {(fact[0], fact[2]) for fact in facts if len(fact) == 3}
        if len(facts) == len(part.items) and len(targets) == 1:
            relation, name = targets.pop()
            if relation in ("ontop", "inside") and name in furniture:
                out.append(Demand(relation, name, tuple(sorted(facts))[: part.count]))
    return tuple(out)


def _single(part: logic.Expr) -> logic.Expr:
    """A one-way disjunction (``exists`` over a single instance) is its only disjunct."""
    return part.items[0] if isinstance(part, logic.Or) and len(part.items) == 1 else part


def room_rects(spec: TaskSpec) -> list[tuple[int, int, int, int]]:
    """Interior rectangle ``(x0, y0, x1, y1)`` (inclusive) of each room, row-major."""
    step = spec.room_size - 1
    return [
        (c * step + 1, r * step + 1, c * step + step - 1, r * step + step - 1)
        for r in range(spec.rows)
        for c in range(spec.cols)
    ]


def build_walls(world: World, spec: TaskSpec, rng: np.random.Generator) -> set[tuple[int, int]]:
    """Wall the rooms, cut one door in each shared wall; return the doorway cells and their neighbours."""
    step = spec.room_size - 1
    for x in range(world.width):
        for y in range(world.height):
            if x % step == 0 or y % step == 0:
                world.wall[x][y] = True
    doors = set()
    for r in range(spec.rows):
        for c in range(spec.cols):
            x0, y0 = c * step, r * step
            if c + 1 < spec.cols:  # door in the shared vertical wall
                doors.add((x0 + step, y0 + 1 + int(rng.integers(step - 1))))
            if r + 1 < spec.rows:
                doors.add((x0 + 1 + int(rng.integers(step - 1)), y0 + step))
    for x, y in doors:
        world.wall[x][y] = False
        world.door[x][y] = True
    world.door_list = sorted(doors)
    return {(x + dx, y + dy) for x, y in doors for dx, dy in ((0, 0), *DIR_TO_VEC)}


class Placer:
    """Places the objects of one draw; raises :class:`SamplingError` when a placement cannot be made."""

    def __init__(
        self, world: World, spec: TaskSpec, plan: InitPlan, rng: np.random.Generator, keep_free: set
    ) -> None:
        self.world, self.spec, self.plan, self.rng, self.keep_free = world, spec, plan, rng, keep_free
        self.rects = room_rects(spec)

    def _rect_for(self, obj: Obj) -> tuple[int, int, int, int]:
        if obj.name in self.plan.rooms:
            return self.rects[self.plan.rooms[obj.name]]
        return self.rects[int(self.rng.integers(len(self.rects)))] if len(self.rects) > 1 else self.rects[0]

    def _free(self, x: int, y: int) -> bool:
        return self.world.is_empty(x, y) and (x, y) not in self.keep_free

    def place_furniture(self, obj: Obj) -> None:
        w, h = obj.category.footprint
        for _ in range(200):
            x0, y0, x1, y1 = self._rect_for(obj)
            if x1 - x0 + 1 < w or y1 - y0 + 1 < h:
                continue
            x = x0 + int(self.rng.integers(x1 - x0 + 2 - w))
            y = y0 + int(self.rng.integers(y1 - y0 + 2 - h))
            if all(self._free(x + i, y + j) for i in range(w) for j in range(h)):
                self.world.put_furniture(obj, x, y)
                return
        raise SamplingError(f"no room for {obj.name} ({w}x{h})")

    def place_on_floor(self, obj: Obj) -> None:
        for _ in range(400):
            x0, y0, x1, y1 = self._rect_for(obj)
            x, y = x0 + int(self.rng.integers(x1 - x0 + 1)), y0 + int(self.rng.integers(y1 - y0 + 1))
            if self._free(x, y):
                self.world.put_item(obj, x, y, 0)
                return
        raise SamplingError(f"no free floor cell for {obj.name}")

    def _targets(self, target: str) -> list[Obj]:
        if target in self.world.by_name:
            return [self.world.by_name[target]]
        return [o for o in self.world.objects if o.category.name == target]

    def _options(self, relation: str, holder: Obj) -> list[tuple[int, int, int]]:
        world = self.world
        if holder.pos is None:
            return []
        if not holder.furniture:
            x, y = holder.pos
            level = holder.level + 1
            ok = relation == "ontop" and level < 3 and world.items[x][y][level] is None
            return [(x, y, level)] if ok else []
        options = []
        for x, y in holder.cells:
            cell = world.items[x][y]
            if relation == "ontop":
                level = holder.category.top_level + 1
                if level < 3 and cell[level] is None:
                    options.append((x, y, level))
            elif relation == "under":
                if holder.category.bottom_level > 0 and cell[0] is None:
                    options.append((x, y, 0))
            elif relation == "inside":
                levels = _inside_levels(world, x, y)
                if levels and all(item is None for item in cell):  # distinct cells, as the paper's copy
                    options.append((x, y, levels[0]))
        return options

    def place_related(self, obj: Obj, relation: str, target: str) -> None:
        options = [opt for holder in self._targets(target) for opt in self._options(relation, holder)]
        if not options:
            raise SamplingError(f"no place for ({relation} {obj.name} {target})")
        x, y, level = options[int(self.rng.integers(len(options)))]
        self.world.put_item(obj, x, y, level)

    def place_agent(self) -> None:
        world = self.world
        for _ in range(400):
            x0, y0, x1, y1 = self.rects[int(self.rng.integers(len(self.rects)))]
            x, y = x0 + int(self.rng.integers(x1 - x0 + 1)), y0 + int(self.rng.integers(y1 - y0 + 1))
            direction = int(self.rng.integers(4))
            fx, fy = x + DIR_TO_VEC[direction][0], y + DIR_TO_VEC[direction][1]
            if world.is_empty(x, y) and world.in_bounds(fx, fy) and world.is_empty(fx, fy):
                world.agent_pos, world.agent_dir = (x, y), direction
                return
        raise SamplingError("no free cell for the agent")


def _inside_levels(world: World, x: int, y: int) -> list[int]:
    piece = world.furn[x][y]
    if piece is None:
        return []
    was_open = piece.states.get("open")
    if was_open is not None:
        piece.states["open"] = True  # placement ignores whether the container is closed
    levels = drop_in_levels(world, x, y)
    if was_open is not None:
        piece.states["open"] = was_open
    return levels


def item_order(items: list[Obj], plan: InitPlan, world: World) -> list[Obj]:
    """Items whose placement target is already placed come first (plates before their hamburgers)."""
    pending, ordered, placed = list(items), [], {o.name for o in world.objects if o.furniture}
    while pending:
        ready = [o for o in pending if _target_ready(o, plan, world, placed, pending)]
        if not ready:
            raise SamplingError("init placements form a cycle: " + ", ".join(o.name for o in pending))
        for obj in ready:
            ordered.append(obj)
            placed.add(obj.name)
            pending.remove(obj)
    return ordered


def _target_ready(obj: Obj, plan: InitPlan, world: World, placed: set[str], pending: list[Obj]) -> bool:
    relation, target = plan.placement.get(obj.name, ("onfloor", None))
    if target is None:
        return True
    if target in world.by_name:
        return target in placed
    return not any(o.category.name == target for o in pending if o is not obj)


MAX_ATTEMPTS = 500


def _draw(spec: TaskSpec, catalog: Catalog, plan: InitPlan, rng: np.random.Generator) -> World:
    objects = [Obj(name, spec.category(cat, catalog), i) for i, (name, cat) in enumerate(spec.instances())]
    world = World(spec.width, spec.height, spec.room_size, objects)
    keep_free = build_walls(world, spec, rng)
    placer = Placer(world, spec, plan, rng, keep_free)
    for obj in objects:
        if obj.furniture:
            placer.place_furniture(obj)
    for obj in item_order([o for o in objects if not o.furniture], plan, world):
        relation, target = plan.placement.get(obj.name, ("onfloor", None))
        if target is None:
            placer.place_on_floor(obj)
        else:
            placer.place_related(obj, relation, target)
    for state, name, value in plan.states:
        world.by_name[name].states[state] = value
    placer.place_agent()
    return world


def sample_world(
    spec: TaskSpec, catalog: Catalog, rng: np.random.Generator, plan: InitPlan | None = None
) -> World:
    """Draw layouts from ``rng`` until one is valid; the result depends only on the generator's state."""
    plan = plan or plan_init(spec, catalog)
    last = ""
    for _ in range(MAX_ATTEMPTS):
        try:
            world = _draw(spec, catalog, plan, rng)
        except SamplingError as exc:
            last = str(exc)
            continue
        if plan.goal is not None and logic.evaluate(plan.goal, partial(holds, world)):
            last = "the goal already holds"  # a free success would inflate every method's score
            continue
        if solvable(world, plan.demands):
            return world
        last = "some object cannot be reached"
    raise SamplingError(
        f"{spec.path}: no valid layout for {spec.key}/{spec.variant} in {MAX_ATTEMPTS} draws ({last})"
    )
