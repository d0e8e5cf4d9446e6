"""How long a preset takes: its planned jobs priced with measured per-job costs, broken down per method.

Per-job costs come from a CSV of measured training runs (``task, demos, method, train_seconds,
eval_seconds_per_episode``; e.g. written by ``benchmarks/learner_speed.py --costs-csv``, or by hand from
``abil-bench train`` / ``eval``). The preset's jobs are planned exactly as ``abil-bench run`` plans them
(:func:`minibehavior_abil.runner.plan.plan_jobs`); each is priced by the measurement of its (method, task, demos),
else the mean over the measured tasks of that (method, demos), with training time scaled linearly in the
number of demonstrations from the nearest measured count when that count was not measured. Demonstration
generation is measured here per task. Jobs are CPU-bound and single-threaded, so the wall time is the total
over the worker count.

    python benchmarks/suite_time.py --costs costs.csv --preset paper --workers 2 > benchmarks/suite_time.md
"""

from __future__ import annotations

import argparse
import math
import time
from collections import defaultdict

import pandas as pd

from minibehavior_abil import RunOptions, expert_episode, load_task, plan_jobs


def demo_seconds(pairs: set[tuple[str, str]], probe: int = 10) -> dict[tuple[str, str], float]:
    """CPU seconds per expert demonstration of each (task, variant), over ``probe`` seeds."""
    out = {}
    for key, variant in sorted(pairs):
        spec = load_task(key, variant)
        start = time.process_time()
        for seed in range(probe):
            expert_episode(spec, 5_000_000 + seed)
        out[(key, variant)] = (time.process_time() - start) / probe
    return out


def train_cost(costs: pd.DataFrame, method: str, task: str, demos: int) -> float:
    """Measured training seconds of (method, task, demos), or its estimate (see the module docstring)."""
    rows = costs.loc[costs["method"] == method]
    if rows.empty:
        return math.nan  # not measured: the report says so
    exact = rows.loc[(rows["task"] == task) & (rows["demos"] == demos), "train_seconds"]
    if len(exact):
        return float(exact.mean())
    by_demos = rows.groupby("demos")["train_seconds"].mean()
    nearest = min(by_demos.index, key=lambda d: abs(d - demos))
    return float(by_demos[nearest]) * demos / nearest


def eval_cost(costs: pd.DataFrame, method: str) -> float:
    """Mean measured evaluation seconds per episode of ``method``."""
    rows = costs.loc[costs["method"] == method, "eval_seconds_per_episode"]
    return float(rows.mean()) if len(rows) else math.nan


def breakdown(preset: str, costs: pd.DataFrame) -> tuple[dict[str, dict[str, float]], float]:
    """Per method: trainings, training and evaluation CPU seconds; plus demonstration CPU seconds."""
    jobs = plan_jobs(RunOptions(preset=preset))
    table: dict[str, dict[str, float]] = defaultdict(
        lambda: {"trainings": 0, "training": 0.0, "evaluation": 0.0}
    )
    datasets = set()
    for job in jobs:
        row = table[job.method]
        row["trainings"] += 1
        row["training"] += train_cost(costs, job.method, job.task, job.demos)
        evaluated = {target.variant for target in job.targets}  # a split sharing a variant reuses its result
        row["evaluation"] += len(evaluated) * job.eval_episodes * eval_cost(costs, job.method)
        datasets.add((job.task, job.train_variant, job.demos, job.seed))
    per_demo = demo_seconds({(task, variant) for task, variant, _, _ in datasets})
    demos = sum(per_demo[(task, variant)] * count for task, variant, count, _ in datasets)
    return dict(table), demos


HEADER = "| method | trainings | training CPU s | evaluation CPU s | total CPU s |"


def report(presets: list[str], costs_path: str, workers: int) -> str:
    """The markdown report."""
    costs = pd.read_csv(costs_path)
    source = f"`{costs_path}`, {len(costs)} measured training runs"
    lines = [
        "# Suite time",
        "",
        f"Estimated from measured per-job costs ({source}) by `benchmarks/suite_time.py`.",
        "",
    ]
    for preset in presets:
        table, demos = breakdown(preset, costs)
        lines += [f"## `{preset}` preset", "", HEADER, "| --- | ---: | ---: | ---: | ---: |"]
        total, missing = demos, []
        for method, row in sorted(table.items()):
            subtotal = row["training"] + row["evaluation"]
            if math.isnan(subtotal):
                missing.append(method)
            else:
                total += subtotal
            cells = [
                method,
                f"{row['trainings']:.0f}",
                f"{row['training']:,.0f}",
                f"{row['evaluation']:,.0f}",
            ]
            lines.append("| " + " | ".join([*cells, f"{subtotal:,.0f}"]) + " |")
        wall = f"Estimated wall time on {workers} workers: **{total / workers / 60:.0f} minutes**"
        wall += f", without {', '.join(missing)} (no measured cost)." if missing else "."
        lines += [
            f"| demonstrations | | | | {demos:,.0f} |",
            f"| **total** | | | | **{total:,.0f}** |",
            "",
            wall,
            "",
        ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--costs", required=True, help="CSV of measured per-job costs")
    parser.add_argument("--preset", nargs="*", default=["default", "paper"], help="presets to estimate")
    parser.add_argument("--workers", type=int, default=2, help="parallel jobs (--jobs)")
    args = parser.parse_args()
    print(report(args.preset, args.costs, args.workers))


if __name__ == "__main__":
    main()
