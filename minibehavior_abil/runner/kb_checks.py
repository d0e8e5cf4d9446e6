"""Measure the knowledge diagnostics and the repair over the perturbations a suite's tasks admit (no training).

For every task of a suite's domain, every kind of ``knowledge/_perturbations.yaml``, severities 1 and 2 and
seeds 0..2, the perturbed knowledge base (when a valid draw exists) is diagnosed on N demonstrations of the
reference expert (:func:`~minibehavior_abil.learners.abil.kb_diagnostics.diagnose`) and repaired from them
(:func:`~minibehavior_abil.learners.abil.repair.repair_knowledge`); the repair *recovers* the perturbation when
the repaired knowledge base grounds to the reference's FSMs on every variant (``grounded_signature``). The
reference knowledge base of every task is diagnosed too (it must not be flagged). Command::

    python -m minibehavior_abil.runner.kb_checks [SUITE] [--demos N] [--tasks a,b] [--out FILE.csv]

prints the per-kind summary (markdown: draws, tasks flagged, flagged draws whose repair no diagnostic flags any
more, draws recovered) and writes one row per draw to ``--out``. With ``--robustness CSV``
(a committed robustness leaderboard) it also prints the correlation, over perturbed runs, between a run's
perturbation being flagged and the success it lost (unperturbed minus perturbed, paired by task and seed).
"""

from __future__ import annotations

import argparse
import csv
import math
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

COSTLY = ("unexplained", "priority", "slack_guard")
"""The diagnostics that see a change in what the agent would do; ``dead_edge`` sees an edge that never applies,
which changes nothing unless the demonstrations need it (and then ``unexplained`` sees it)."""
COLUMNS = (
    "task",
    "perturbation",
    "kind",
    "severity",
    "seed",
    "applied",
    "flags",
    "unexplained",
    "priority",
    "slack_guard",
    "dead_edge",
    "repair",
    "flags_after_repair",
    "recovered",
)


def check_task(
    task: str, suite: str, demos: int, kinds: Sequence[str], severities: Sequence[int], seeds: int
):
    """Rows for one task (see the module docstring); the first row is the reference (``perturbation`` none)."""
    import yaml

    from minibehavior_abil.domains import suite_domain
    from minibehavior_abil.learners.abil.kb_diagnostics import diagnose
    from minibehavior_abil.learners.abil.repair import repair_knowledge
    from minibehavior_abil.spec.gym_ids import BASE
    from minibehavior_abil.spec.knowledge.kb import load_knowledge
    from minibehavior_abil.spec.perturb.apply import PerturbationError, grounded_signature, try_perturbation
    from minibehavior_abil.spec.suite import load_suite

    domain = suite_domain(load_suite(suite))
    spec = domain.tasks.load_task(task, BASE)
    episodes = [domain.expert_episode(spec, s) for s in range(demos)]
    reference = load_knowledge(task)
    target = grounded_signature(reference)
    rows = [_row(task, "none", "none", 0, 0, "", diagnose(episodes, reference, spec), None, None)]
    done: dict[str, tuple[Any, Any, bool]] = {}  # applied text -> (diagnosis, repair, recovered)
    for kind in kinds:
        for severity in severities:
            for seed in range(seeds):
                label = f"{kind}:{severity}:{seed}"
                result = try_perturbation(task, label)
                if isinstance(result, PerturbationError):
                    continue
                applied = " + ".join(result.applied)
                if applied not in done:
                    diagnosis = diagnose(episodes, result.kb, spec)
                    repair = repair_knowledge(result.kb, yaml.safe_load(result.text), episodes, spec)
                    done[applied] = (diagnosis, repair, grounded_signature(repair.kb) == target)
                diagnosis, repair, recovered = done[applied]
                rows.append(_row(task, label, kind, severity, seed, applied, diagnosis, repair, recovered))
    return rows


def _row(task, label, kind, severity, seed, applied, diagnosis, repair, recovered) -> dict[str, str]:
    row = {
        "task": task,
        "perturbation": label,
        "kind": kind,
        "severity": str(severity),
        "seed": str(seed),
        "applied": applied,
        "flags": " ".join(diagnosis.flags),
        **{f.name: str(f.count) for f in diagnosis.findings},
        "repair": "" if repair is None else " + ".join(s.description for s in repair.steps),
        "flags_after_repair": "" if repair is None else " ".join(_after(repair)),
        "recovered": "" if recovered is None else str(int(recovered)),
    }
    return row


def _after(repair: Any) -> tuple[str, ...]:
    """The diagnostics that still flag the repaired knowledge base."""
    return repair.steps[-1].diagnosis.flags if repair.steps else repair.before.flags


def summary(rows: Sequence[dict[str, str]]) -> str:
    """Markdown: per kind and severity, draws (distinct), tasks, tasks flagged, and recovered draws."""
    cells: dict[tuple[str, str], dict[str, Any]] = defaultdict(
        lambda: {
            "draws": 0,
            "distinct": set(),
            "tasks": set(),
            "flagged_tasks": set(),
            "flagged": 0,
            "rec": 0,
            "cleared": 0,
        }
    )
    reference = [r for r in rows if r["perturbation"] == "none"]
    for r in rows:
        if r["perturbation"] == "none":
            continue
        cell = cells[(r["kind"], r["severity"])]
        cell["draws"] += 1
        cell["distinct"].add((r["task"], r["applied"]))
        cell["tasks"].add(r["task"])
        if r["flags"]:
            cell["flagged"] += 1
            cell["flagged_tasks"].add(r["task"])
        cell["rec"] += r["recovered"] == "1"
        cell["cleared"] += bool(r["flags"]) and not r["flags_after_repair"]
    lines = [
        "| kind | severity | draws (distinct) | tasks | tasks flagged | draws flagged | flagged draws the repair "
        "clears | draws recovered |",
        "|---|---|---|---|---|---|---|---|",
    ]
    total, recovered = 0, 0
    for (kind, severity), cell in sorted(cells.items()):
        total += cell["draws"]
        recovered += cell["rec"]
        lines.append(
            f"| {kind} | {severity} | {cell['draws']} ({len(cell['distinct'])}) | {len(cell['tasks'])} | "
            f"{len(cell['flagged_tasks'])} | {cell['flagged']} | {cell['cleared']} | {cell['rec']} |"
        )
    flagged_refs = [r["task"] for r in reference if r["flags"]]
    lines.append("")
    lines.append(
        f"Reference knowledge bases flagged: {len(flagged_refs)} of {len(reference)}"
        + (f" ({', '.join(f'{t}: {r}' for t, r in _ref_flags(reference))})" if flagged_refs else "")
    )
    if total:
        lines.append(f"Recovered by repair: {recovered} of {total} draws ({recovered / total:.2f})")
    for severity in sorted({r["severity"] for r in rows if r["perturbation"] != "none"}):
        some = [r for r in rows if r["perturbation"] != "none" and r["severity"] == severity]
        hit = [r for r in some if r["flags"]]
        won = sum(r["recovered"] == "1" for r in some)
        lines.append(
            f"Severity {severity}: recovered {won} of {len(some)} draws ({won / len(some):.2f}); of the "
            f"{len(hit)} flagged, {sum(r['recovered'] == '1' for r in hit)} recovered and "
            f"{sum(not r['flags_after_repair'] for r in hit)} no longer flagged after repair"
        )
    return "\n".join(lines)


def _ref_flags(reference: Sequence[dict[str, str]]) -> list[tuple[str, str]]:
    return [(r["task"], r["flags"]) for r in reference if r["flags"]]


def correlation(rows: Sequence[dict[str, str]], robustness: Path) -> str:
    """Markdown: per method, Pearson r between "flagged" (0/1) and the success lost, over the perturbed runs
    of a robustness leaderboard whose perturbations are in ``rows``; and r for the fit beside it."""
    flagged = {(r["task"], r["perturbation"]): bool(r["flags"]) for r in rows}
    costly = {(r["task"], r["perturbation"]): bool(set(r["flags"].split()) & set(COSTLY)) for r in rows}
    with robustness.open(newline="", encoding="utf-8") as handle:
        runs = list(csv.DictReader(handle))
    base = {
        (r["method"], r["task"], r["seed"]): float(r["success_rate"])
        for r in runs
        if r["perturbation"] == "none"
    }
    pairs: dict[str, list[tuple[float, float, float, float]]] = defaultdict(list)
    for r in runs:
        if r["perturbation"] == "none":
            continue
        label = f"{r['perturbation']}:{r['severity']}:{r['perturbation_seed']}"
        key = (r["method"], r["task"], r["seed"])
        if (r["task"], label) not in flagged or key not in base:
            continue
        loss = base[key] - float(r["success_rate"])
        fit = float(r.get("kb_fit_explained") or "nan")
        key2 = (r["task"], label)
        pairs[r["method"]].append((float(flagged[key2]), 1.0 - fit, loss, float(costly[key2])))
    lines = [
        "| method | perturbed runs | flagged (by unexplained, priority or slack_guard) | mean loss flagged / "
        "not | r(flagged, loss) | r(flagged by those three, loss) | r(1 - fit, loss) |",
        "|---|---|---|---|---|---|---|",
    ]
    for method, values in sorted(pairs.items()):
        flags = [v[0] for v in values]
        losses = [v[2] for v in values]
        yes = [v[2] for v in values if v[0]]
        no = [v[2] for v in values if not v[0]]
        lines.append(
            f"| {method} | {len(values)} | {int(sum(flags))} ({int(sum(v[3] for v in values))}) | "
            f"{_mean(yes):.2f} / {_mean(no):.2f} | {_pearson(flags, losses):.2f} | "
            f"{_pearson([v[3] for v in values], losses):.2f} | {_pearson([v[1] for v in values], losses):.2f} |"
        )
    return "\n".join(lines)


def _mean(values: Sequence[float]) -> float:
    return sum(values) / len(values) if values else math.nan


def _pearson(x: Sequence[float], y: Sequence[float]) -> float:
    import numpy as np

    if len(x) < 2 or np.std(x) == 0 or np.std(y) == 0:
        return math.nan
    return float(np.corrcoef(np.asarray(x, float), np.asarray(y, float))[0, 1])


def main(argv: list[str] | None = None) -> None:
    """The command line of the module docstring."""
    from minibehavior_abil.domains import suite_domain
    from minibehavior_abil.spec.perturb.kinds import load_kinds
    from minibehavior_abil.spec.suite import load_suite

    parser = argparse.ArgumentParser(prog="python -m minibehavior_abil.runner.kb_checks")
    parser.add_argument("suite", nargs="?", default="minibehavior")
    parser.add_argument("--demos", type=int, default=20)
    parser.add_argument("--tasks", default=None, help="comma-separated task keys (default: every task)")
    parser.add_argument("--severities", default="1,2")
    parser.add_argument("--out", type=Path, default=None, help="CSV of one row per draw")
    parser.add_argument("--robustness", type=Path, default=None, help="a robustness leaderboard CSV")
    parser.add_argument(
        "--from-csv", type=Path, default=None, help="summarise rows written by --out; no checks"
    )
    args = parser.parse_args(argv)
    if args.from_csv is not None:
        with args.from_csv.open(newline="", encoding="utf-8") as handle:
            read = list(csv.DictReader(handle))
        print(summary(read))
        if args.robustness is not None:
            print()
            print(correlation(read, args.robustness))
        return
    all_tasks = list(suite_domain(load_suite(args.suite)).tasks.task_keys())
    tasks = args.tasks.split(",") if args.tasks else all_tasks
    unknown = [t for t in tasks if t not in all_tasks]
    if unknown:
        parser.error(f"unknown task(s) {', '.join(unknown)} (valid choices: {', '.join(all_tasks)})")
    kinds = sorted(load_kinds().kinds)
    severities = [int(s) for s in args.severities.split(",")]
    rows: list[dict[str, str]] = []
    for task in tasks:
        rows.extend(check_task(task, args.suite, args.demos, kinds, severities, 3))
        print(f"checked {task}", flush=True)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        with args.out.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.DictWriter(handle, fieldnames=COLUMNS, lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
    print(summary(rows))
    if args.robustness is not None:
        print()
        print(correlation(rows, args.robustness))


if __name__ == "__main__":
    main()
