"""The layout sampler: make a task's initial atoms true on a fresh grid, deterministically from the seed.

It yields only layouts in which every object can be faced from a cell the agent can walk to, with doorways
and their neighbours kept free. An invalid draw is resampled from the same generator (never dropped).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from minibehavior_abil.env.init_plan import InitPlan, SamplingError, goal_demands, plan_init
from minibehavior_abil.env.placement import Placer, build_walls, item_order
from minibehavior_abil.env.predicates import holds
from minibehavior_abil.env.reachability import solvable
from minibehavior_abil.env.world import Obj, World
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.task import TaskSpec

__all__ = [
    "MAX_ATTEMPTS",
    "InitPlan",
    "SamplingError",
    "goal_demands",
    "plan_init",
    "sample_world",
]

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
