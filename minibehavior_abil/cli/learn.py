"""``abil-bench demos``, ``train`` and ``eval``: expert demonstrations, one training run, one evaluation."""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path
from typing import Annotated, Any

import typer

from minibehavior_abil.cli.common import CACHE, TaskKey, check_writable, fail, parse_set_options

SUITE = "minibehavior"
"""The suite whose seed scheme ``train`` and ``eval`` follow."""
EVAL_EPISODES = 100
"""``abil-bench eval``'s default number of episodes (``train`` keeps its demonstrations apart from them too)."""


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
    from minibehavior_abil.spec.knowledge.reference import METADATA_KEY, reference_record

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
            metadata={METADATA_KEY: reference_record(spec.key)},
            source=demos_source(spec.key),
            namespace=dataset_namespace(spec.gym_id),
        )
        bars.update(bar, completed=n)
    return episodes


MethodArgument = Annotated[
    str, typer.Argument(help="bc, dt, abil-bc, abil-dt, abil-oracle, expert, or pkg.module:factory.")
]
LearnerSeed = Annotated[
    int,
    typer.Option(
        help="Learner seed; it also picks the demonstrations (the suite's seed scheme), which must not reach "
        "the evaluation seeds (1000 would: refused before any work)."
    ),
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

    Before any work: --seed must keep the demonstrations (env seeds of the suite's scheme) apart from every
    evaluation seed, and --out and --cache must be writable; each is one line and exit 2 otherwise.
    """
    import time

    from minibehavior_abil.learners.base import needs_demos, policy_diagnostics
    from minibehavior_abil.spec.suite import load_suite

    spec = _spec(task, variant)
    learner, config = _learner_and_config(method, set_, seed)
    suite = load_suite(SUITE)
    _check_training_seeds(suite, seed, demos_)
    out = out or Path("runs") / f"{method}-{task}-{variant}-s{seed}.pt"
    if out.is_dir():
        fail(f"--out: {out} is a folder; give the checkpoint's file name, e.g. {out / 'policy.pt'}")
    check_writable(out.parent, "--out")
    if needs_demos(learner):
        check_writable(cache, "--cache")
    first = suite.demo_seeds(seed, demos_).start
    episodes = _demos(spec, demos_, first, cache) if needs_demos(learner) else []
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


def _check_training_seeds(suite: Any, seed: int, demos: int) -> None:
    """Learner seed ``seed``'s ``demos`` demonstrations (held-out share included) meet none of the evaluation
    seeds a preset or ``abil-bench eval`` scores on; else one line naming --seed and exit 2."""
    from minibehavior_abil.spec.seed_ranges import SeedOverlap, check_seed_ranges, seed_ranges

    most = max(EVAL_EPISODES, *(preset.eval_episodes for preset in suite.presets.values()))
    try:
        check_seed_ranges(seed_ranges(suite, [seed], [demos], [most]))
    except SeedOverlap as exc:
        fail(f"--seed {seed}: {exc}")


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
    episodes: Annotated[int, typer.Option(help="Evaluation episodes.", min=1)] = EVAL_EPISODES,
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

    A file that is not a checkpoint, or a checkpoint whose demonstrations meet the evaluation seeds, is one
    line and exit 2 before any episode runs.
    """
    from minibehavior_abil.evaluation import evaluate
    from minibehavior_abil.spec.suite import load_suite

    spec = _spec(task, variant)
    suite = load_suite(SUITE)
    meta = _checkpoint_meta(checkpoint)
    method = _trained_method(checkpoint, meta)
    _check_checkpoint_seeds(checkpoint, meta, suite, episodes)
    policy = _load_policy(checkpoint, method)
    title = f"{method} on {task}/{variant}"
    if true_atoms:
        if not hasattr(policy, "use_true_atoms"):
            fail(
                f"--true-atoms: {checkpoint} is a {method} checkpoint; it needs one with a state filter (abil-*)"
            )
        policy.use_true_atoms()
        title += ", true atoms"
    seeds = suite.eval_seeds(episodes)
    with _progress() as bars:
        bar = bars.add_task(f"evaluating {title}", total=episodes)
        summary = evaluate(policy, spec, variant, seeds, progress=lambda k: bars.update(bar, completed=k))
    _print_summary(title, summary, policy)


NOT_A_CHECKPOINT = "not a checkpoint written by abil-bench train or run"

# What torch.load and a learner's load raise on a file that is not theirs (empty, text, another pickle, a
# checkpoint of another class); anything else is a bug and keeps its traceback.
_UNREADABLE = (EOFError, KeyError, OSError, RuntimeError, TypeError, ValueError, pickle.UnpicklingError)


def _first_line(exc: BaseException) -> str:
    """``Type: first sentence of the message`` (torch's messages run over many lines), at most 120 characters."""
    text = (str(exc).strip().splitlines() or [""])[0].split(". ")[0]
    return (f"{type(exc).__name__}: {text}" if text else type(exc).__name__)[:120]


def _checkpoint_meta(checkpoint: Path) -> dict[str, Any]:
    """The metadata of ``checkpoint``; a missing or foreign file exits 2 with one line."""
    from minibehavior_abil.learners.checkpoints import load_checkpoint

    if not checkpoint.is_file():
        fail(f"{checkpoint}: no such checkpoint")
    try:
        meta = load_checkpoint(checkpoint).meta
    except _UNREADABLE as exc:
        fail(f"{checkpoint}: {NOT_A_CHECKPOINT} ({_first_line(exc)})")
    if not isinstance(meta, dict):
        fail(f"{checkpoint}: {NOT_A_CHECKPOINT} (its metadata is not a dict)")
    return meta


def _trained_config(meta: dict[str, Any]) -> dict[str, Any]:
    """What the checkpoint was trained with: ``abil-bench train`` writes it at the top of the metadata, a suite
    run under ``job``."""
    job = meta.get("job")
    return meta if "method" in meta or not isinstance(job, dict) else job


def _trained_method(checkpoint: Path, meta: dict[str, Any]) -> str:
    """The method that wrote the checkpoint; metadata without one exits 2."""
    method = _trained_config(meta).get("method")
    if not isinstance(method, str):
        fail(f"{checkpoint}: {NOT_A_CHECKPOINT} (its metadata names no method)")
    return method


def _check_checkpoint_seeds(checkpoint: Path, meta: dict[str, Any], suite: Any, episodes: int) -> None:
    """The checkpoint's demonstrations (its learner seed and count) meet none of the ``episodes`` evaluation
    seeds; else one line and exit 2. A checkpoint that records neither is not checked."""
    from minibehavior_abil.spec.seed_ranges import SeedOverlap, check_seed_ranges, seed_ranges

    trained = _trained_config(meta)
    seed, demos = trained.get("seed"), trained.get("demos")
    if not (isinstance(seed, int) and isinstance(demos, int)):
        return
    try:
        check_seed_ranges(seed_ranges(suite, [seed], [demos], [episodes]))
    except SeedOverlap as exc:
        fail(f"{checkpoint}: {exc}")


def _load_policy(checkpoint: Path, method: str) -> Any:
    """The policy ``method``'s learner reads from ``checkpoint``; an unknown method or a foreign file exits 2."""
    from minibehavior_abil.learners import UnknownLearnerError, get_learner

    try:
        learner = get_learner(method)
    except UnknownLearnerError as exc:
        fail(f"{checkpoint}: {NOT_A_CHECKPOINT} ({exc})")
    try:
        return learner.load(checkpoint)
    except _UNREADABLE as exc:
        fail(f"{checkpoint}: {NOT_A_CHECKPOINT} ({_first_line(exc)})")


def _print_summary(title: str, summary: Any, policy: Any) -> None:
    """The evaluation's table, then the grounding accuracy per predicate when the policy keeps it."""
    from rich.console import Console
    from rich.table import Table

    from minibehavior_abil.learners.base import pop_grounding_accuracy

    table = Table(title=title)
    for column in ("episodes", "success", "goal fraction", "mean steps", "s / episode", "grounding acc."):
        table.add_column(column, justify="right")
    by_predicate: dict[str, float] = getattr(policy, "pop_grounding_by_predicate", dict)()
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
