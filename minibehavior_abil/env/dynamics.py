"""Ability-state dynamics applied after every step, driven by catalog roles (no category names in code).

* a ``cleaner`` sharing a cell with a dusty object removes the dust (sticky);
* a soaked ``scrubber`` sharing a cell with a stained object removes the stain (sticky);
* a switched-on ``water_source`` soaks every soakable object sharing its cell (sticky);
* an object inside a ``cold_source`` is frozen (and thaws when taken out).

Soaking is applied first, so a tool dropped into a running sink cleans what lies on it in the same step.
Unlike the original, an object never cleans itself (a scrub brush can be dusty).
"""

from __future__ import annotations

from dataclasses import dataclass

from minibehavior_abil.env.predicates import inside
from minibehavior_abil.env.world import Obj, World


@dataclass(frozen=True)
class DynamicsIndex:
    """Which objects take part in which rule, computed once per episode."""

    water_sources: tuple[Obj, ...]
    soakable: tuple[Obj, ...]
    cleaners: tuple[Obj, ...]
    dustable: tuple[Obj, ...]
    scrubbers: tuple[Obj, ...]
    stainable: tuple[Obj, ...]
    cold_sources: tuple[Obj, ...]
    freezable: tuple[Obj, ...]

    @property
    def idle(self) -> bool:
        """No rule can ever fire in this episode."""
        return not (
            (self.water_sources and self.soakable)
            or (self.cleaners and self.dustable)
            or (self.scrubbers and self.stainable)
            or (self.cold_sources and self.freezable)
        )


def build_index(world: World) -> DynamicsIndex:
    """Index the world's objects by role and ability."""

    def with_role(role: str) -> tuple[Obj, ...]:
        return tuple(o for o in world.objects if role in o.category.roles)

    def with_state(state: str) -> tuple[Obj, ...]:
        return tuple(o for o in world.objects if state in o.states)

    return DynamicsIndex(
        water_sources=with_role("water_source"),
        soakable=with_state("soaked"),
        cleaners=with_role("cleaner"),
        dustable=with_state("dusty"),
        scrubbers=with_role("scrubber"),
        stainable=with_state("stained"),
        cold_sources=with_role("cold_source"),
        freezable=with_state("frozen"),
    )


def _shares_cell(a: Obj, b: Obj) -> bool:
    if a is b or a.pos is None or b.pos is None:
        return False
    if len(a.cells) == 1 and len(b.cells) == 1:
        return a.pos == b.pos
    return not set(a.cells).isdisjoint(b.cells)


def update(world: World, index: DynamicsIndex) -> None:
    """Apply every rule once."""
    if index.idle:
        return
    for source in index.water_sources:
        if source.states.get("toggled_on"):
            for obj in index.soakable:
                if not obj.states["soaked"] and _shares_cell(obj, source):
                    obj.states["soaked"] = True
    for obj in index.dustable:
        if obj.states["dusty"] and any(_shares_cell(obj, tool) for tool in index.cleaners):
            obj.states["dusty"] = False
    for obj in index.stainable:
        if obj.states["stained"] and any(
            tool.states.get("soaked") and _shares_cell(obj, tool) for tool in index.scrubbers
        ):
            obj.states["stained"] = False
    for obj in index.freezable:
        obj.states["frozen"] = any(inside(world, obj, cold) for cold in index.cold_sources)
