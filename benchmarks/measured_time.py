"""Where a run's time went: measured training and evaluation seconds of a leaderboard CSV, per method and size.

Reads the rows ``abil-bench run`` wrote (``train_seconds`` is the wall clock of one training,
``seconds_per_episode`` x ``episodes`` the evaluation of one variant) and sums them per method and number of
demonstrations. A training appears in one row per evaluated split; it is counted once (same task, training
variant, method, seed, demonstrations, learner config, commit and knowledge perturbation), and so is an
evaluation shared by two splits (same training and evaluation variant). Diagnostic methods (``expert``, ``abil-oracle``) are listed apart.
Rows written since CPU time was recorded (``train_cpu_seconds``, ``eval_cpu_seconds``: process time of the
worker) also give the CPU seconds and their ratio to the wall seconds: about 1 on a quiet machine with one
torch thread per job, lower when the workers waited for a core (a loaded machine), so the line says how loaded
the machine was. The tables in ``benchmarks/suite_time.md`` ("Measured: ...") come from this script:

    python benchmarks/measured_time.py leaderboard/minibehavior.csv --workers 2
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from minibehavior_abil.reporting.timing import TRAINING_COLUMNS

TRAINING = list(TRAINING_COLUMNS)
"""The columns that identify one training (with its knowledge perturbation): its rows share ``train_seconds``."""
METHODS = ("bc", "dt", "abil-bc", "abil-dt")
HEADER = [
    "| method | demos | trainings | training s (sum) | min | max | mean | evaluation s | share |",
    "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
]


def read_rows(paths: list[str]) -> pd.DataFrame:
    """The rows of every CSV; a missing file or column exits with one line naming it."""
    frames = []
    for path in paths:
        try:
            frame = pd.read_csv(path, dtype={"git_commit": str, "learner_config_hash": str})
        except (OSError, pd.errors.ParserError) as exc:
            sys.exit(f"measured_time: {path}: cannot read a leaderboard CSV ({exc})")
        needed = {*TRAINING, "eval_variant", "train_seconds", "seconds_per_episode", "episodes"}
        if missing := sorted(needed - set(frame.columns)):
            sys.exit(
                f"measured_time: {path}: missing column(s) {', '.join(missing)} (a leaderboard CSV has them)"
            )
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def per_size(rows: pd.DataFrame) -> pd.DataFrame:
    """One row per (method, demos): trainings, training seconds (sum, min, max, mean), evaluation seconds."""
    trainings = rows.drop_duplicates(TRAINING)
    evaluations = rows.drop_duplicates([*TRAINING, "eval_variant"])
    evaluation = (evaluations["seconds_per_episode"] * evaluations["episodes"]).groupby(
        [evaluations["method"], evaluations["demos"]]
    )
    table = trainings.groupby(["method", "demos"])["train_seconds"].agg(
        ["count", "sum", "min", "max", "mean"]
    )
    table["evaluation"] = evaluation.sum()
    return table.reset_index()


def _method_order(method: str) -> tuple[int, str]:
    return (METHODS.index(method) if method in METHODS else len(METHODS), method)


def report(rows: pd.DataFrame, workers: int) -> str:
    """The markdown tables: per method and size, then the totals and the wall time they imply."""
    table = per_size(rows)
    table = table.iloc[
        sorted(range(len(table)), key=lambda i: (_method_order(table.method[i]), table.demos[i]))
    ]
    total = float(table["sum"].sum() + table["evaluation"].sum())
    lines = list(HEADER)
    for row in table.itertuples():
        share = (row.sum + row.evaluation) / total if total else 0.0
        lines.append(
            f"| {row.method} | {row.demos} | {row.count} | {row.sum:,.0f} | {row.min:.0f} | {row.max:.0f} "
            f"| {row.mean:.0f} | {row.evaluation:,.0f} | {share:.0%} |"
        )
    commits = ", ".join(sorted(rows["git_commit"].astype(str).unique()))
    lines += [
        f"| **total** | | {table['count'].sum()} | **{table['sum'].sum():,.0f}** | | | "
        f"| **{table['evaluation'].sum():,.0f}** | |",
        "",
        f"{total:,.0f} s of training and evaluation ({total / 3600:.1f} h), about {total / workers / 60:.0f} "
        f"minutes on {workers} worker(s) if the jobs packed perfectly; rows from commit(s) {commits}.",
        "",
        cpu_line(rows),
    ]
    return "\n".join(lines)


def cpu_line(rows: pd.DataFrame) -> str:
    """CPU seconds of the trainings and evaluations that recorded them, against their wall seconds."""
    trainings = rows.drop_duplicates(TRAINING)
    evaluations = rows.drop_duplicates([*TRAINING, "eval_variant"])
    if "train_cpu_seconds" not in rows.columns:
        return (
            "No row records CPU seconds (written before they were recorded): the seconds above are wall time."
        )
    trained = trainings[trainings["train_cpu_seconds"].notna()]
    evaluated = evaluations[evaluations["eval_cpu_seconds"].notna()]
    cpu = float(trained["train_cpu_seconds"].sum() + evaluated["eval_cpu_seconds"].sum())
    wall = float(
        trained["train_seconds"].sum() + (evaluated["seconds_per_episode"] * evaluated["episodes"]).sum()
    )
    if not wall:
        return "No row records CPU seconds: the seconds above are wall time."
    return (
        f"CPU time, recorded by {len(trained)} of {len(trainings)} trainings and {len(evaluated)} of "
        f"{len(evaluations)} evaluations: {cpu:,.0f} s against {wall:,.0f} s of wall time for the same work "
        f"(CPU / wall {cpu / wall:.2f}: about 1 on a quiet machine, lower when jobs waited for a core)."
    )


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("csv", nargs="+", help="leaderboard CSV(s) written by abil-bench run")
    parser.add_argument("--workers", type=int, default=2, help="parallel jobs the run used (--jobs)")
    args = parser.parse_args()
    if args.workers < 1:
        parser.error("--workers must be at least 1")
    print(report(read_rows(args.csv), args.workers))


if __name__ == "__main__":
    main()
