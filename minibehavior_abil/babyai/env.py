"""``BabyAIEnv``: the ABIL paper's BabyAI levels on minigrid's BabyAI machinery, in the suite's env contract.

One generic environment configured by a :class:`BabyTaskSpec` (``tasks/babyai/<key>.yaml``); the level itself
is :class:`~minibehavior_abil.babyai.level.DataLevel` (a ``RoomGridLevel``) and the observation comes from
the suite's adapter (:mod:`minibehavior_abil.babyai.adapter`). What differs from stock minigrid, and from
the paper's patched copy, is listed in ``docs/babyai.md``; in short:

* **Actions** are the suite's shared primitive indices (architecture.md section 1), so every learner's action
  head serves both suites: ``left=0``, ``right=1``, ``forward=2``, ``toggle=3``, ``pickup_0=9`` (minigrid
  ``pickup``) and ``drop_0=12`` (minigrid ``drop``) act; every other index is a no-op that costs a step
  (minigrid's ``done`` is not used: nothing in the paper's tasks needs it).
* **Doors are never entered**, open or not (the paper's copy; stock minigrid lets the agent walk into an open
  door, and a door on the outer wall would let it walk off the grid). Keys block movement (stock minigrid; the
  paper lets the agent walk over keys).
* **Success**: minigrid's instruction verifier for go-to, pick-up and open; for put, the paper's symmetric
  check (any object of the kind to move 4-adjacent to any object of the other kind, neither carried).
* **Horizon**: the paper's 30-step cap (``max_steps`` in the task file): ``truncated`` when it is reached.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from gymnasium import spaces
from minigrid.core.world_object import Door

from minibehavior_abil.babyai import adapter
from minibehavior_abil.babyai.level import DataLevel
from minibehavior_abil.babyai.task import BabyTaskSpec, load_babyai_task
from minibehavior_abil.spec.gym_ids import BASE

NUM_ACTIONS = 15
"""The suite-wide primitive action indices (``minibehavior_abil.env.actions.Action``)."""
LEFT, RIGHT, FORWARD, TOGGLE, PICKUP, DROP = 0, 1, 2, 3, 9, 12
TO_MINIGRID = {LEFT: 0, RIGHT: 1, FORWARD: 2, PICKUP: 3, DROP: 4, TOGGLE: 5}
"""Shared action index -> minigrid action; the rest are no-ops (stepped as minigrid ``done``)."""
FROM_MINIGRID = {v: k for k, v in TO_MINIGRID.items()}
MINIGRID_DONE = 6


class BabyAIEnv(gym.Env):
    """One BabyAI task of the ABIL paper, defined by ``tasks/babyai/<task>.yaml``.

    Args:
        task: a BabyAI task key (``"goto"``) or a resolved :class:`BabyTaskSpec`.
        variant: ``"base"`` or a variant of the file (``"gen"``).
        render_mode: ``None``, ``"rgb_array"`` or ``"human"`` (minigrid's renderer).

    ``info`` has ``success``, ``goal_fraction`` (1 on success, else 0), ``action_done`` (the action changed
    something or was a turn) and ``facts`` (privileged true atoms, :func:`adapter.facts`). ``env.level`` is
    the minigrid level (the bot expert plans on it).
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 8}

    def __init__(
        self, task: str | BabyTaskSpec = "goto", variant: str = BASE, render_mode: str | None = None
    ):
        self.task = task if isinstance(task, BabyTaskSpec) else load_babyai_task(task, variant)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.max_steps = self.task.max_steps
        self.level = DataLevel(self.task, render_mode=render_mode)
        self.observation_space = adapter.observation_space(self.task)
        self.action_space = spaces.Discrete(NUM_ACTIONS)
        self.step_count = 0
        self._started = False

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Lay out a new episode from ``seed`` (or the level's running generator); ``(obs, info)``."""
        super().reset(seed=seed)
        self.level.reset(seed=seed)
        self.step_count = 0
        self._started = True
        return adapter.observe(self.task, self.level), self._info(success=False, action_done=True)

    def step(self, action: int):
        """Apply one shared primitive action (see the module docstring for the mapping)."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"invalid action {action!r}: expected an integer in 0..{NUM_ACTIONS - 1}")
        level = self.level
        native = TO_MINIGRID.get(int(action), MINIGRID_DONE)
        if native == TO_MINIGRID[FORWARD] and not adapter.passable(level, *level.front_pos):
            native = MINIGRID_DONE  # a refused step forward (a wall, a door, an object) changes nothing
        before = self._snapshot()
        _, _, verified, _, _ = level.step(native)
        self.step_count += 1
        success = self._put_done() if level.layout.mission.verb == "put" else bool(verified)
        truncated = not success and self.step_count >= self.max_steps
        info = self._info(success, action_done=native in (0, 1) or self._snapshot() != before)
        return adapter.observe(self.task, level), 1.0 if success else 0.0, success, truncated, info

    def _snapshot(self) -> tuple:
        level = self.level
        doors = tuple((o.is_open, o.is_locked) for o in level.things if isinstance(o, Door))
        places = tuple(None if o.cur_pos is None else tuple(o.cur_pos) for o in level.things)
        return tuple(level.agent_pos), level.agent_dir, id(level.carrying), doors, places

    def _put_done(self) -> bool:
        """The paper's put check: a ``move`` object 4-adjacent to a ``fixed`` one, neither carried."""
        if self.level.layout.mission.verb != "put":
            return False
        return self.level.move_next_to_fixed()

    def _info(self, success: bool, action_done: bool) -> dict[str, Any]:
        return {
            "success": success,
            "goal_fraction": 1.0 if success else 0.0,
            "action_done": action_done,
            "facts": adapter.facts(self.task, self.level),
        }

    def render(self):
        """An RGB frame (``rgb_array``) or a window update (``human``), drawn by minigrid."""
        if not self._started or self.render_mode is None:
            return None
        return self.level.render()

    def close(self) -> None:
        """Close minigrid's window, if any."""
        self.level.close()
