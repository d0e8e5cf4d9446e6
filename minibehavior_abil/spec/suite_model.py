"""A parsed suite: its domain, splits, presets and seed scheme, as frozen dataclasses.

A suite names its domain by key (``domain: babyai``; Mini-BEHAVIOR's by default): the code that interprets its
tasks (task module, env builder, expert, observation adapter) is that domain's entry in
:mod:`minibehavior_abil.domains`, never an import path in the file. A split is a named selection over the registry: for each task, the variant to train on and the variants to
evaluate on. A preset fixes the budget (demonstrations, evaluation episodes, seeds, learner overrides).
:func:`minibehavior_abil.spec.suite.load_suite` builds a :class:`Suite` from its file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN, load_symbols
from minibehavior_abil.spec.split_plan import SplitPlan


@dataclass(frozen=True)
class SplitTask:
    """One task of a split: train on ``train_variant``, evaluate on each of ``eval_variants``."""

    split: str
    task: str
    train_variant: str
    eval_variants: tuple[str, ...]
    demos: tuple[int, ...] | None = None
    """Demonstration counts this split trains with, one run each (the data-efficiency split); None: the
    preset's count."""


@dataclass(frozen=True)
class Preset:
    """A budget: demonstrations per training run, evaluation episodes, learner seeds, overrides."""

    name: str
    description: str
    demos: int
    eval_episodes: int
    seeds: tuple[int, ...]
    tasks: tuple[str, ...] | None
    methods: tuple[str, ...] | None
    splits: tuple[str, ...] | None
    learners: dict[str, dict[str, Any]]
    minutes: float | None = None
    """Measured (or extrapolated) wall time of the whole preset with 2 workers, for the run's estimate."""


@dataclass(frozen=True)
class Suite:
    """A benchmark: its tasks, splits, methods, seed scheme and presets."""

    name: str
    version: int
    description: str
    path: str
    tasks: tuple[str, ...]
    splits: dict[str, tuple[SplitTask, ...]]
    methods: tuple[str, ...]
    diagnostics: tuple[str, ...]
    demo_seed: int
    seed_stride: int
    eval_seed: int
    presets: dict[str, Preset]
    protocol: str | None = None
    """The preset whose rows are ``<suite>.csv`` (the published protocol); others write ``<suite>-<preset>.csv``."""
    split_rules: dict[str, tuple[str | None, tuple[str, ...] | None]] = field(default_factory=dict)
    """Split -> (train variant, eval variants) when the split gives them for every task alike (else None)."""
    domain: str = DEFAULT_DOMAIN
    """The registered domain of the suite's tasks (:mod:`minibehavior_abil.domains`; Mini-BEHAVIOR's by default)."""
    plans: dict[str, SplitPlan] = field(default_factory=dict)
    """Split -> how it is run (its methods, perturbations, on request)."""

    def plan(self, split: str) -> SplitPlan:
        """How ``split`` is run (the defaults for a split without options)."""
        return self.plans.get(split, SplitPlan())

    def default_splits(self) -> tuple[str, ...]:
        """The splits a run executes when none are named: all but the ``on_request`` ones."""
        return tuple(name for name in self.splits if not self.plan(name).on_request)

    def leaderboard_stem(self, preset: str) -> str:
        """The leaderboard file name (without ``.csv``) of a preset's rows: one file per preset, never mixed."""
        return self.name if preset == self.protocol else f"{self.name}-{preset}"

    def split_task(self, split: str, task: str) -> SplitTask | None:
        """How ``task`` (possibly outside the suite) is trained and evaluated in ``split``, or ``None``.

        A task of the split gets its own entry; another task gets the split's common rule when the split has
        one and the task declares those variants (``gen`` needs a ``gen`` variant).
        """
        own = next((entry for entry in self.splits.get(split, ()) if entry.task == task), None)
        train, evals = self.split_rules.get(split, (None, None))
        if own is not None or train is None or not evals:
            return own
        known = load_symbols(self.domain).variant_names(task)
        if train not in known or any(v not in known for v in evals):
            return None
        return SplitTask(split, task, train, evals)

    def demo_seeds(self, learner_seed: int, count: int) -> range:
        """Environment seeds of the demonstrations of one training run."""
        start = self.demo_seed + learner_seed * self.seed_stride
        return range(start, start + count)

    def eval_seeds(self, count: int) -> range:
        """Environment seeds of the evaluation episodes (the same for every method and seed)."""
        return range(self.eval_seed, self.eval_seed + count)

    def preset(self, name: str) -> Preset:
        """The named preset; unknown names raise a :class:`SpecError` listing the valid ones."""
        if name not in self.presets:
            raise SpecError(self.path, f"unknown preset {name!r}", key="presets", choices=self.presets)
        return self.presets[name]
