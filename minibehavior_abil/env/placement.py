"""Placing one layout draw: walls and doors, furniture, items on / inside / under their targets, the agent.

Every random choice comes from the generator handed in; a placement that cannot be made raises
:class:`~minibehavior_abil.env.init_plan.SamplingError` and the sampler draws again.
"""

from __future__ import annotations

import numpy as np

from minibehavior_abil.env.actions import drop_in_levels
from minibehavior_abil.env.init_plan import InitPlan, SamplingError
from minibehavior_abil.env.world import DIR_TO_VEC, Obj, World
from minibehavior_abil.spec.task import TaskSpec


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
