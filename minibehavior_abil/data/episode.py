"""The :class:`Episode` record (one rollout) and helpers to stack episodes into padded batches.

An episode of ``T`` steps holds ``T + 1`` observations (the reset observation and one per step), ``T``
actions, rewards and flags, and ``T + 1`` goal fractions (from ``info`` at reset and after each step).

``privileged`` holds what the simulator knows but a learner must not read: the true atoms per state
(``privileged["facts"][t]``: sorted ``"(pred a b)"`` strings) and whatever the demonstrator adds (FSM node,
symbolic state, operator name and arguments). Every entry has one value per state (``T + 1``); entry ``t``
describes the state in which action ``t`` was chosen, entry ``T`` the final state. Numeric or boolean labels
are stored as 1-D arrays, anything else as a list of JSON-like values (``str``, ``int``, ``float``, ``bool``,
``None`` and lists of those; tuples become lists).

>>> fact_to_str(("ontop", "printer_0", "table_0"))
'(ontop printer_0 table_0)'
>>> str_to_fact("(handsfree)")
('handsfree',)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

OBSERVATION_KEYS: tuple[str, ...] = ("objects", "mask", "agent", "carrying", "surroundings", "doors")
"""Keys every episode's observations carry (architecture.md section 3.2); more keys are allowed."""

Labels = dict[str, "np.ndarray | list"]


def fact_to_str(fact: Sequence[str]) -> str:
    """``("ontop", "a", "b")`` -> ``"(ontop a b)"``."""
    return "(" + " ".join(fact) + ")"


def str_to_fact(text: str) -> tuple[str, ...]:
    """``"(ontop a b)"`` -> ``("ontop", "a", "b")`` (inverse of :func:`fact_to_str`)."""
    return tuple(text.strip().removeprefix("(").removesuffix(")").split())


def facts_to_strs(facts: Iterable[Sequence[str]]) -> list[str]:
    """A set of facts as the sorted list of their strings (the stored form of ``privileged["facts"]``)."""
    return sorted(fact_to_str(f) for f in facts)


def _plain(value: Any) -> Any:
    """numpy scalars -> Python scalars, tuples/lists/arrays -> lists (recursively)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    return value


def normalize_labels(values: Sequence[Any] | np.ndarray) -> np.ndarray | list:
    """One label per state -> a bool / int64 / float64 array when every value is such a scalar, else a list."""
    if isinstance(values, np.ndarray):
        return values
    plain = [_plain(v) for v in values]
    if plain and all(isinstance(v, bool) for v in plain):
        return np.array(plain, dtype=bool)
    if plain and all(isinstance(v, int) and not isinstance(v, bool) for v in plain):
        return np.array(plain, dtype=np.int64)
    if plain and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in plain):
        return np.array(plain, dtype=np.float64)
    return plain


def _same_array(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and bool(np.array_equal(a, b))


def _same_label(a: np.ndarray | list, b: np.ndarray | list) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and _same_array(a, b)
    return a == b


def _describe(value: np.ndarray | list) -> str:
    if isinstance(value, np.ndarray):
        return f"{value.shape} {value.dtype}"
    return f"list[{len(value)}]"


@dataclass(frozen=True, eq=False)
class Episode:
    """One recorded rollout of a (task, variant) from ``reset(seed=seed)``.

    Attributes:
        task: task key (``"installing_a_printer"``).
        variant: variant key (``"base"``, ``"gen"``, ``"n3"``, ...).
        seed: the seed passed to ``reset``.
        observations: ``objects (T+1, N, F) int16``, ``mask (T+1, N) int8``, ``agent (T+1, 3) int16``,
            ``carrying (T+1, 1) int16`` (row ``t`` is the observation before action ``t``).
        actions: ``(T,) int64``.
        rewards: ``(T,) float32``.
        terminations: ``(T,) bool``.
        truncations: ``(T,) bool``.
        success: whether the goal held at the end.
        goal_fraction: ``(T+1,) float32``, share of goal conjuncts holding in each state.
        privileged: labels learners must not read (see the module docstring); one entry per state.
    """

    task: str
    variant: str
    seed: int
    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    terminations: np.ndarray
    truncations: np.ndarray
    success: bool
    goal_fraction: np.ndarray
    privileged: Labels = field(default_factory=dict)

    def __post_init__(self) -> None:
        put = object.__setattr__
        put(self, "seed", int(self.seed))
        put(self, "success", bool(self.success))
        put(self, "observations", {k: np.asarray(v) for k, v in self.observations.items()})
        for name, dtype in (
            ("actions", np.int64),
            ("rewards", np.float32),
            ("terminations", bool),
            ("truncations", bool),
            ("goal_fraction", np.float32),
        ):
            put(self, name, np.asarray(getattr(self, name), dtype=dtype))
        put(self, "privileged", {k: normalize_labels(v) for k, v in self.privileged.items()})
        self._check()

    def _check(self) -> None:
        steps = len(self.actions)
        missing = [k for k in OBSERVATION_KEYS if k not in self.observations]
        if missing:
            raise ValueError(f"episode observations lack {missing}")
        for name in ("actions", "rewards", "terminations", "truncations"):
            if getattr(self, name).shape != (steps,):
                raise ValueError(f"{name} has shape {getattr(self, name).shape}, expected ({steps},)")
        rows = {f"observations[{k!r}]": len(v) for k, v in self.observations.items()}
        rows["goal_fraction"] = len(self.goal_fraction)
        rows.update({f"privileged[{k!r}]": len(v) for k, v in self.privileged.items()})
        wrong = {name: n for name, n in rows.items() if n != steps + 1}
        if wrong:
            raise ValueError(f"expected {steps + 1} rows (T + 1) for a {steps}-step episode, got {wrong}")

    def __len__(self) -> int:
        """The number of steps ``T``."""
        return len(self.actions)

    def __eq__(self, other: object) -> bool:
        """Exact equality of every field (array dtypes included)."""
        if not isinstance(other, Episode):
            return NotImplemented
        heads = (self.task, self.variant, self.seed, self.success)
        if heads != (other.task, other.variant, other.seed, other.success):
            return False
        if (
            self.observations.keys() != other.observations.keys()
            or self.privileged.keys() != other.privileged.keys()
        ):
            return False
        arrays = ("actions", "rewards", "terminations", "truncations", "goal_fraction")
        return (
            all(_same_array(getattr(self, n), getattr(other, n)) for n in arrays)
            and all(_same_array(v, other.observations[k]) for k, v in self.observations.items())
            and all(_same_label(v, other.privileged[k]) for k, v in self.privileged.items())
        )

    __hash__ = None  # type: ignore[assignment]  # mutable arrays inside: not hashable

    def __repr__(self) -> str:
        obs = ", ".join(f"{k}: {_describe(v)}" for k, v in self.observations.items())
        labels = ", ".join(f"{k}: {_describe(v)}" for k, v in self.privileged.items())
        return (
            f"Episode(task={self.task!r}, variant={self.variant!r}, seed={self.seed}, T={len(self)}, "
            f"success={self.success}, observations={{{obs}}}, actions={_describe(self.actions)}, "
            f"rewards={_describe(self.rewards)}, privileged={{{labels}}})"
        )


@dataclass(frozen=True)
class EpisodeBatch:
    """Episodes stacked along a leading batch axis, padded to the longest episode (``L`` steps).

    Observations are ``(B, L+1, ...)``; their other axes (the object rows ``N``) are padded to the largest
    episode, with zeros. Padded steps have ``step_mask`` False, action ``pad_action`` and reward 0.
    """

    tasks: tuple[str, ...]
    variants: tuple[str, ...]
    seeds: np.ndarray
    lengths: np.ndarray
    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    terminations: np.ndarray
    truncations: np.ndarray
    step_mask: np.ndarray
    success: np.ndarray
    goal_fraction: np.ndarray

    def __len__(self) -> int:
        """The number of episodes ``B``."""
        return len(self.tasks)


def _pad_stack(arrays: Sequence[np.ndarray], fill: float = 0) -> np.ndarray:
    """Stack arrays of equal rank, padding every axis to the largest size with ``fill``."""
    shape = tuple(max(a.shape[d] for a in arrays) for d in range(arrays[0].ndim))
    out = np.full((len(arrays), *shape), fill, dtype=arrays[0].dtype)
    for i, a in enumerate(arrays):
        corner: tuple[int | slice, ...] = (i, *(slice(0, n) for n in a.shape))
        out[corner] = a
    return out


def stack_episodes(episodes: Sequence[Episode], pad_action: int = -1) -> EpisodeBatch:
    """Stack ``episodes`` (at least one) into an :class:`EpisodeBatch`."""
    if not episodes:
        raise ValueError("stack_episodes needs at least one episode")
    keys = episodes[0].observations.keys()
    if any(ep.observations.keys() != keys for ep in episodes):
        raise ValueError("episodes have different observation keys")
    lengths = np.array([len(ep) for ep in episodes], dtype=np.int64)
    step_mask = np.arange(int(lengths.max()))[None, :] < lengths[:, None]
    return EpisodeBatch(
        tasks=tuple(ep.task for ep in episodes),
        variants=tuple(ep.variant for ep in episodes),
        seeds=np.array([ep.seed for ep in episodes], dtype=np.int64),
        lengths=lengths,
        observations={k: _pad_stack([ep.observations[k] for ep in episodes]) for k in keys},
        actions=_pad_stack([ep.actions for ep in episodes], fill=pad_action),
        rewards=_pad_stack([ep.rewards for ep in episodes]),
        terminations=_pad_stack([ep.terminations for ep in episodes], fill=False),
        truncations=_pad_stack([ep.truncations for ep in episodes], fill=False),
        step_mask=step_mask,
        success=np.array([ep.success for ep in episodes], dtype=bool),
        goal_fraction=_pad_stack([ep.goal_fraction for ep in episodes]),
    )


def concat_steps(episodes: Sequence[Episode]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """All (observation, action) pairs of ``episodes`` as flat arrays (final observations dropped).

    Returns ``(observations, actions)`` with ``sum(T)`` rows; object rows are padded as in
    :func:`stack_episodes`.
    """
    if not episodes:
        raise ValueError("concat_steps needs at least one episode")
    keys = episodes[0].observations.keys()
    observations: dict[str, np.ndarray] = {}
    for key in keys:
        parts = [ep.observations[key][: len(ep)] for ep in episodes]
        width = tuple(max(p.shape[d] for p in parts) for d in range(1, parts[0].ndim))
        padded = [
            np.pad(p, [(0, 0)] + [(0, w - n) for w, n in zip(width, p.shape[1:], strict=True)]) for p in parts
        ]
        observations[key] = np.concatenate(padded, axis=0)
    actions = np.concatenate([ep.actions for ep in episodes])
    return observations, actions


def labels_from_steps(steps: Sequence[Mapping[str, Any]]) -> Labels:
    """Per-state label dicts (as returned by a ``label_fn``) -> one normalised column per key."""
    if not steps:
        return {}
    keys = list(steps[0])
    for t, step in enumerate(steps):
        if list(step) != keys:
            raise ValueError(f"label keys change at state {t}: {sorted(step)} vs {sorted(keys)}")
    return {k: normalize_labels([step[k] for step in steps]) for k in keys}
