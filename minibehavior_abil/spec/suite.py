"""Suites (``tasks/suites/<name>.yaml``): tasks, splits, methods, seeds and presets as data.

This module reads and checks a suite file against :mod:`minibehavior_abil.spec.suite_schema` and every
cross-reference (its domain among the registered ones, the tasks and variants of that domain, presets, seed
ranges), and builds the
:class:`~minibehavior_abil.spec.suite_model.Suite` of :mod:`minibehavior_abil.spec.suite_model`.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.symbols import domain_keys, load_symbols
from minibehavior_abil.spec.seed_ranges import SeedOverlap, check_seed_ranges, seed_ranges
from minibehavior_abil.spec.split_plan import split_plan
from minibehavior_abil.spec.suite_model import Preset, SplitTask, Suite
from minibehavior_abil.spec.suite_schema import PresetModel, SplitModel, SuiteModel
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.yamlio import LineMap, load_yaml


def parse_suite_file(path: str | Path, text: str | None = None) -> Suite:
    """Parse and validate a suite file."""
    file = str(path)
    data, lines = load_yaml(path, text)
    model = validate_model(SuiteModel, data, file, lines)
    registry = _task_index(model.domain, file, lines)
    _check_suite_tasks(model, registry, file, lines)
    splits = {
        name: _split_tasks(name, split, model.tasks, file, lines, registry)
        for name, split in model.splits.items()
    }
    methods = model.methods + model.diagnostics
    plans = {name: split_plan(name, split, methods, file, lines) for name, split in model.splits.items()}
    presets = {
        name: _preset(name, preset, model, list(splits), file, lines)
        for name, preset in model.presets.items()
    }
    _check_protocol(model, presets, file, lines)
    # a split with its own demonstration counts (data efficiency) covers only the tasks it lists
    rules = {name: _split_rule(split) for name, split in model.splits.items() if not split.demos}
    suite = Suite(
        name=model.suite,
        version=model.version,
        description=model.description,
        path=file,
        tasks=tuple(model.tasks),
        splits=splits,
        methods=tuple(model.methods),
        diagnostics=tuple(model.diagnostics),
        demo_seed=model.seeds.demos,
        seed_stride=model.seeds.stride,
        eval_seed=model.seeds.eval,
        presets=presets,
        protocol=model.protocol,
        split_rules=rules,
        domain=model.domain,
        plans=plans,
    )
    _check_seed_ranges(suite, model, file, lines)
    return suite


def _check_protocol(model: SuiteModel, presets: dict[str, Preset], file: str, lines: LineMap) -> None:
    """The ``protocol`` preset, when given, is one of the suite's presets."""
    if model.protocol is not None and model.protocol not in presets:
        raise SpecError(
            file,
            f"unknown preset {model.protocol!r}",
            key="protocol",
            line=lines.line(("protocol",)),
            choices=presets,
        )


def _task_index(domain: str, file: str, lines: LineMap) -> Any:
    """The task keys and variants of the suite's registered ``domain`` (its symbols); an unknown key is a
    :class:`SpecError` naming the registered ones."""
    try:
        return load_symbols(domain)
    except KeyError:
        raise SpecError(
            file,
            f"unknown domain {domain!r}",
            key="domain",
            line=lines.line(("domain",)),
            choices=domain_keys(),
        ) from None


def _check_suite_tasks(model: SuiteModel, registry: Any, file: str, lines: LineMap) -> None:
    """Every task the suite lists is one its domain knows."""
    for index, task in enumerate(model.tasks):
        if task not in registry.task_keys():
            raise SpecError(
                file,
                f"unknown task {task!r}",
                key=f"tasks[{index}]",
                line=lines.line(("tasks", index)),
                choices=registry.task_keys(),
            )


def _split_tasks(
    name: str, model: SplitModel, suite_tasks: list[str], file: str, lines: LineMap, registry: Any
) -> tuple[SplitTask, ...]:
    """The split's entries, one per task (its own ``tasks`` or the suite's)."""
    return tuple(_split_task(name, model, task, file, lines, registry) for task in model.tasks or suite_tasks)


def _split_task(
    name: str, model: SplitModel, task: str, file: str, lines: LineMap, registry: Any
) -> SplitTask:
    """One task's entry of the split, its task, variants and demonstration counts checked."""
    line = lines.line(("splits", name))
    if task not in registry.task_keys():
        raise SpecError(
            file,
            f"unknown task {task!r}",
            key=f"splits.{name}.tasks",
            line=line,
            choices=registry.task_keys(),
        )
    train = model.train if isinstance(model.train, str) else model.train.get(task)
    evals = model.eval if isinstance(model.eval, list) else model.eval.get(task)
    if train is None or not evals:
        message = f"split {name!r} names no train/eval variant for {task!r}"
        raise SpecError(file, message, key=f"splits.{name}", line=line)
    known = registry.variant_names(task)
    for variant in (train, *evals):
        if variant not in known:
            message = f"task {task!r} has no variant {variant!r}"
            raise SpecError(file, message, key=f"splits.{name}", line=line, choices=known)
    if model.demos is not None and min(model.demos) < 1:
        message = f"split {name!r}: demos must be positive counts, got {model.demos}"
        raise SpecError(file, message, key=f"splits.{name}.demos", line=line)
    demos = tuple(sorted(set(model.demos))) if model.demos else None
    return SplitTask(name, task, train, tuple(evals), demos)


def _check_seed_ranges(suite: Suite, model: SuiteModel, file: str, lines: LineMap) -> None:
    """Every preset's demonstration sets (each learner seed, each count a split trains with) stay below the next
    learner seed's and never meet its evaluation seeds (:mod:`~minibehavior_abil.spec.seed_ranges`)."""
    split_demos = [count for split in model.splits.values() for count in split.demos or ()]
    for name, preset in suite.presets.items():
        counts = [preset.demos, *split_demos]
        problem = None
        if max(counts) > suite.seed_stride:
            problem = (
                f"{max(counts)} demonstrations per set exceed the seed stride {suite.seed_stride}, so the sets of "
                "neighbouring learner seeds overlap"
            )
        try:
            check_seed_ranges(seed_ranges(suite, preset.seeds, counts, [preset.eval_episodes]))
        except SeedOverlap as exc:
            problem = str(exc)
        if problem is not None:
            raise SpecError(file, f"preset {name!r}: {problem}", key="seeds", line=lines.line(("seeds",)))


def _preset(
    name: str, model: PresetModel, suite: SuiteModel, splits: list[str], file: str, lines: LineMap
) -> Preset:
    """A preset whose tasks, splits and methods are each one of the suite's."""
    choices = (
        ("tasks", model.tasks, suite.tasks),
        ("splits", model.splits, splits),
        ("methods", model.methods, suite.methods + suite.diagnostics),
    )
    for field_name, values, valid in choices:
        for value in values or ():
            if value not in valid:
                raise SpecError(
                    file,
                    f"unknown {field_name[:-1]} {value!r}",
                    key=f"presets.{name}.{field_name}",
                    line=lines.line(("presets", name, field_name)),
                    choices=valid,
                )
    return Preset(
        name=name,
        description=model.description,
        demos=model.demos,
        eval_episodes=model.eval_episodes,
        seeds=tuple(model.seeds),
        tasks=tuple(model.tasks) if model.tasks else None,
        methods=tuple(model.methods) if model.methods else None,
        splits=tuple(model.splits) if model.splits else None,
        learners=model.learners,
        minutes=model.minutes,
    )


def _split_rule(model: SplitModel) -> tuple[str | None, tuple[str, ...] | None]:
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
