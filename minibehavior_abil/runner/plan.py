"""Planning a run: expand a suite and preset into jobs, validating every choice before any work starts.

The jobs then run on an executor (:mod:`minibehavior_abil.runner.executors`); ``abil-bench run`` upserts
their rows into the leaderboard as each job finishes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from minibehavior_abil.runner.configs import checked_learner_config
from minibehavior_abil.runner.jobs import EvalTarget, Job
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.provenance import git_commit, run_date
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.seed_ranges import SeedOverlap, check_seed_ranges, seed_ranges
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.suite_model import Suite


def _choose(
    kind: str,
    asked: Sequence[str] | None,
    preset: Sequence[str] | None,
    default: Sequence[str],
    path: str,
    valid: Sequence[str] | None = None,
):
    valid = default if valid is None else valid
    chosen = tuple(asked or preset or default)
    for value in chosen:
        if value not in valid:
            raise SpecError(path, f"unknown {kind} {value!r}", key=f"--{kind}s", choices=valid)
    return chosen


def _choose_splits(options: RunOptions, suite: Suite, preset: Any) -> tuple[str, ...]:
    """The run's splits: asked, else the preset's, else every split that is not ``on_request``."""
    return _choose(
        "split", options.splits, preset.splits, suite.default_splits(), suite.path, list(suite.splits)
    )


def plan_jobs(options: RunOptions, suite: Suite | None = None) -> list[Job]:
    """Expand the suite and preset into jobs (one per distinct training), validating every choice."""
    suite = suite or load_suite(options.suite)
    preset = suite.preset(options.preset)
    tasks = _choose_tasks(options, suite, preset)
    splits = _choose_splits(options, suite, preset)
    methods = _choose_methods(options, suite, preset, splits)
    seeds = tuple(options.seeds or preset.seeds)
    restricted = options.methods or preset.methods
    stamp = {"git_commit": git_commit(), "date": run_date()}
    _check_configs(suite, splits, methods)
    trainings = _targets_by_training(
        suite, splits, tasks, methods, restricted, seeds, preset.demos, options.tasks or ()
    )
    _check_seeds(suite, preset, options, seeds, sorted({training[2] for training in trainings}))
    return [_job(suite, preset, options, training, targets, stamp) for training, targets in trainings.items()]


def _check_seeds(
    suite: Suite, preset: Any, options: RunOptions, seeds: Sequence[int], demo_counts: Sequence[int]
) -> None:
    """The planned trainings' demonstrations (every learner seed at every count, held-out share included) never
    meet the evaluation seeds; an overlap is a :class:`SpecError` naming ``--seeds`` or the preset's seeds."""
    ranges = seed_ranges(suite, seeds, demo_counts, [preset.eval_episodes])
    try:
        check_seed_ranges(ranges)
    except SeedOverlap as exc:
        key = "--seeds" if options.seeds else f"presets.{preset.name}.seeds"
        raise SpecError(suite.path, str(exc), key=key) from None


def _job(
    suite: Suite, preset: Any, options: RunOptions, training: tuple, targets: list[EvalTarget], stamp: dict
) -> Job:
    """The job of one training ``(task, train_variant, demos, method, seed, perturbation, config variant)`` and
    its targets."""
    task, train_variant, demos, method, seed, perturbation, variant = training
    overrides = {
        **preset.learners.get(method, {}),
        **dict(variant),  # the split's named config variant (``configs``), if any
        **{f: v for m, f, v in options.overrides if m == method},
    }
    return Job(
        suite=suite.name,
        suite_version=suite.version,
        preset=preset.name,
        task=task,
        train_variant=train_variant,
        method=method,
        seed=seed,
        demos=demos,
        demo_seed=suite.demo_seeds(seed, demos).start,
        eval_episodes=preset.eval_episodes,
        eval_seed=suite.eval_seeds(preset.eval_episodes).start,
        targets=tuple(targets),
        overrides=tuple(sorted(overrides.items())),
        learner_config=checked_learner_config(method, overrides),  # the perturbation is a column of its own
        perturbation=perturbation,
        domain=suite.domain,
        **stamp,
    )


def _choose_methods(options: RunOptions, suite: Suite, preset: Any, splits: Sequence[str]) -> tuple[str, ...]:
    """The run's methods (asked, else the preset's, else the suite's); every ``--set`` must name one of them
    or one that a chosen split brings (``kb_robustness`` brings abil-oracle)."""
    from minibehavior_abil.learners import SUITE_ONLY, learner_names, serves

    valid_methods = [*suite.methods, *suite.diagnostics, *learner_names()]
    methods = tuple(options.methods or preset.methods or suite.methods)
    for method in methods:
        if method not in valid_methods and ":" not in method:
            raise SpecError(
                suite.path,
                f"unknown method {method!r}",
                key="--methods",
                choices={*valid_methods, "package.module:factory"},
            )
        if not serves(method, suite.name):
            raise SpecError(
                suite.path,
                f"method {method!r} serves only the suites {', '.join(SUITE_ONLY[method])}",
                key="--methods",
            )
    running = {*methods, *(m for split in splits for m in suite.plan(split).methods or ())}
    not_run = sorted({m for m, _, _ in options.overrides} - running)
    if not_run:  # a typo in METHOD would otherwise be ignored silently
        raise SpecError("--set", f"{not_run[0]!r} is not a method of this run", choices=running)
    return methods


def _targets_by_training(
    suite: Suite,
    splits: Sequence[str],
    tasks: Sequence[str],
    methods: Sequence[str],
    restricted: Sequence[str] | None,
    seeds: Sequence[int],
    demos: int,
    asked: Sequence[str] = (),
) -> dict[tuple, list[EvalTarget]]:
    """``(task, train_variant, demos, method, seed, perturbation, config variant) -> evaluation targets``: one
    job per distinct training, which serves every split that shares it (a split's config variant that changes
    nothing for a method is the same training as the other splits').

    ``demos`` is the preset's count; a split with its own counts (the data-efficiency split) trains once per
    count, and its run at the preset's count is the same training as the other splits'. A split with its own
    ``methods`` runs those (intersected with the methods the run names, if it names any); its perturbations
    apply to the methods that read a knowledge base, and only where a valid draw exists. A task in ``asked``
    (named by ``--tasks``) that fits none of the splits is an error; others are skipped.
    """
    grouped: dict[tuple, list[EvalTarget]] = {}
    for task in tasks:
        entries = [entry for split in splits if (entry := suite.split_task(split, task)) is not None]
        if not entries and task in asked:
            raise SpecError(
                suite.path,
                f"task {task!r} fits none of the splits {', '.join(splits)} (they need "
                "variants it does not declare); add it to the suite's splits",
                key="--tasks",
            )
        for entry in entries:
            for count in entry.demos or (demos,):
                for key, label in _trainings(suite, entry, count, methods, restricted, seeds):
                    grouped.setdefault(key, []).extend(
                        EvalTarget(entry.split, v, label) for v in entry.eval_variants
                    )
    return grouped


def _trainings(
    suite: Suite,
    entry: Any,
    demos: int,
    methods: Sequence[str],
    restricted: Sequence[str] | None,
    seeds: Sequence[int],
) -> list[tuple]:
    """The trainings one split entry needs at ``demos`` demonstrations, each with its config variant's label:
    per method, config variant and seed, unperturbed and each applicable perturbation."""
    from minibehavior_abil.runner.perturbations import applicable, planned_labels, reads_knowledge

    plan = suite.plan(entry.split)
    chosen = (
        methods if plan.methods is None else [m for m in plan.methods if not restricted or m in restricted]
    )
    out = []
    for method in chosen:
        for label, variant in config_variants(plan.configs, method):
            for seed in seeds:
                kinds = (
                    planned_labels(entry.task, plan, seed) if plan.kinds and reads_knowledge(method) else []
                )
                for kind in ["", *(x for x in kinds if applicable(entry.task, x))]:
                    out.append(((entry.task, entry.train_variant, demos, method, seed, kind, variant), label))
    return out


def _check_configs(suite: Suite, splits: Sequence[str], methods: Sequence[str]) -> None:
    """Every field a split's config variant sets belongs to the config of one of the methods it trains (else a
    typo would train nothing differently); one line naming the split, variant, field and the valid fields."""
    for split in splits:
        plan = suite.plan(split)
        trained = plan.methods or methods
        fields = set().union(*(_config_fields(m) for m in trained)) if plan.configs else set()
        for label, values in plan.configs:
            unknown = sorted(f for f, _ in values if f not in fields)
            if unknown:
                raise SpecError(
                    suite.path,
                    f"config variant {label!r} sets {unknown[0]!r}, a field of none of {', '.join(trained)}",
                    key=f"splits.{split}.configs.{label}",
                    choices=sorted(fields),
                )


def config_variants(configs: Sequence[tuple[str, tuple]], method: str) -> list[tuple[str, tuple]]:
    """``(label, overrides)`` of every config variant that trains ``method`` differently: each variant's fields
    that the method's config has (a variant with none of them is skipped, it would repeat the plain training);
    ``[("", ())]`` for a split without variants."""
    if not configs:
        return [("", ())]
    fields = _config_fields(method)
    out = []
    for label, values in configs:
        own = tuple((f, v) for f, v in values if f in fields)
        if own or not values:
            out.append((label, own))
    return out


def _config_fields(method: str) -> set[str]:
    """The field names of ``method``'s learner config."""
    import dataclasses

    from minibehavior_abil.learners import get_learner

    return {f.name for f in dataclasses.fields(get_learner(method).config_cls)}


def planned_perturbations(options: RunOptions, suite: Suite | None = None) -> list[tuple[str, str]]:
    """Every ``(task, KIND:SEVERITY:SEED)`` the run's splits ask for, applicable or not (for the record)."""
    from minibehavior_abil.runner.perturbations import planned_labels

    suite = suite or load_suite(options.suite)
    preset = suite.preset(options.preset)
    seeds = tuple(options.seeds or preset.seeds)
    return [
        (task, label)
        for split in _choose_splits(options, suite, preset)
        for task in _choose_tasks(options, suite, preset)
        if suite.split_task(split, task) is not None
        for seed in seeds
        for label in planned_labels(task, suite.plan(split), seed)
    ]


def outside_suite(tasks: Sequence[str], suite: Suite) -> list[str]:
    """The chosen tasks that the suite does not list (they run with the splits' common rules)."""
    return [task for task in tasks if task not in suite.tasks]


def _choose_tasks(options: RunOptions, suite: Suite, preset: Any) -> tuple[str, ...]:
    """The run's tasks: asked (any registered task with a knowledge base), else the preset's, else the suite's."""
    from minibehavior_abil.resources import knowledge_file
    from minibehavior_abil.spec.registry import scan_tasks

    if not options.tasks:
        return tuple(preset.tasks or suite.tasks)
    scan = scan_tasks()
    for task in outside_suite(options.tasks, suite):
        broken = scan.broken_task(task)
        if broken is not None:
            raise broken.error
        if task not in scan.task_keys():
            raise SpecError(suite.path, f"unknown task {task!r}", key="--tasks", choices=scan.task_keys())
        if not knowledge_file(task).is_file():  # the data roots in order, ABIL_BENCH_EXTRA's included
            message = (
                f"task {task!r} has no knowledge base: write {knowledge_file(task)} "
                f"(docs/knowledge.md), then run it with --tasks {task}, or list it under tasks: in this file"
            )
            raise SpecError(suite.path, message, key="--tasks")
    return tuple(options.tasks)
