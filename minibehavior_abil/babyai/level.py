"""The one generic BabyAI level: a single-room ``RoomGridLevel`` laid out from a :class:`BabyTaskSpec`.

No class per task: the spec says which objects, doors and door/key pairs to place, where the agent starts,
what it carries and which instruction (``GoToInstr``, ``PickupInstr``, ``OpenInstr``, ``PutNextInstr``) to
give. All randomness is minigrid's ``np_random`` (seeded by ``reset(seed=...)``), so a seed fixes the layout.
Layouts are resampled (from the same generator, so still deterministic) until the mission's object is
reachable and, for ``not_adjacent`` tasks, no object to move starts next to an object to reach.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator

from minigrid.core.world_object import Ball, Box, Door, Key, WorldObj
from minigrid.envs.babyai.core.roomgrid_level import RoomGridLevel
from minigrid.envs.babyai.core.verifier import GoToInstr, ObjDesc, OpenInstr, PickupInstr, PutNextInstr
from minigrid.minigrid_env import MiniGridEnv

from minibehavior_abil.babyai.task import BabyTaskSpec
from minibehavior_abil.babyai.vocabulary import COLORS, KINDS
from minibehavior_abil.env.world import DIR_TO_VEC

OBJECT_CLASSES = {"key": Key, "ball": Ball, "box": Box}
MAX_LAYOUT_TRIES = 1000


class LayoutError(RuntimeError):
    """No valid layout was found within ``MAX_LAYOUT_TRIES`` draws (a task file asks for too much)."""


class DataLevel(RoomGridLevel):
    """A 1x1-room BabyAI level configured by ``spec``.

    A mixture spec (``parts``) draws one part per episode from the seed; ``layout`` is the part in use.
    After ``reset``, ``things`` lists the world objects in observation-row order: interior objects (in the
    order of the spec's groups), the keys of the door/key pairs, then the doors; ``target`` is the object the
    mission was drawn for (one of ``things``).
    """

    def __init__(self, spec: BabyTaskSpec, render_mode: str | None = None) -> None:
        self.task_spec = spec
        self.layout = spec  # the spec laying out the current episode (one of a mixture's parts)
        self.things: list[WorldObj] = []
        self.target: WorldObj | None = None
        self._held: WorldObj | None = None
        super().__init__(
            room_size=spec.room_size,
            num_rows=1,
            num_cols=1,
            max_steps=spec.max_steps,
            render_mode=render_mode,
        )

    def _gen_grid(self, width: int, height: int) -> None:
        for _ in range(MAX_LAYOUT_TRIES):
            parts = self.task_spec.parts
            self.layout = parts[self._rand_int(0, len(parts))] if parts else self.task_spec
            super(RoomGridLevel, self)._gen_grid(width, height)  # RoomGrid: walls, agent at the centre
            self._held = None
            if self._populate():
                break
        else:
            raise LayoutError(
                f"{self.task_spec.key}/{self.task_spec.variant}: no valid layout in {MAX_LAYOUT_TRIES} draws"
            )
        self.surface = self.instrs.surface(self)
        self.mission = self.surface

    def reset(self, **kwargs):
        """minigrid's reset; then hand the agent what the spec says it starts with (minigrid clears it)."""
        result = super().reset(**kwargs)
        self.carrying = self._held
        return result

    def gen_mission(self) -> None:
        """Unused: :meth:`_gen_grid` places everything (kept for the ``RoomGridLevel`` interface)."""
        self._populate()

    # -------------------------------------------------------------------------------------- layout
    def _populate(self) -> bool:
        """Place the agent, doors, pairs and objects and set ``instrs``; False if the layout is invalid."""
        spec = self.layout
        self._place_agent()
        pair_colors, pair_doors = self._place_pair_doors()
        doors = [
            self._place_on_wall(Door(self._color(), is_locked=spec.doors.locked))
            for _ in range(spec.doors.count)
        ]
        objects = [self._place_inside(obj) for obj in self._draw_objects()]
        pair_keys = self._pair_keys(pair_colors)
        self.things = [*objects, *pair_keys, *doors, *pair_doors]
        self.instrs, self.target = self._mission(objects, pair_doors, doors)
        if spec.not_adjacent and self.move_next_to_fixed():
            return False
        if self.target is None or self.target.type == "door":
            return True
        return self.target.cur_pos is not None and self._reachable(self.target.cur_pos)

    def _color(self) -> str:
        return COLORS[self._rand_int(0, len(COLORS))]

    def _place_agent(self) -> None:
        agent = self.layout.agent
        if agent.random:
            MiniGridEnv.place_agent(self, top=(1, 1), size=(self.width - 2, self.height - 2), rand_dir=True)
        else:
            self.agent_pos, self.agent_dir = (agent.pos[0], agent.pos[1]), agent.dir

    def _draw_objects(self) -> Iterator[WorldObj]:
        spec = self.layout
        pool = list(KINDS)
        for group in spec.objects:
            for _ in range(group.count):
                kind: str
                if group.kind != "any":
                    kind = group.kind
                elif spec.distinct_kinds:
                    kind = pool.pop(self._rand_int(0, len(pool)))
                else:
                    kind = KINDS[self._rand_int(0, len(KINDS))]
                color = self._color() if group.color == "any" else group.color
                yield OBJECT_CLASSES[kind](color)

    def _place_inside(self, obj: WorldObj) -> WorldObj:
        """Put ``obj`` on a random free interior cell, never an excluded cell nor the cell inside a door.

        Keeping the cells in front of the doors free keeps every door reachable: in stock minigrid keys block
        movement, so a key there would make its door impossible to face (the paper's keys can be walked over).
        """
        excluded = {(cell[0], cell[1]) for cell in self.layout.exclude}
        excluded |= {
            self._inside_of(o.cur_pos)
            for o in self.grid.grid
            if o is not None and o.type == "door" and o.cur_pos is not None
        }

        def reject(env: RoomGridLevel, pos: tuple[int, int]) -> bool:
            return tuple(pos) in excluded

        self.place_obj(obj, top=(1, 1), size=(self.width - 2, self.height - 2), reject_fn=reject)
        return obj

    def _inside_of(self, wall_cell: tuple[int, int]) -> tuple[int, int]:
        """The interior cell next to an outer-wall cell."""
        x, y = wall_cell
        last = self.room_size - 1
        return (min(max(x, 1), last - 1), min(max(y, 1), last - 1))

    def _place_on_wall(self, door: Door) -> Door:
        """Put ``door`` on a random outer-wall cell that is not a corner and holds no door yet."""
        while True:
            side, offset = self._rand_int(0, 4), self._rand_int(1, self.room_size - 1)
            last = self.room_size - 1
            x, y = [(last, offset), (offset, last), (0, offset), (offset, 0)][side]
            cell = self.grid.get(x, y)
            if cell is not None and cell.type == "wall":
                self.put_obj(door, x, y)
                return door

    def _place_pair_doors(self) -> tuple[list[str], list[Door]]:
        """The locked doors of the door/key pairs (distinct colours) and the goal pair's index."""
        pairs = self.layout.pairs
        if pairs is None:
            return [], []
        colors = list(COLORS)
        chosen = [colors.pop(self._rand_int(0, len(colors))) for _ in range(pairs.count)]
        doors = [self._place_on_wall(Door(c, is_locked=True)) for c in chosen]
        self._goal_pair = self._rand_int(0, pairs.count)
        return chosen, doors

    def _pair_keys(self, colors: list[str]) -> list[WorldObj]:
        """One key per pair colour placed inside, or (``held_goal``) only the goal's key, in the agent's hand."""
        pairs = self.layout.pairs
        if not colors or pairs is None:
            return []
        if pairs.keys == "held_goal":
            key = Key(colors[self._goal_pair])
            key.cur_pos = (-1, -1)
            self._held = key
            return [key]
        return [self._place_inside(Key(c)) for c in colors]

    def _mission(
        self, objects: list[WorldObj], pair_doors: list[Door], doors: list[Door]
    ) -> tuple[GoToInstr | PickupInstr | OpenInstr | PutNextInstr, WorldObj | None]:
        mission = self.layout.mission
        if mission.verb == "put":
            instr = PutNextInstr(ObjDesc(mission.move), ObjDesc(mission.fixed))
            return instr, None
        target: WorldObj
        if mission.verb == "open":
            target = pair_doors[self._goal_pair] if pair_doors else doors[self._rand_int(0, len(doors))]
        else:
            target = objects[self._rand_int(0, len(objects))]
        desc = ObjDesc(target.type, target.color if "color" in mission.describe else None)
        instr = {"goto": GoToInstr, "pickup": PickupInstr, "open": OpenInstr}[mission.verb](desc)
        return instr, target

    def move_next_to_fixed(self) -> bool:
        """Whether an object of the mission's ``move`` kind is 4-adjacent to one of its ``fixed`` kind."""
        mission = self.layout.mission
        placed = [
            (o.type, o.cur_pos) for o in self.things if o is not self.carrying and o.cur_pos is not None
        ]
        moving = [pos for kind, pos in placed if kind == mission.move]
        fixed = [pos for kind, pos in placed if kind == mission.fixed]
        return any(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1 for a in moving for b in fixed)

    def _reachable(self, goal: tuple[int, int]) -> bool:
        """Whether the agent can walk to a cell 4-adjacent to ``goal`` (empty cells only: keys block)."""
        start = tuple(self.agent_pos)
        seen, queue = {start}, deque([start])
        while queue:
            x, y = queue.popleft()
            if abs(x - goal[0]) + abs(y - goal[1]) == 1:
                return True
            for dx, dy in DIR_TO_VEC:
                nxt = (x + dx, y + dy)
                if nxt not in seen and self.grid.get(*nxt) is None:
                    seen.add(nxt)
                    queue.append(nxt)
        return False
