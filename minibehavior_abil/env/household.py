"""``HouseholdEnv``: the one generic Mini-BEHAVIOR environment, configured by a task spec and a variant."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from minibehavior_abil.env import actions, dynamics, predicates
from minibehavior_abil.env.observations import observation_space, observe
from minibehavior_abil.env.sampler import plan_init, sample_world
from minibehavior_abil.env.world import World
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import MAX_CATEGORY_ID, load_catalog
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.task import TaskSpec, load_task

if TYPE_CHECKING:
    from minibehavior_abil.env.render import HumanWindow


class HouseholdEnv(gym.Env):
    """A grid-household task from Mini-BEHAVIOR, defined by ``tasks/<task>.yaml``.

    Args:
        task: a task key (``"installing_a_printer"``) or a resolved :class:`TaskSpec`.
        variant: ``"base"`` or a variant declared in the task file (``"gen"``, ``"n3"``, ...).
        render_mode: ``None``, ``"rgb_array"`` or ``"human"``.
        max_steps: override the task's horizon.
        tile_size: pixels per cell when rendering.

    Observations are object-centric (see :mod:`minibehavior_abil.env.observations`); the 15 primitive actions are
    :class:`~minibehavior_abil.env.actions.Action`. Reward is 1 on success, else 0; ``terminated`` when the goal
    holds, ``truncated`` at ``max_steps``. ``info`` has ``success``, ``goal_fraction`` (share of the grounded
    goal's top-level conjuncts that hold), ``action_done`` and ``facts`` (privileged true atoms).
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 8}

    def __init__(
        self,
        task: str | TaskSpec,
        variant: str = BASE,
        render_mode: str | None = None,
        max_steps: int | None = None,
        tile_size: int = 32,
    ) -> None:
        self.task = task if isinstance(task, TaskSpec) else load_task(task, variant)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.tile_size = tile_size
        if max_steps is not None and max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer, got {max_steps}")
        self.max_steps = max_steps or self.task.max_steps
        self.catalog = load_catalog()
        self._plan = plan_init(self.task, self.catalog)
        self.goal = self.task.grounded_goal()
        self._goal_check = logic.compile_formula(self.goal)
        self._goal_parts = [logic.compile_formula(c) for c in logic.conjuncts(self.goal)]
        num_objects = len(self.task.instances())
        num_doors = self.task.rows * (self.task.cols - 1) + self.task.cols * (self.task.rows - 1)
        self.observation_space = observation_space(
            num_objects, self.task.width, self.task.height, MAX_CATEGORY_ID, num_doors
        )
        self.action_space = spaces.Discrete(len(actions.Action))
        self.world: World | None = None
        self.step_count = 0
        self._window: HumanWindow | None = None

    # ------------------------------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Sample a new layout from ``seed`` (or the running generator) and return ``(obs, info)``."""
        super().reset(seed=seed)
        self.world = sample_world(self.task, self.catalog, self.np_random, self._plan)
        self._dynamics = dynamics.build_index(self.world)
        self._static_facts = predicates.furniture_facts(self.world)
        dynamics.update(self.world, self._dynamics)
        self.step_count = 0
        if self.render_mode == "human":
            self.render()
        return observe(self.world), self._info(action_done=True)

    def step(self, action: int):
        """Apply one primitive action."""
        if self.world is None:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(
                f"invalid action {action!r}: expected an integer in 0..{len(actions.Action) - 1}"
            )
        done = actions.apply(self.world, int(action), self.np_random)
        dynamics.update(self.world, self._dynamics)
        self.step_count += 1
        info = self._info(done)
        terminated = info["success"]
        truncated = not terminated and self.step_count >= self.max_steps
        if self.render_mode == "human":
            self.render()
        return observe(self.world), 1.0 if terminated else 0.0, terminated, truncated, info

    def _holds(self, fact: tuple[str, ...]) -> bool:
        assert self.world is not None, "call reset() first"
        return predicates.holds(self.world, fact)

    def _info(self, action_done: bool) -> dict[str, Any]:
        assert self.world is not None, "call reset() first"
        holds = self._holds
        parts = self._goal_parts
        satisfied = sum(1 for part in parts if part(holds))
        return {
            "success": satisfied == len(parts),
            "goal_fraction": satisfied / len(parts) if parts else 1.0,
            "action_done": action_done,
            "facts": predicates.all_facts(self.world, self._static_facts),
        }

    def goal_satisfied(self) -> bool:
        """Whether the goal holds in the current state."""
        return self._goal_check(self._holds)

    # ------------------------------------------------------------------------------------------ rendering
    def render(self) -> np.ndarray | None:
        """An RGB frame (``rgb_array``) or a window update (``human``)."""
        if self.world is None or self.render_mode is None:
            return None
        from minibehavior_abil.env.render import render_frame

        frame = render_frame(self.world, tile_size=self.tile_size)
        if self.render_mode == "rgb_array":
            return frame
        from minibehavior_abil.env.render import HumanWindow

        if self._window is None:
            self._window = HumanWindow(f"{self.task.name} ({self.task.variant})")
        self._window.show(frame, caption=self.task.description)
        return None

    def close(self) -> None:
        """Close the human window, if any."""
        if self._window is not None:
            self._window.close()
            self._window = None
