"""The knowledge perturbations of a run (the ``kb_robustness`` split): which jobs, and the record of each draw.

A split with ``perturbations`` trains every method that reads a knowledge base (its config has a
``kb_perturbation`` field: ABIL-BC, ABIL-DT, abil-oracle) once per kind x severity x learner seed, with the
learner seed as the perturbation seed, besides the unperturbed run; other methods (BC) run unperturbed only,
as the knowledge-free reference. A perturbation with no valid draw for a task is not run; the record
(:func:`perturbation_records`, written to ``<stem>-kb_perturbations.csv`` beside the leaderboard CSV by
:func:`write_perturbation_log`)
says, for every planned perturbation, what was applied or why it could not be.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import sys
from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

from minibehavior_abil.spec.split_plan import SplitPlan

LOG_COLUMNS = (
    "task",
    "perturbation",
    "kind",
    "severity",
    "seed",
    "status",
    "applied",
    "rejected_draws",
    "reason",
)


@lru_cache(maxsize=64)
def reads_knowledge(method: str) -> bool:
    """Whether ``method``'s config has a ``kb_perturbation`` field (it abduces and acts with a KB)."""
    from minibehavior_abil.learners import get_learner

    config_cls = get_learner(method).config_cls
    return any(f.name == "kb_perturbation" for f in dataclasses.fields(config_cls))


def planned_labels(task: str, plan: SplitPlan, seed: int) -> list[str]:
    """Every ``KIND:SEVERITY:SEED`` the split asks for on ``task`` with learner seed ``seed`` (valid or not)."""
    return [f"{kind}:{severity}:{seed}" for kind in plan.kinds for severity in plan.severities]


def applicable(task: str, label: str) -> bool:
    """Whether the perturbation has a valid draw for ``task``'s KB (cached)."""
    from minibehavior_abil.spec.perturb.apply import PerturbationError, try_perturbation

    return not isinstance(try_perturbation(task, label), PerturbationError)


def perturbation_records(planned: Iterable[tuple[str, str]]) -> list[dict[str, str]]:
    """One record per distinct ``(task, label)``: applied operations, or why no valid draw exists."""
    from minibehavior_abil.spec.perturb.apply import PerturbationError, try_perturbation
    from minibehavior_abil.spec.perturb.kinds import Perturbation

    out = []
    for task, label in sorted(set(planned)):
        result, parsed = try_perturbation(task, label), Perturbation.parse(label)
        common = {
            "task": task,
            "perturbation": label,
            "kind": parsed.kind,
            "severity": str(parsed.severity),
            "seed": str(parsed.seed),
        }
        if isinstance(result, PerturbationError):
            reasons = "; ".join(f"{what}: {why}" for what, why in result.rejected[:3])
            out.append(
                {
                    **common,
                    "status": "impossible",
                    "applied": "",
                    "rejected_draws": str(len(result.rejected)),
                    "reason": f"{result} ({reasons})" if reasons else str(result),
                }
            )
        else:
            out.append(
                {
                    **common,
                    "status": "applied",
                    "applied": " | ".join(result.applied),
                    "rejected_draws": str(len(result.rejected)),
                    "reason": "",
                }
            )
    return out


def write_perturbation_log(path: str | Path, planned: Iterable[tuple[str, str]]) -> Path | None:
    """Merge the record of the planned perturbations into ``path`` (atomically); None if there are none.

    Records of earlier runs into the same leaderboard (other seeds or methods, upserted into the same CSV) are
    kept; a ``(task, perturbation)`` planned again replaces its record."""
    records = perturbation_records(planned)
    if not records:
        return None
    from minibehavior_abil.files import atomic_write_bytes

    merged = {(r["task"], r["perturbation"]): r for r in _read_records(Path(path))}
    merged.update({(r["task"], r["perturbation"]): r for r in records})
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=LOG_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(merged[key] for key in sorted(merged))
    atomic_write_bytes(Path(path), buffer.getvalue().encode("utf-8"))
    return Path(path)


def _read_records(path: Path) -> list[dict[str, str]]:
    """The records already in ``path`` (none if it does not exist or has other columns)."""
    if not path.is_file():
        return []
    with path.open(newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        if tuple(reader.fieldnames or ()) != LOG_COLUMNS:
            return []
        return list(reader)


def applicability_table(
    tasks: Iterable[str], kinds: Iterable[str], severities: Iterable[int], seeds: int
) -> str:
    """Markdown: per task and kind, how many of ``seeds`` perturbation seeds have a valid draw, per severity."""
    kinds, severities = list(kinds), list(severities)
    lines = ["| task | " + " | ".join(kinds) + " |", "|" + "---|" * (len(kinds) + 1)]
    for task in tasks:
        cells = []
        for kind in kinds:
            counts = [
                sum(applicable(task, f"{kind}:{sev}:{seed}") for seed in range(seeds)) for sev in severities
            ]
            cells.append(" / ".join(str(c) for c in counts))
        lines.append(f"| {task} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the applicability of every kind on every task of a suite's domain (severities 1 and 2,
    seeds 0..2): ``python -m minibehavior_abil.runner.perturbations [SUITE]`` (default ``minibehavior``)."""
    from minibehavior_abil.domains import suite_domain
    from minibehavior_abil.spec.perturb.kinds import load_kinds
    from minibehavior_abil.spec.suite import load_suite

    args = sys.argv[1:] if argv is None else argv
    tasks = suite_domain(load_suite(args[0] if args else "minibehavior")).tasks.task_keys()
    print(applicability_table(tasks, sorted(load_kinds().kinds), (1, 2), 3))


if __name__ == "__main__":
    main()
