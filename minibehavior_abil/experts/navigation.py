"""Shortest paths over poses ``(x, y, direction)`` with the moves left, right and forward (unit costs).

``forward`` enters a cell only if :meth:`World.is_walkable` (no wall, no item at any level, no furniture unless
walkable). The search is breadth-first over flat arrays: a pose is ``(y * width + x) * 4 + direction``. It
yields the poses that *face* a target cell in order of distance, so the first hit is a nearest one; the caller
may discard target cells while iterating (e.g. a cell where the effect would not do what the plan needs).

>>> from minibehavior_abil.env.world import World
>>> world = World(5, 5, 5, [])
>>> for i in range(5):
...     world.wall[i][0] = world.wall[i][4] = world.wall[0][i] = world.wall[4][i] = True
>>> world.agent_pos, world.agent_dir = (1, 1), 0
>>> nav = Navigator(world)
>>> pose = next(nav.hits(nav.pose(world.agent_pos, world.agent_dir), {nav.cell(3, 3)}))
>>> nav.unpose(pose), nav.path(pose)
(((3, 2), 1), [2, 2, 1, 2])
"""

from __future__ import annotations

from collections.abc import Iterator

from minibehavior_abil.env.world import DIR_TO_VEC, World

LEFT, RIGHT, FORWARD = 0, 1, 2


class Navigator:
    """Walkability of one world snapshot and breadth-first search from one start pose."""

    def __init__(self, world: World) -> None:
        self.width = world.width
        self.height = world.height
        walk = bytearray(world.width * world.height)
        for x in range(world.width):
            for y in range(world.height):
                if world.is_walkable(x, y):
                    walk[y * world.width + x] = 1
        self.walk = walk
        self.offsets = (1, world.width, -1, -world.width)  # directions 0 +x, 1 +y, 2 -x, 3 -y
        self._parent: list[int] = []
        self._move = bytearray()

    def with_cell(self, x: int, y: int, walkable: bool) -> Navigator:
        """A copy in which cell ``(x, y)`` has the given walkability (an effect changed that cell only)."""
        twin = Navigator.__new__(Navigator)
        twin.width, twin.height, twin.offsets = self.width, self.height, self.offsets
        twin.walk = bytearray(self.walk)
        twin.walk[y * self.width + x] = 1 if walkable else 0
        twin._parent, twin._move = [], bytearray()
        return twin

    def cell(self, x: int, y: int) -> int:
        """Flat index of a cell."""
        return y * self.width + x

    def pose(self, pos: tuple[int, int], direction: int) -> int:
        """Flat index of a pose."""
        return (pos[1] * self.width + pos[0]) * 4 + direction

    def unpose(self, pose: int) -> tuple[tuple[int, int], int]:
        """``((x, y), direction)`` of a flat pose."""
        cell = pose >> 2
        return (cell % self.width, cell // self.width), pose & 3

    def front(self, pose: int) -> int:
        """The cell a pose faces."""
        return (pose >> 2) + self.offsets[pose & 3]

    def hits(self, start: int, targets: set[int]) -> Iterator[int]:
        """Poses facing a cell of ``targets`` (read live), nearest first; then :meth:`path` gives the moves."""
        size = self.width * self.height * 4
        parent = [-2] * size
        move = bytearray(size)
        self._parent, self._move = parent, move
        walk, offsets, limit = self.walk, self.offsets, self.width * self.height
        parent[start] = -1
        queue = [start]
        for pose in queue:  # the list grows while we iterate: a FIFO queue without popping
            cell, d = pose >> 2, pose & 3
            ahead = cell + offsets[d]
            if ahead in targets:
                yield pose
            base = cell << 2
            for nxt, how in ((base | ((d + 3) & 3), LEFT), (base | ((d + 1) & 3), RIGHT)):
                if parent[nxt] == -2:
                    parent[nxt], move[nxt] = pose, how
                    queue.append(nxt)
            if 0 <= ahead < limit and walk[ahead]:
                nxt = (ahead << 2) | d
                if parent[nxt] == -2:
                    parent[nxt], move[nxt] = pose, FORWARD
                    queue.append(nxt)

    def path(self, pose: int) -> list[int]:
        """The moves (action indices) from the start of the last :meth:`hits` search to ``pose``."""
        moves = []
        while self._parent[pose] >= 0:
            moves.append(self._move[pose])
            pose = self._parent[pose]
        moves.reverse()
        return moves


def pose_after(pose: tuple[tuple[int, int], int], action: int) -> tuple[tuple[int, int], int]:
    """The pose after a planned action (moves were planned on walkable cells; effects do not move)."""
    (x, y), d = pose
    if action == LEFT:
        return (x, y), (d + 3) % 4
    if action == RIGHT:
        return (x, y), (d + 1) % 4
    if action == FORWARD:
        dx, dy = DIR_TO_VEC[d]
        return (x + dx, y + dy), d
    return pose
