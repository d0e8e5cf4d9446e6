"""``abil-bench check-knowledge``: how well a knowledge base (optionally perturbed) explains expert demonstrations.

The demonstrations always come from the expert with the task's correct knowledge base; the checked KB is the one
ABIL would abduce with. The fit is computed on the demonstrations' true atoms (their privileged labels), so it
measures the knowledge alone, before any perception is trained or any evaluation runs.
"""

from __future__ import annotations

from typing import Annotated

import typer

from minibehavior_abil.cli.common import TaskName, fail, resolve_task


def _kb_for(task: str, perturb: str | None, severity: int, seed: int):
    """The checked KB and lines describing it; exits 2 on bad input or an impossible perturbation."""
    from minibehavior_abil.resources import knowledge_dir
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.knowledge.parse import load_knowledge
    from minibehavior_abil.spec.perturb.apply import PerturbationError, perturb_knowledge
    from minibehavior_abil.spec.perturb.kinds import Perturbation, load_kinds

    path = knowledge_dir() / f"{task}.yaml"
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


DemoVariant = Annotated[str | None, typer.Option(help="Task variant of the demonstrations (default: base).")]
DemoCount = Annotated[int, typer.Option(help="Expert demonstrations to explain (env seeds 0..N-1).", min=1)]
PerturbKind = Annotated[
    str | None, typer.Option(help="Perturbation kind of knowledge/_perturbations.yaml (default: none).")
]
Severity = Annotated[int, typer.Option(help="With --perturb: how many operations are applied.")]
PerturbSeed = Annotated[int, typer.Option(help="With --perturb: the seed the operations are drawn from.")]


def check_knowledge(
    task: TaskName,
    variant: DemoVariant = None,
    demos: DemoCount = 20,
    perturb: PerturbKind = None,
    severity: Severity = 1,
    seed: PerturbSeed = 0,
) -> None:
    """Print the abduction's fit of a task's knowledge base on N expert demonstrations.

    The share explained at zero cost is 1.0 for a correct knowledge base; a perturbation that removes what the
    expert does lowers it. Example: `abil-bench check-knowledge making_tea --demos 20 --perturb drop_edge`.
    """
    from minibehavior_abil.data.expert_episodes import expert_episode
    from minibehavior_abil.learners.abil.fit import knowledge_fit
    from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.task import load_task

    key, variant = resolve_task(task, variant)
    kb, lines = _kb_for(key, perturb, severity, seed)
    spec = load_task(key, variant)
    try:
        model = build_symbolic_model(kb, spec)
    except SpecError as exc:
        fail(exc.format())
    fit = knowledge_fit([expert_episode(spec, s) for s in range(demos)], model)
    for line in lines:
        typer.echo(line)
    typer.echo(
        f"fit on {demos} expert demonstrations of {key}/{variant} (env seeds 0..{demos - 1}; the expert "
        f"follows the correct knowledge base):"
    )
    typer.echo(f"  {fit.summary()}")


def register(app: typer.Typer) -> None:
    """Add ``check-knowledge`` to the ``abil-bench`` app."""
    app.command("check-knowledge")(check_knowledge)
