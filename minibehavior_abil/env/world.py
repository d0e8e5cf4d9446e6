"""The simulator state: a grid of cells with three levels, furniture footprints, items and the agent.

Every cell has, per level 0..2, a furniture slot and an item slot (Mini-BEHAVIOR's cell model). A piece of
furniture fills the furniture slot of each of its ``levels`` in every cell of its footprint, so one cell holds
at most one piece of furniture; we store it once per cell. An item fills one item slot.
"""

from __future__ import annotations

from collections.abc import Iterator

from minibehavior_abil.spec.catalog import ObjectCategory

DIR_TO_VEC: tuple[tuple[int, int], ...] = ((1, 0), (0, 1), (-1, 0), (0, -1))
"""Unit step of each direction index (minigrid's): 0 = +x (east), 1 = +y (south), 2 = -x, 3 = -y; the one
table every layer above the simulator reads the ``agent`` observation's direction with."""
NUM_LEVELS = 3


class Obj:
    """One object instance. ``pos`` is the top-left cell (furniture) or the cell (item); ``None`` if carried."""

    __slots__ = ("category", "cells", "index", "level", "name", "pos", "states")

    def __init__(self, name: str, category: ObjectCategory, index: int) -> None:
        self.name = name
        self.category = category
        self.index = index
        self.pos: tuple[int, int] | None = None
        self.level = -1
        self.cells: tuple[tuple[int, int], ...] = ()
        self.states: dict[str, bool] = dict.fromkeys(category.abilities, False)

    @property
    def furniture(self) -> bool:
        """Whether this is furniture (has a footprint and levels)."""
        return self.category.furniture

    def __repr__(self) -> str:
        where = "carried" if self.pos is None else f"{self.pos}@{self.level}"
        return f"Obj({self.name}, {where})"


class World:
    """Mutable simulator state. Cheap to :meth:`copy` (the expert plans on copies)."""

    def __init__(self, width: int, height: int, room_size: int, objects: list[Obj]) -> None:
        self.width = width
        self.height = height
        self.room_size = room_size
        self.wall = [[False] * height for _ in range(width)]
        self.door = [[False] * height for _ in range(width)]
        self.door_list: list[tuple[int, int]] = []  # the doorway cells, sorted (static after generation)
        self.furn: list[list[Obj | None]] = [[None] * height for _ in range(width)]
        self.items: list[list[list[Obj | None]]] = [
            [[None] * NUM_LEVELS for _ in range(height)] for _ in range(width)
        ]
        self.objects = objects
        self.by_name = {obj.name: obj for obj in objects}
        self.agent_pos = (1, 1)
        self.agent_dir = 0
        self.carrying: Obj | None = None

    # ------------------------------------------------------------------------------------------ queries
    def front_pos(self) -> tuple[int, int]:
        """The cell the agent faces."""
        dx, dy = DIR_TO_VEC[self.agent_dir]
        return self.agent_pos[0] + dx, self.agent_pos[1] + dy

    def in_bounds(self, x: int, y: int) -> bool:
        """Whether ``(x, y)`` is on the grid."""
        return 0 <= x < self.width and 0 <= y < self.height

    def cells(self, obj: Obj) -> tuple[tuple[int, int], ...]:
        """The cells ``obj`` covers (its footprint; one cell for an item; none when carried)."""
        return obj.cells

    def furniture_at(self, x: int, y: int) -> Obj | None:
        """The furniture covering the cell, if any."""
        return self.furn[x][y]

    def item_at(self, x: int, y: int, level: int) -> Obj | None:
        """The item in the cell's item slot at ``level``, if any."""
        return self.items[x][y][level]

    def has_furniture_slot(self, x: int, y: int, level: int) -> bool:
        """Whether the furniture slot at ``level`` of the cell is filled."""
        piece = self.furn[x][y]
        return piece is not None and level in piece.category.levels

    def is_container_level(self, x: int, y: int, level: int) -> bool:
        """Whether ``level`` of the cell is inside the furniture covering it."""
        piece = self.furn[x][y]
        return piece is not None and level in piece.category.contain_levels

    def is_walkable(self, x: int, y: int) -> bool:
        """The agent may stand on the cell: no wall, no item, and no furniture unless it is walkable (bed)."""
        if self.wall[x][y]:
            return False
        cell = self.items[x][y]
        if cell[0] is not None or cell[1] is not None or cell[2] is not None:
            return False
        piece = self.furn[x][y]
        return piece is None or piece.category.walkable

    def is_empty(self, x: int, y: int) -> bool:
        """No wall, door, furniture or item in the cell."""
        cell = self.items[x][y]
        built = self.wall[x][y] or self.door[x][y] or self.furn[x][y] is not None
        return not (built or cell[0] is not None or cell[1] is not None or cell[2] is not None)

    def room_of(self, x: int, y: int) -> int:
        """Row-major index of the room containing ``(x, y)`` (interior cells)."""
        step = self.room_size - 1
        cols = (self.width - 1) // step
        return min((y - 1) // step, (self.height - 2) // step) * cols + min((x - 1) // step, cols - 1)

    def closed_container(self, obj: Obj) -> bool:
        """Whether an item sits inside a container that can be opened and is closed (unreachable, unseen)."""
        if obj.furniture or obj.pos is None:
            return False
        piece = self.furn[obj.pos[0]][obj.pos[1]]
        if piece is None or obj.level not in piece.category.contain_levels:
            return False
        return "open" in piece.states and not piece.states["open"]

    def iter_front(self) -> Iterator[Obj]:
        """Objects in the front cell in Mini-BEHAVIOR's scan order f0, o0, f1, o1, f2, o2 (each once)."""
        x, y = self.front_pos()
        piece = self.furn[x][y]
        cell = self.items[x][y]
        bottom = piece.category.bottom_level if piece is not None else 9
        for level in range(NUM_LEVELS):
            if piece is not None and level == bottom:
                yield piece
            item = cell[level]
            if item is not None:
                yield item

    # ------------------------------------------------------------------------------------------ mutation
    def put_furniture(self, obj: Obj, x: int, y: int) -> None:
        """Place furniture with its top-left at ``(x, y)`` (cells must be free; the sampler checks)."""
        w, h = obj.category.footprint
        obj.pos = (x, y)
        obj.cells = tuple((x + i, y + j) for j in range(h) for i in range(w))
        for cx, cy in obj.cells:
            self.furn[cx][cy] = obj

    def put_item(self, obj: Obj, x: int, y: int, level: int) -> None:
        """Place an item into the item slot ``level`` of cell ``(x, y)``."""
        obj.pos = (x, y)
        obj.level = level
        obj.cells = ((x, y),)
        self.items[x][y][level] = obj

    def remove_item(self, obj: Obj) -> None:
        """Take an item out of its slot, let the items above settle, and mark it carried."""
        assert obj.pos is not None
        x, y = obj.pos
        self.items[x][y][obj.level] = None
        obj.pos, obj.level, obj.cells = None, -1, ()
        self.settle(x, y)

    def supported(self, x: int, y: int, level: int) -> bool:
        """Whether an item at ``level`` would rest on something: the floor, an item, or a furniture surface.

        A container's own inside levels do not hold items up (containers fill bottom-up), but its top does.
        """
        if level == 0 or self.items[x][y][level - 1] is not None:
            return True
        piece = self.furn[x][y]
        if piece is None or (level - 1) not in piece.category.levels:
            return False
        return level not in piece.category.contain_levels

    def settle(self, x: int, y: int) -> None:
        """Let unsupported items in a cell fall to the next support (fixes the original's fall-through)."""
        cell = self.items[x][y]
        for level in (1, 2):
            obj = cell[level]
            if obj is None:
                continue
            target = level
            while target > 0 and cell[target - 1] is None and not self.supported(x, y, target):
                if self.has_furniture_slot(x, y, target - 1) and not self.is_container_level(
                    x, y, target - 1
                ):
                    break
                target -= 1
            if target != level:
                cell[level], cell[target] = None, obj
                obj.level = target

    def copy(self) -> World:
        """An independent copy (objects, grids, agent)."""
        objects = []
        for obj in self.objects:
            twin = Obj.__new__(Obj)
            twin.name, twin.category, twin.index = obj.name, obj.category, obj.index
            twin.pos, twin.level, twin.cells, twin.states = obj.pos, obj.level, obj.cells, dict(obj.states)
            objects.append(twin)
        new = World.__new__(World)
        new.width, new.height, new.room_size = self.width, self.height, self.room_size
        new.wall, new.door, new.door_list = self.wall, self.door, self.door_list  # static: shared
        new.objects = objects
        new.by_name = {o.name: o for o in objects}
        new.furn = [[None] * self.height for _ in range(self.width)]
        new.items = [[[None] * NUM_LEVELS for _ in range(self.height)] for _ in range(self.width)]
        for obj in objects:
            if obj.pos is None:
                continue
            if obj.furniture:
                for cx, cy in obj.cells:
                    new.furn[cx][cy] = obj
            else:
                new.items[obj.pos[0]][obj.pos[1]][obj.level] = obj
        new.agent_pos, new.agent_dir = self.agent_pos, self.agent_dir
        new.carrying = new.objects[self.carrying.index] if self.carrying is not None else None
        return new
