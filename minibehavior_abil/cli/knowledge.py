"""``abil-bench check-knowledge`` and ``repair-knowledge``: how well a knowledge base explains demonstrations, and
the single edits that would make it explain them better.

The demonstrations come from the task's *reference* knowledge (the expert with the shipped knowledge base) or
from a dataset the user names (``--dataset``); the checked knowledge base (``--kb FILE``, or the shipped one,
perturbed with ``--perturb``) is only ever the one ABIL would abduce with. Every dataset pins the digest of the
knowledge base that made it (``spec.knowledge.reference``), and the check says when the file under test is that
very knowledge base (then its errors cannot show). The fit and the diagnostics
(``learners.abil.kb_diagnostics``) are computed on the demonstrations' true atoms (their privileged labels), so
they measure the knowledge alone, before any perception is trained or any evaluation runs.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer
import yaml

from minibehavior_abil.cli.common import CACHE, TaskName, fail, resolve_task


def _kb_for(task: str, perturb: str | None, severity: int, seed: int, kb_file: Path | None = None):
    """The checked KB, lines describing it and its file data; exits 2 on bad input or an impossible perturbation."""
    from minibehavior_abil.resources import knowledge_file
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.knowledge.kb import load_knowledge
    from minibehavior_abil.spec.perturb.apply import PerturbationError, perturb_knowledge
    from minibehavior_abil.spec.perturb.kinds import Perturbation, load_kinds
    from minibehavior_abil.spec.yamlio import load_yaml

    path = knowledge_file(task)
    if kb_file is not None:
        if perturb is not None:
            fail("--kb and --perturb exclude each other: perturb the shipped knowledge base, or check a file")
        kb, data = _kb_from_file(task, kb_file)
        return kb, [f"knowledge base: {kb_file} (the learner's, checked)"], data
    try:
        if perturb is None:
            return load_knowledge(task), [f"knowledge base: {path} (as written)"], load_yaml(path)[0]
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
    return result.kb, lines, yaml.safe_load(result.text)


def _kb_from_file(task: str, kb_file: Path):
    """A user's knowledge file for ``task`` and its data, validated like a shipped one (grounded on every
    variant) against the domain of the task's shipped knowledge base; exits 2 naming the file and key on any
    problem."""
    from minibehavior_abil.spec.errors import SpecError
    from minibehavior_abil.spec.fsm.machine import ground_fsm
    from minibehavior_abil.spec.knowledge.kb import KnowledgeBase, load_knowledge, parse_knowledge_file

    if not kb_file.is_file():
        fail(f"--kb: no such file {kb_file}")
    try:
        reference = load_knowledge(task)
        text = kb_file.read_text(encoding="utf-8")
        kb = parse_knowledge_file(kb_file, text, domain=reference.domain)
        if not isinstance(kb, KnowledgeBase):
            fail(f"--kb: {kb_file} is a domain file, not a task's knowledge base")
        if kb.task != task:
            fail(f"--kb: {kb_file} is the knowledge base of task {kb.task!r}, not of {task!r} (key `task`)")
        symbols = kb.domain.symbols
        for variant in symbols.variant_names(task):
            ground_fsm(kb, symbols.load_task(task, variant))
    except SpecError as exc:
        fail(exc.format())
    except (OSError, UnicodeDecodeError) as exc:
        fail(f"--kb: cannot read {kb_file}: {exc}")
    return kb, yaml.safe_load(text)


def _dataset_episodes(task: str, dataset: str, cache: Path) -> tuple[list, dict]:
    """The episodes and manifest of a dataset named by its directory or its id (under ``cache/datasets``);
    exits 2 on a missing, corrupt or other task's dataset."""
    from minibehavior_abil.data.demos import CorruptDatasetError, load_demos, verify_demos

    folder = Path(dataset)
    if folder.is_dir() and (folder / "manifest.json").is_file():
        try:
            did = str(json.loads((folder / "manifest.json").read_text())["dataset_id"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            fail(f"--dataset: unreadable manifest in {folder}: {exc}")
        root = folder
        for _ in did.split("/"):
            root = root.parent
    else:
        did, root = dataset, cache / "datasets"
    try:
        manifest = verify_demos(did, root)
        episodes = load_demos(did, root)
    except (FileNotFoundError, CorruptDatasetError, ValueError) as exc:
        fail(f"--dataset: {exc} (give a dataset directory, or an id under {cache / 'datasets'})")
    if manifest.get("task") != task:
        fail(f"--dataset: {did} holds demonstrations of {manifest.get('task')!r}, not of {task!r}")
    return episodes, manifest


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
KbFile = Annotated[
    Path | None,
    typer.Option(
        "--kb",
        help="A knowledge file to check, e.g. an edited copy of knowledge/<task>.yaml (the learner's "
        "knowledge; the demonstrations still come from the reference).",
    ),
]
DatasetOption = Annotated[
    str | None,
    typer.Option(
        help="Explain the demonstrations of this dataset (its directory, or its id under --cache/datasets) "
        "instead of fresh runs of the reference expert."
    ),
]
CacheRoot = Annotated[Path, typer.Option(help="Cache root whose datasets/ holds --dataset ids.")]


def _demonstrations(suite: str, task: str, variant: str | None, demos: int, dataset: str | None, cache: Path):
    """(spec, episodes, lines, pinned digest record or None): demonstrations of the reference expert, or of the
    named dataset (whose variant wins)."""
    from minibehavior_abil.spec.knowledge.reference import METADATA_KEY, reference_record

    spec, expert = _task_of_suite(suite, task, variant)
    if dataset is None:
        episodes = [expert(spec, s) for s in range(demos)]
        pinned = reference_record(spec.key)
        where = (
            f"{demos} demonstrations of the reference expert on {spec.key}/{spec.variant} (env seeds "
            f"0..{demos - 1}; reference knowledge: {pinned['file']}, sha256 {pinned['sha256'][:12]})"
        )
        return spec, episodes, [where], pinned
    episodes, manifest = _dataset_episodes(spec.key, dataset, cache)
    if manifest.get("variant") != spec.variant:
        spec, _ = _task_of_suite(suite, spec.key, str(manifest.get("variant")))
    recorded = manifest.get("metadata", {}).get(METADATA_KEY)
    lines = [
        f"{len(episodes)} demonstrations of dataset {manifest['dataset_id']} ({spec.key}/{spec.variant})"
    ]
    if not isinstance(recorded, dict):
        lines.append(
            "  the dataset does not record the knowledge base that made it (written before it was pinned)"
        )
        return spec, episodes, lines, None
    lines.append(f"  made with knowledge {recorded.get('file')}, sha256 {str(recorded.get('sha256'))[:12]}")
    if recorded.get("sha256") != reference_record(spec.key)["sha256"]:
        lines.append("  note: that is not the shipped knowledge base as it is now")
    return spec, episodes, lines, recorded


def check_knowledge(
    task: TaskName,
    variant: DemoVariant = None,
    demos: DemoCount = 20,
    perturb: PerturbKind = None,
    severity: Severity = 1,
    seed: PerturbSeed = 0,
    suite: SuiteName = "minibehavior",
    kb: KbFile = None,
    dataset: DatasetOption = None,
    cache: CacheRoot = CACHE,
) -> None:
    """Check a knowledge base against reference demonstrations: the abduction's fit and one diagnostic per kind
    of error.

    The demonstrations come from the reference expert (the shipped knowledge base) or from --dataset; the checked
    knowledge base is --kb FILE, the shipped one perturbed by --perturb, or the shipped one. The share explained
    at zero cost is 1.0 for a correct knowledge base, and no diagnostic flags it. Examples:
    `abil-bench check-knowledge installing_a_printer --kb my_printer.yaml`,
    `abil-bench check-knowledge making_tea --demos 20 --perturb drop_edge`,
    `abil-bench check-knowledge pickup_open --suite babyai`.
    """
    from minibehavior_abil.files import sha256_file
    from minibehavior_abil.learners.abil.kb_diagnostics import diagnose
    from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
    from minibehavior_abil.spec.errors import SpecError

    spec, episodes, source_lines, pinned = _demonstrations(suite, task, variant, demos, dataset, cache)
    checked, lines, _ = _kb_for(spec.key, perturb, severity, seed, kb)
    try:
        model = build_symbolic_model(checked, spec)
        diagnosis = diagnose(episodes, checked, spec)
    except SpecError as exc:
        fail(exc.format())
    for line in lines:
        typer.echo(line)
    for line in source_lines:
        typer.echo(line)
    if kb is not None and pinned is not None and sha256_file(kb) == pinned.get("sha256"):
        typer.echo(
            "  warning: these demonstrations were made with this very knowledge base (same sha256): where the "
            "expert follows it (Mini-BEHAVIOR's does), an error in it cannot show. Edit a copy and check the "
            "copy, or name a dataset made before the edit (--dataset)."
        )
    typer.echo(f"fit: {diagnosis.fit.summary()}")
    typer.echo("diagnostics (one per kind of error; 0 for a correct knowledge base):")
    for line in diagnosis.lines():
        typer.echo(line)
    for line in _operator_lines(episodes, model):
        typer.echo(line)
    flags = diagnosis.flags
    typer.echo(
        f"verdict: {'flagged by ' + ', '.join(flags) if flags else 'no diagnostic flags this knowledge base'}"
    )


WriteOut = Annotated[
    Path | None, typer.Option(help="Write the repaired knowledge base to this file (default: print only).")
]
MaxEdits = Annotated[int, typer.Option(help="At most this many edits, applied one after another.", min=1)]


def repair_knowledge(
    task: TaskName,
    kb: KbFile = None,
    write: WriteOut = None,
    variant: DemoVariant = None,
    demos: DemoCount = 20,
    max_edits: MaxEdits = 2,
    perturb: PerturbKind = None,
    severity: Severity = 1,
    seed: PerturbSeed = 0,
    suite: SuiteName = "minibehavior",
    dataset: DatasetOption = None,
    cache: CacheRoot = CACHE,
) -> None:
    """Propose the edits that make a knowledge base explain the reference demonstrations best.

    Searches single edits (the inverses of the perturbation kinds: removing or adding a guard atom, swapping two
    edges, retyping an argument, adding or dropping an edge), scores each by the diagnostics of
    `check-knowledge`, applies the best while it helps (at most --max-edits), and prints the change as a unified
    diff of the YAML data (both sides written by one YAML dumper, so comments are not kept). --write OUT writes
    the repaired file. Examples: `abil-bench repair-knowledge installing_a_printer --kb my_printer.yaml`,
    `abil-bench repair-knowledge laying_wood_floors --perturb drop_condition_atom --write fixed.yaml`.
    """
    from minibehavior_abil.learners.abil.repair import repair_knowledge as search
    from minibehavior_abil.spec.errors import SpecError

    spec, episodes, source_lines, _ = _demonstrations(suite, task, variant, demos, dataset, cache)
    checked, lines, data = _kb_for(spec.key, perturb, severity, seed, kb)
    if write is not None and write.exists() and write.is_dir():
        fail(f"--write: {write} is a directory; name a file")
    try:
        repair = search(checked, data, episodes, spec, max_edits=max_edits, path=kb)
    except SpecError as exc:
        fail(exc.format())
    for line in [*lines, *source_lines]:
        typer.echo(line)
    before = repair.before.flags
    typer.echo(f"before: {'flagged by ' + ', '.join(before) if before else 'no diagnostic flags it'}")
    for line in repair.before.lines():
        typer.echo(line)
    if not repair.changed:
        why = "nothing to repair" if not before else "no single edit lowers the diagnostics"
        typer.echo(f"no change proposed ({why}; {repair.tried} valid edits tried)")
        return
    for i, step in enumerate(repair.steps, 1):
        flags = step.diagnosis.flags
        typer.echo(f"edit {i} ({step.edit}): {step.description}")
        typer.echo(f"  after it: {'flagged by ' + ', '.join(flags) if flags else 'no diagnostic flags it'}")
    typer.echo(f"({repair.tried} valid edits tried)")
    name = kb.name if kb is not None else f"{spec.key}.yaml"
    typer.echo(repair.diff(name), nl=False)
    if write is not None:
        from minibehavior_abil.files import atomic_write_bytes

        try:
            atomic_write_bytes(write, repair.text.encode("utf-8"))
        except OSError as exc:
            fail(f"--write: cannot write {write}: {exc.strerror or exc}")
        typer.echo(f"wrote {write}")


def register(app: typer.Typer) -> None:
    """Add ``check-knowledge`` and ``repair-knowledge`` to the ``abil-bench`` app."""
    app.command("check-knowledge")(check_knowledge)
    app.command("repair-knowledge")(repair_knowledge)
