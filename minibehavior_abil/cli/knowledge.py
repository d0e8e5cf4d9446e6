"""``abil-bench check-knowledge``: how well a knowledge base (optionally perturbed) explains expert demonstrations.

The demonstrations always come from the expert with the task's correct knowledge base; the checked KB is the one
ABIL would abduce with. The fit is computed on the demonstrations' true atoms (their privileged labels), so it
measures the knowledge alone, before any perception is trained or any evaluation runs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any

import typer

from minibehavior_abil.cli.common import TaskName, fail, resolve_task


def _kb_for(task: str, perturb: str | None, severity: int, seed: int):
    """The checked KB and lines describing it; exits 2 on bad input or an impossible perturbation."""
    from minibehavior_abil.resources import knowledge_file
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.knowledge.kb import load_knowledge
    from minibehavior_abil.spec.perturb.apply import PerturbationError, perturb_knowledge
    from minibehavior_abil.spec.perturb.kinds import Perturbation, load_kinds

    path = knowledge_file(task)
    try:
        if perturb is None:
            return load_knowledge(task), [f"knowledge base: {path} (as written)"]
        kinds = load_kinds()
        kinds.get(perturb)
        if severity < 1 or seed < 0:
            fail(f"--severity must be >= 1 and --seed >= 0, got {severity} and {seed}")
        result = perturb_knowledge(task, Perturbation(perturb, severity, seed))
    except SpecError as exc:
        fail(exc.format())
    except PerturbationError as exc:
        reasons = "".join(f"\n  rejected: {what}: {why}" for what, why in exc.rejected)
        fail(f"{exc}{reasons}")
    lines = [
        f"knowledge base: {path} perturbed by {result.perturbation.label} ({kinds.get(perturb).description})"
    ]
    lines += [f"  applied: {text}" for text in result.applied]
    lines += [f"  rejected draw: {what}: {why}" for what, why in result.rejected]
    return result.kb, lines


def _task_of_suite(suite: str, task: str, variant: str | None) -> tuple[Any, Callable[[Any, int], Any]]:
    """The task variant's spec and the suite's expert (``expert(spec, seed) -> Episode``); exits 2 on an
    unknown suite, task or variant, naming the valid choices."""
    from minibehavior_abil.domains import suite_domain
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.gym_ids import BASE
    from minibehavior_abil.spec.suite import load_suite

    try:
        loaded = load_suite(suite)
    except SpecError as exc:
        fail(exc.format())
    domain = suite_domain(loaded)
    tasks = domain.tasks
    if suite == "minibehavior":
        key, variant = resolve_task(task, variant)  # gym names and ids too, and every task file
    elif task not in loaded.tasks:
        fail(f"unknown task {task!r} of suite {suite} (valid choices: {', '.join(loaded.tasks)})")
    else:
        key, variant = task, variant or BASE
        if variant not in tasks.variant_names(key):
            fail(
                f"unknown variant {variant!r} of {key} (valid choices: {', '.join(tasks.variant_names(key))})"
            )
    return tasks.load_task(key, variant), domain.expert_episode


def _operator_lines(episodes: list, model: Any) -> list[str]:
    """Which operators the demonstrations carry out, and which of them the true atoms' abduction fires (an
    operator it leaves out gets no policy: ABIL would restart its perception, see ``learners/abil/coverage``)."""
    from minibehavior_abil.learners.abil.coverage import evidenced_operators, unexplained_operators
    from minibehavior_abil.learners.abil.fit import true_atoms, usable_demonstrations
    from minibehavior_abil.learners.abil.training import abduce_episode

    usable = usable_demonstrations(episodes, model)
    evidenced = evidenced_operators(episodes, model)
    paths = [abduce_episode(true_atoms(ep, model), ep, model, 1.0) for ep in usable]
    # Only the demonstrations the knowledge base can explain are abduced; their evidence is the same set
    # unless some were dropped.
    evidenced_usable = evidenced if len(usable) == len(episodes) else evidenced_operators(usable, model)
    missing = unexplained_operators(evidenced_usable, paths, model)
    lines = [f"  operators the demonstrations carry out: {', '.join(sorted(evidenced)) or 'none'}"]
    if missing:
        lines.append(f"  never fired by the true atoms' abduction (no policy for them): {', '.join(missing)}")
    return lines


DemoVariant = Annotated[str | None, typer.Option(help="Task variant of the demonstrations (default: base).")]
DemoCount = Annotated[int, typer.Option(help="Expert demonstrations to explain (env seeds 0..N-1).", min=1)]
PerturbKind = Annotated[
    str | None, typer.Option(help="Perturbation kind of knowledge/_perturbations.yaml (default: none).")
]
Severity = Annotated[int, typer.Option(help="With --perturb: how many operations are applied.")]
PerturbSeed = Annotated[int, typer.Option(help="With --perturb: the seed the operations are drawn from.")]
SuiteName = Annotated[str, typer.Option(help="The task's suite (tasks/suites/<name>.yaml), e.g. babyai.")]


def check_knowledge(
    task: TaskName,
    variant: DemoVariant = None,
    demos: DemoCount = 20,
    perturb: PerturbKind = None,
    severity: Severity = 1,
    seed: PerturbSeed = 0,
    suite: SuiteName = "minibehavior",
) -> None:
    """Print the abduction's fit of a task's knowledge base on N expert demonstrations.

    The share explained at zero cost is 1.0 for a correct knowledge base; a perturbation that removes what the
    expert does lowers it. Also printed: the operators the demonstrations carry out. Examples:
    `abil-bench check-knowledge making_tea --demos 20 --perturb drop_edge`,
    `abil-bench check-knowledge pickup_open --suite babyai`.
    """
    from minibehavior_abil.learners.abil.fit import knowledge_fit
    from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
    from minibehavior_abil.spec.errors import SpecError

    spec, expert = _task_of_suite(suite, task, variant)
    kb, lines = _kb_for(spec.key, perturb, severity, seed)
    try:
        model = build_symbolic_model(kb, spec)
    except SpecError as exc:
        fail(exc.format())
    episodes = [expert(spec, s) for s in range(demos)]
    fit = knowledge_fit(episodes, model)
    for line in lines:
        typer.echo(line)
    typer.echo(
        f"fit on {demos} expert demonstrations of {spec.key}/{spec.variant} (env seeds 0..{demos - 1}; the "
        f"expert follows the correct knowledge base):"
    )
    typer.echo(f"  {fit.summary()}")
    for line in _operator_lines(episodes, model):
        typer.echo(line)


def register(app: typer.Typer) -> None:
    """Add ``check-knowledge`` to the ``abil-bench`` app."""
    app.command("check-knowledge")(check_knowledge)
