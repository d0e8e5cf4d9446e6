"""Suites (``tasks/suites/<name>.yaml``): tasks, splits, methods, seeds and presets as data.

A split is a named selection over the registry: for each task, the variant to train on and the variants to
evaluate on. A preset fixes the budget (demonstrations, evaluation episodes, seeds, learner overrides).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.split_plan import PerturbationsModel, SplitPlan, split_plan
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.yamlio import LineMap, load_yaml


class _SplitModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    description: str = ""
    tasks: list[str] | None = None
    train: str | dict[str, str]
    eval: list[str] | dict[str, list[str]]
    methods: list[str] | None = None
    perturbations: PerturbationsModel | None = None
    on_request: bool = False
    demos: list[int] | None = Field(default=None, min_length=1)


class _SeedsModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    demos: int = Field(ge=0)
    stride: int = Field(ge=1)
    eval: int = Field(ge=0)


class _PresetModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    description: str = ""
    demos: int = Field(ge=1)
    eval_episodes: int = Field(ge=1)
    seeds: list[int] = Field(min_length=1)
    tasks: list[str] | None = None
    methods: list[str] | None = None
    splits: list[str] | None = None
    learners: dict[str, dict[str, Any]] = Field(default_factory=dict)
    minutes: float | None = Field(default=None, gt=0)


class _EnvironmentModel(BaseModel):
    """What a suite brings (design D12): where its tasks live and which code interprets them."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    tasks: str = Field(default="minibehavior_abil.spec.task", pattern=r"^[\w.]+$")
    builder: str = Field(default="minibehavior_abil.env.household:HouseholdEnv", pattern=r"^[\w.]+:\w+$")
    expert: str = Field(
        default="minibehavior_abil.data.expert_episodes:expert_episode", pattern=r"^[\w.]+:\w+$"
    )
    adapter: str = Field(default="minibehavior_abil.env.observations", pattern=r"^[\w.]+$")


@dataclass(frozen=True)
class Environment:
    """A suite's environment plumbing, as import paths (resolved by the runner, never by the spec layer).

    ``tasks``: the spec module of its task files (``task_keys()``, ``variant_names(key)``,
    ``load_task(key, variant)``); ``builder``: the gymnasium env class (``builder(spec)``); ``expert``:
    ``expert(spec, seed) -> Episode``; ``adapter``: the module that writes the learners' object rows.
    """

    tasks: str = "minibehavior_abil.spec.task"
    builder: str = "minibehavior_abil.env.household:HouseholdEnv"
    expert: str = "minibehavior_abil.data.expert_episodes:expert_episode"
    adapter: str = "minibehavior_abil.env.observations"

    def task_module(self) -> Any:
        """The spec module that loads this suite's task files (spec layer: safe to import here)."""
        import importlib

        return importlib.import_module(self.tasks)


class _SuiteModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    suite: str
    environment: _EnvironmentModel = Field(default_factory=_EnvironmentModel)
    version: int = Field(ge=0)
    description: str = ""
    tasks: list[str] = Field(min_length=1)
    splits: dict[str, _SplitModel] = Field(min_length=1)
    methods: list[str] = Field(min_length=1)
    diagnostics: list[str] = Field(default_factory=list)
    seeds: _SeedsModel
    presets: dict[str, _PresetModel] = Field(min_length=1)
    protocol: str | None = None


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
    environment: Environment = Environment()
    """The suite's task module, env builder, expert and adapter (Mini-BEHAVIOR's by default)."""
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
        known = self.environment.task_module().variant_names(task)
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


def _split_tasks(
    name: str, model: _SplitModel, suite_tasks: list[str], file: str, lines: LineMap, registry: Any
) -> tuple:
    task_keys, variant_names = registry.task_keys, registry.variant_names
    tasks = model.tasks or suite_tasks
    out = []
    for task in tasks:
        if task not in task_keys():
            raise SpecError(file, f"unknown task {task!r}", key=f"splits.{name}.tasks",
                            line=lines.line(("splits", name)), choices=task_keys())  # fmt: skip
        train = model.train if isinstance(model.train, str) else model.train.get(task)
        evals = model.eval if isinstance(model.eval, list) else model.eval.get(task)
        if train is None or not evals:
            raise SpecError(file, f"split {name!r} names no train/eval variant for {task!r}",
                            key=f"splits.{name}", line=lines.line(("splits", name)))  # fmt: skip
        known = variant_names(task)
        for variant in (train, *evals):
            if variant not in known:
                raise SpecError(file, f"task {task!r} has no variant {variant!r}", key=f"splits.{name}",
                                line=lines.line(("splits", name)), choices=known)  # fmt: skip
        if model.demos is not None and min(model.demos) < 1:
            raise SpecError(file, f"split {name!r}: demos must be positive counts, got {model.demos}",
                            key=f"splits.{name}.demos", line=lines.line(("splits", name)))  # fmt: skip
        demos = tuple(sorted(set(model.demos))) if model.demos else None
        out.append(SplitTask(name, task, train, tuple(evals), demos))
    return tuple(out)


def _check_seed_ranges(model: _SuiteModel, file: str, lines: LineMap) -> None:
    """Demonstration seeds of every preset and learner seed never reach the evaluation seeds."""
    split_demos = [max(split.demos) for split in model.splits.values() if split.demos]
    for name, preset in model.presets.items():
        most = max([preset.demos, *split_demos])
        top = model.seeds.demos + max(preset.seeds) * model.seeds.stride + most
        low = model.seeds.demos + min(preset.seeds) * model.seeds.stride
        evals = range(model.seeds.eval, model.seeds.eval + preset.eval_episodes)
        if most > model.seeds.stride or (low < evals.stop and evals.start < top):
            raise SpecError(file, f"preset {name!r}: demonstration seeds overlap evaluation seeds or each other",
                            key="seeds", line=lines.line(("seeds",)))  # fmt: skip


def parse_suite_file(path: str | Path, text: str | None = None) -> Suite:
    """Parse and validate a suite file."""
    file = str(path)
    data, lines = load_yaml(path, text)
    model = validate_model(_SuiteModel, data, file, lines)
    environment = Environment(**model.environment.model_dump())
    try:
        registry = environment.task_module()
    except ImportError:
        raise SpecError(file, f"no task module {environment.tasks!r}", key="environment.tasks",
                        line=lines.line(("environment", "tasks"))) from None  # fmt: skip
    task_keys = registry.task_keys
    for index, task in enumerate(model.tasks):
        if task not in task_keys():
            raise SpecError(file, f"unknown task {task!r}", key=f"tasks[{index}]",
                            line=lines.line(("tasks", index)), choices=task_keys())  # fmt: skip
    _check_seed_ranges(model, file, lines)
    splits = {
        name: _split_tasks(name, split, model.tasks, file, lines, registry)
        for name, split in model.splits.items()
    }
    methods = model.methods + model.diagnostics
    plans = {name: split_plan(name, split, methods, file, lines) for name, split in model.splits.items()}
    presets = {}
    for name, p in model.presets.items():
        for field_name, values, valid in (("tasks", p.tasks, model.tasks), ("splits", p.splits, list(splits)),
                                           ("methods", p.methods, model.methods + model.diagnostics)):  # fmt: skip
            for value in values or ():
                if value not in valid:
                    raise SpecError(file, f"unknown {field_name[:-1]} {value!r}", key=f"presets.{name}.{field_name}",
                                    line=lines.line(("presets", name, field_name)), choices=valid)  # fmt: skip
        presets[name] = Preset(name, p.description, p.demos, p.eval_episodes, tuple(p.seeds),
                               tuple(p.tasks) if p.tasks else None, tuple(p.methods) if p.methods else None,
                               tuple(p.splits) if p.splits else None, p.learners, p.minutes)  # fmt: skip
    if model.protocol is not None and model.protocol not in presets:
        raise SpecError(file, f"unknown preset {model.protocol!r}", key="protocol",
                        line=lines.line(("protocol",)), choices=presets)  # fmt: skip
    # a split with its own demonstration counts (data efficiency) covers only the tasks it lists
    rules = {name: _split_rule(split) for name, split in model.splits.items() if not split.demos}
    return Suite(model.suite, model.version, model.description, file, tuple(model.tasks), splits,
                 tuple(model.methods), tuple(model.diagnostics), model.seeds.demos, model.seeds.stride,
                 model.seeds.eval, presets, model.protocol, rules, environment, plans)  # fmt: skip


def _split_rule(model: _SplitModel) -> tuple[str | None, tuple[str, ...] | None]:
    """A split's train/eval variants when they are the same for every task (plain strings/lists), else None."""
    train = model.train if isinstance(model.train, str) else None
    evals = tuple(model.eval) if isinstance(model.eval, list) else None
    return (train, evals) if model.tasks is None else (None, None)


def suite_names() -> list[str]:
    """Every suite file in ``tasks/suites``."""
    return sorted(p.stem for p in (tasks_dir() / "suites").glob("*.yaml"))


@lru_cache(maxsize=8)
def load_suite(name: str) -> Suite:
    """``tasks/suites/<name>.yaml``; unknown names raise a :class:`SpecError` listing the suites."""
    path = tasks_dir() / "suites" / f"{name}.yaml"
    if not path.is_file():
        raise SpecError(path, f"unknown suite {name!r}", choices=suite_names())
    return parse_suite_file(path)
