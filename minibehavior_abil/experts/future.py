"""Which objects the expert may still have to face: the face targets of every ground edge reachable in the FSM.

The expert refuses a step that leaves an object it may still need unfaceable (walled in by dropped items); the
others (placed for good, distractors, furniture it only drops things next to) may be walled in.
"""

from __future__ import annotations

from collections import deque

from minibehavior_abil.spec.fsm.model import GroundFsm
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase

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
