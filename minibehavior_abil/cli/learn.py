"""``abil-bench demos``, ``train`` and ``eval``: expert demonstrations, one training run, one evaluation."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any

import typer

from minibehavior_abil.cli.common import CACHE, TaskKey, fail, parse_set_options

SUITE = "minibehavior"


def _spec(task: str, variant: str):
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.task import load_task

    try:
        return load_task(task, variant)
    except SpecError as exc:
        fail(exc.format())


def _progress():
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())


def _demos(spec, n: int, seed: int, cache: Path):
    from minibehavior_abil.data.demos import dataset_namespace, get_or_create_demos
    from minibehavior_abil.data.expert_episodes import expert_episode
    from minibehavior_abil.runner.keys import demos_source

    with _progress() as bars:
        bar = bars.add_task(f"expert demonstrations {spec.key}/{spec.variant}", total=n)

        def generate(s: int):
            bars.advance(bar)
            return expert_episode(spec, s)

        episodes = get_or_create_demos(
            spec.key,
            spec.variant,
            n,
            seed,
            spec.version,
            root=cache / "datasets",
            generate=generate,
            source=demos_source(spec.key),
            namespace=dataset_namespace(spec.gym_id),
        )
        bars.update(bar, completed=n)
    return episodes


MethodArgument = Annotated[
    str, typer.Argument(help="bc, dt, abil-bc, abil-dt, abil-oracle, expert, or pkg.module:factory.")
]
LearnerSeed = Annotated[
    int, typer.Option(help="Learner seed; it also picks the demonstrations (the suite's seed scheme).")
]
FieldSetOption = Annotated[
    list[str] | None, typer.Option("--set", help="Config override FIELD=VALUE (repeatable).")
]
CheckpointOut = Annotated[
    Path | None, typer.Option(help="Checkpoint path (default runs/<method>-<task>-<variant>-s<seed>.pt).")
]
EvalVariant = Annotated[str, typer.Option(help="Variant to evaluate on (e.g. gen for out-of-distribution).")]


def demos(
    task: TaskKey,
    variant: Annotated[str, typer.Option(help="Variant: base, gen, n1, ...")] = "base",
    n: Annotated[int, typer.Option("-n", help="Number of demonstrations.", min=1)] = 100,
    seed: Annotated[int, typer.Option(help="Seed of the first episode (episode i uses seed + i).")] = 0,
    out: Annotated[Path, typer.Option(help="Cache root; datasets go to <out>/datasets.")] = CACHE,
) -> None:
    """Generate (or reuse) expert demonstrations as a local Minari dataset. Example:

    abil-bench demos opening_packages --variant n1 -n 200 --seed 0
    """
    from minibehavior_abil.data.demos import dataset_id, dataset_namespace

    spec = _spec(task, variant)
    episodes = _demos(spec, n, seed, out)
    lengths = [len(ep) for ep in episodes]
    did = dataset_id(task, variant, n, seed, spec.version, dataset_namespace(spec.gym_id))
    typer.echo(
        f"{did}: {len(episodes)} episodes, success {sum(ep.success for ep in episodes)}/{len(episodes)}, "
        f"length mean {sum(lengths) / len(lengths):.1f} (min {min(lengths)}, max {max(lengths)}) "
        f"in {out / 'datasets'}"
    )


def train(
    method: MethodArgument,
    task: TaskKey,
    variant: Annotated[str, typer.Option(help="Variant to train on.")] = "base",
    demos_: Annotated[int, typer.Option("--demos", help="Number of expert demonstrations.", min=1)] = 100,
    seed: LearnerSeed = 0,
    set_: FieldSetOption = None,
    out: CheckpointOut = None,
    cache: Annotated[Path, typer.Option(help="Cache root for demonstrations.")] = CACHE,
) -> None:
    """Train one method on expert demonstrations of one task and save a checkpoint. Example:

    abil-bench train abil-bc installing_a_printer --demos 200 --set rounds=2
    """
    import time

    from minibehavior_abil.learners.base import needs_demos, policy_diagnostics
    from minibehavior_abil.spec.suite import load_suite

    spec = _spec(task, variant)
    learner, config = _learner_and_config(method, set_, seed)
    first = load_suite(SUITE).demo_seeds(seed, demos_).start  # the suite's scheme: never an evaluation seed
    episodes = _demos(spec, demos_, first, cache) if needs_demos(learner) else []
    out = out or Path("runs") / f"{method}-{task}-{variant}-s{seed}.pt"
    start = time.perf_counter()
    policy = _fit_with_progress(learner, method, episodes, config, spec)
    seconds = time.perf_counter() - start
    learner.save(
        policy, out, {"method": method, "task": task, "variant": variant, "seed": seed, "demos": demos_}
    )
    diagnostics = policy_diagnostics(policy)
    typer.echo(
        f"trained {method} on {len(episodes)} demonstrations of {task}/{variant} in {seconds:.1f} s -> {out}"
    )
    _print_diagnostics(diagnostics)


def _learner_and_config(method: str, set_: list[str] | None, seed: int) -> tuple[Any, Any]:
    """The method's learner and its config with the ``--set`` overrides; a bad method or value exits 2."""
    from minibehavior_abil.learners import UnknownLearnerError, get_learner
    from minibehavior_abil.runner.configs import make_config

    try:
        learner = get_learner(method)
        overrides = {field: value for _, field, value in parse_set_options(set_, methods=False)}
        return learner, make_config(learner.config_cls, overrides, seed)
    except (UnknownLearnerError, ValueError, TypeError) as exc:
        fail(str(exc))


def _print_diagnostics(diagnostics: dict[str, Any]) -> None:
    """The training curves, one line per network, then the other diagnostics as JSON."""
    for curve in diagnostics.pop("curves", []):
        typer.echo(_curve_summary(curve))
    if diagnostics:
        typer.echo(f"diagnostics: {json.dumps(diagnostics)}")


def _fit_with_progress(learner, method: str, episodes: list, config, spec):
    """``learner.fit`` under a progress bar showing the stage, epoch, training and held-out loss."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[status]}"))
    with Progress(*columns, TimeElapsedColumn()) as bars:
        bar = bars.add_task(f"training {method}", total=1.0, status="")

        def progress(state) -> None:
            status = f"{state.stage} epoch {state.epoch}/{state.max_epochs} loss {state.loss:.4f}"
            if not math.isnan(state.heldout_loss):
                status += f" held-out {state.heldout_loss:.4f}"
            bars.update(bar, completed=state.fraction, status=status)

        policy = learner.fit(episodes, config, progress=progress, task=spec)
        bars.update(bar, completed=1.0)
    return policy


def _curve_summary(curve: dict) -> str:
    """One line per trained network: epochs run, the kept epoch and its losses."""
    best = curve["best_epoch"]
    train, held = curve["train_loss"][best - 1], curve["heldout_loss"][best - 1]
    rate = curve["samples"] / max(curve["seconds"], 1e-9)
    return (
        f"  {curve['stage']}: {len(curve['train_loss'])} epochs, kept epoch {best} "
        f"(loss {train:.4f}, held-out {held:.4f}), {rate:,.0f} samples/s"
    )


def eval_(
    checkpoint: Annotated[
        Path,
        typer.Argument(
            help="Checkpoint written by `abil-bench train`, or by `abil-bench run` (in its cache's checkpoints/)."
        ),
    ],
    task: TaskKey,
    variant: EvalVariant = "base",
    episodes: Annotated[int, typer.Option(help="Evaluation episodes.", min=1)] = 100,
    true_atoms: Annotated[
        bool,
        typer.Option(
            "--true-atoms",
            help="ABIL only: feed the state filter the true atoms (privileged) instead of perception, keeping "
            "the checkpoint's operator policies; compared with a normal evaluation it shows what perception's "
            "errors cost.",
        ),
    ] = False,
) -> None:
    """Evaluate a checkpoint on the suite's evaluation seeds and print a summary table. Example:

    abil-bench eval runs/abil-bc-installing_a_printer-base-s0.pt installing_a_printer --variant gen
    """
    from minibehavior_abil.evaluation import evaluate
    from minibehavior_abil.spec.suite import load_suite

    spec = _spec(task, variant)
    method, policy = _load_policy(checkpoint)
    title = f"{method} on {task}/{variant}"
    if true_atoms:
        if not hasattr(policy, "use_true_atoms"):
            fail(
                f"--true-atoms: {checkpoint} is a {method} checkpoint; it needs one with a state filter (abil-*)"
            )
        policy.use_true_atoms()
        title += ", true atoms"
    seeds = load_suite(SUITE).eval_seeds(episodes)
    with _progress() as bars:
        bar = bars.add_task(f"evaluating {title}", total=episodes)
        summary = evaluate(policy, spec, variant, seeds, progress=lambda k: bars.update(bar, completed=k))
    _print_summary(title, summary, policy)


def _load_policy(checkpoint: Path) -> tuple[str, Any]:
    """The method that wrote ``checkpoint`` and its policy; a missing or foreign file exits 2."""
    from minibehavior_abil.learners import UnknownLearnerError, get_learner
    from minibehavior_abil.learners.checkpoints import load_checkpoint

    if not checkpoint.is_file():
        fail(f"{checkpoint}: no such checkpoint")
    try:
        meta = load_checkpoint(checkpoint).meta
        # `abil-bench train` names the method at the top; a suite run under the job that trained it.
        method = meta["method"] if "method" in meta else meta["job"]["method"]
        return method, get_learner(method).load(checkpoint)
    except (KeyError, UnknownLearnerError, RuntimeError, OSError) as exc:
        fail(f"{checkpoint}: not a checkpoint written by abil-bench train or run ({exc})")


def _print_summary(title: str, summary: Any, policy: Any) -> None:
    """The evaluation's table, then the grounding accuracy per predicate when the policy keeps it."""
    from rich.console import Console
    from rich.table import Table

    from minibehavior_abil.learners.base import pop_grounding_accuracy

    table = Table(title=title)
    for column in ("episodes", "success", "goal fraction", "mean steps", "s / episode", "grounding acc."):
        table.add_column(column, justify="right")
    by_predicate = getattr(policy, "pop_grounding_by_predicate", dict)()
    grounding = pop_grounding_accuracy(policy)
    table.add_row(
        str(summary.episodes),
        f"{summary.success_rate:.3f}",
        f"{summary.goal_fraction:.3f}",
        f"{summary.mean_steps:.1f}",
        f"{summary.seconds_per_episode:.4f}",
        "—" if math.isnan(grounding) else f"{grounding:.3f}",
    )
    Console().print(table)
    if by_predicate:
        typer.echo(
            "grounding accuracy per predicate: " + ", ".join(f"{p} {a:.3f}" for p, a in by_predicate.items())
        )


def register(app: typer.Typer) -> None:
    """Add the commands to the ``abil-bench`` app."""
    app.command()(demos)
    app.command()(train)
    app.command("eval")(eval_)
