"""Where the time of a suite run goes, and a measured extrapolation to another preset.

Reads a finished run's leaderboard CSV (training seconds and evaluation seconds per episode of every row) and
its wall time, measures the expert's demonstration cost per task in this process, and writes a markdown report:

    python benchmarks/suite_time.py --csv leaderboard/minibehavior-default.csv --wall-minutes 52.3 \\
        --preset default --extrapolate paper > benchmarks/suite_time.md

Training and evaluation seconds are summed over distinct runs (CPU-bound single-thread work, so their sum over
the worker count approximates the wall time); the demonstration share is measured here. The extrapolation
scales each share by the preset's budget: demonstrations by their count, training by the learners' optimisation
steps, evaluation by the episode count, everything by the number of seeds.

With ``--ray-overhead FILE`` (written by ``benchmarks/ray_overhead.py --json FILE``) it also gives the cost of
each kind of job in the target preset and that preset's wall time on 1, 4 and 16 nodes of this machine's size
(``--cores`` each) with ``--executor ray``: every job scheduled longest first onto the cluster's slots, paying
Ray's measured per-job overhead and regenerating its own demonstrations on its node, plus the once-per-run and
once-per-worker costs.
"""

from __future__ import annotations

import argparse
import heapq
import json
import time
from pathlib import Path

import pandas as pd

from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.learners import get_learner
from minibehavior_abil.spec.suite import load_suite
from minibehavior_abil.spec.task import load_task

STEP_FIELDS = ("steps", "perception_steps", "rounds")


def learner_work(method: str, overrides: dict) -> float:
    """Optimisation steps of one training run (ABIL: operator steps plus perception steps per round)."""
    config = get_learner(method).config_cls(**overrides)
    steps = float(getattr(config, "steps", 0))
    if hasattr(config, "perception_steps"):
        steps += config.perception_steps * config.rounds
    return steps


def demo_seconds(tasks: list[tuple[str, str]], probe: int = 20) -> dict[tuple[str, str], float]:
    """CPU seconds per expert demonstration of each (task, variant), over ``probe`` seeds."""
    out = {}
    for key, variant in tasks:
        spec = load_task(key, variant)
        start = time.process_time()
        for seed in range(probe):
            expert_episode(spec, 5_000_000 + seed)
        out[(key, variant)] = (time.process_time() - start) / probe
    return out


def shares(frame: pd.DataFrame, preset, per_demo: dict[tuple[str, str], float]) -> dict[str, float]:
    """CPU seconds of demonstrations, training and evaluation in the run."""
    trainings = frame.drop_duplicates(["task", "train_variant", "method", "seed"])
    train = float(trainings["train_seconds"].sum())
    evaluation = float((frame["seconds_per_episode"] * frame["episodes"]).sum())
    pairs = sorted(set(zip(trainings["task"], trainings["train_variant"], strict=True)))
    demos = sum(per_demo[p] * preset.demos * len(preset.seeds) for p in pairs)
    return {"demonstrations": demos, "training": train, "evaluation": evaluation}


def extrapolate(measured: dict[str, float], frame: pd.DataFrame, base, target) -> dict[str, float]:
    """Scale each share from the ``base`` preset's budget to the ``target`` preset's."""
    methods = sorted(frame["method"].unique())
    work = {
        name: sum(learner_work(m, preset.learners.get(m, {})) for m in methods) for name, preset in
        (("base", base), ("target", target))
    }  # fmt: skip
    seeds = len(target.seeds) / len(base.seeds)
    return {
        "demonstrations": measured["demonstrations"] * target.demos / base.demos * seeds,
        "training": measured["training"] * work["target"] / work["base"] * seeds,
        "evaluation": measured["evaluation"] * target.eval_episodes / base.eval_episodes * seeds,
    }


def job_costs(frame: pd.DataFrame, base, target, per_demo: dict[tuple[str, str], float]) -> pd.DataFrame:
    """Seconds of every job of the ``target`` preset (one row per task, train variant, method and seed).

    Each (task, train variant, method) keeps its measured training and evaluation seconds (mean over the
    measured seeds), scaled by the budget ratio as in :func:`extrapolate`; ``demos`` is one job's own
    demonstration cost (what a cluster node regenerates).
    """
    frame = frame.assign(eval_seconds=frame["seconds_per_episode"] * frame["episodes"])
    per_seed = frame.groupby(["task", "train_variant", "method", "seed"]).agg(
        train=("train_seconds", "first"), evaluation=("eval_seconds", "sum")
    )
    kinds = per_seed.groupby(["task", "train_variant", "method"]).mean().reset_index()
    work = {
        m: learner_work(m, target.learners.get(m, {})) / max(1.0, learner_work(m, base.learners.get(m, {})))
        for m in kinds["method"].unique()
    }  # fmt: skip
    kinds["train"] *= kinds["method"].map(work)
    kinds["evaluation"] *= target.eval_episodes / base.eval_episodes
    kinds["demos"] = [per_demo[(t, v)] * target.demos for t, v in zip(kinds["task"], kinds["train_variant"],
                                                                         strict=True)]  # fmt: skip
    jobs = kinds.merge(pd.DataFrame({"seed": list(target.seeds)}), how="cross")
    return jobs.assign(total=jobs["train"] + jobs["evaluation"] + jobs["demos"])


def makespan(durations: list[float], slots: int) -> float:
    """Wall time of ``durations`` scheduled longest first, each onto the slot that frees up first."""
    finish = [0.0] * slots
    for duration in sorted(durations, reverse=True):
        heapq.heappush(finish, heapq.heappop(finish) + duration)
    return max(finish)


def kind_table(jobs: pd.DataFrame, target: str) -> list[str]:
    """Markdown: the cost of each kind of job (per method) in the target preset."""
    lines = [
        f"| job kind (`{target}` preset) | jobs | training s | evaluation s | demonstrations s | total s, mean | "
        "total s, longest |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for method, group in jobs.groupby("method"):
        lines.append(
            f"| {method} | {len(group)} | {group['train'].mean():,.0f} | {group['evaluation'].mean():,.0f} | "
            f"{group['demos'].mean():,.1f} | {group['total'].mean():,.0f} | {group['total'].max():,.0f} |"
        )
    return lines


def node_table(jobs: pd.DataFrame, overhead: dict[str, float], cores: int) -> list[str]:
    """Markdown: wall time of the jobs on 1, 4 and 16 nodes of ``cores`` cores, locally and with Ray."""
    methods = jobs["method"].nunique()
    shared = (jobs["train"] + jobs["evaluation"] + jobs["demos"] / methods).tolist()  # one demo set per seed
    on_ray = (jobs["total"] + overhead["per_job_overhead_seconds"]).tolist()
    once = overhead["connect_and_ship_seconds"] + overhead["cold_worker_seconds"]
    lines = [
        "| nodes | cores | executor | CPU hours | wall hours | longest job, hours |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| 1 | {cores} | local pool | {sum(shared) / 3600:.2f} | {makespan(shared, cores) / 3600:.2f} | "
        f"{max(shared) / 3600:.2f} |",
    ]
    for nodes in (1, 4, 16):
        wall = once + makespan(on_ray, nodes * cores)
        lines.append(f"| {nodes} | {nodes * cores} | ray | {sum(on_ray) / 3600:.2f} | {wall / 3600:.2f} | "
                     f"{max(on_ray) / 3600:.2f} |")  # fmt: skip
    return lines


def bound_sentence(jobs: pd.DataFrame, overhead: dict[str, float], cores: int) -> str:
    """Where adding nodes stops helping: the longest single job."""
    longest = jobs.loc[jobs["total"].idxmax()]
    on_ray = (jobs["total"] + overhead["per_job_overhead_seconds"]).tolist()
    wall = makespan(on_ray, 16 * cores)
    return (
        f"On 16 nodes the wall time is {wall / max(on_ray):.1f} times the longest single job ({longest['method']} "
        f"on {longest['task']}/{longest['train_variant']}, {longest['total'] / 60:.0f} minutes): past that, more "
        "nodes cannot help; splitting a job (its evaluations as separate tasks) would. The per-kind totals "
        "scale each method by its own budget ratio, so they differ slightly from the aggregate scaling above."
    )


def cluster_section(jobs: pd.DataFrame, overhead: dict[str, float], target: str, cores: int) -> list[str]:
    """The markdown section on running the target preset on a Ray cluster."""
    ratio = overhead["cluster_job_seconds"] / overhead["baseline_job_seconds"]
    return [
        f"## The `{target}` preset on a cluster", "",
        f"{len(jobs)} jobs. Cost of each kind of job, extrapolated from the measured run as above (seconds of one "
        "worker; demonstrations: one job's own set):", "", *kind_table(jobs, target), "",
        "Ray's overheads, measured by `python benchmarks/ray_overhead.py --json benchmarks/ray_overhead.json` on "
        "a local two-node `ray.cluster_utils.Cluster` (head without CPUs, one worker node; small bc jobs run "
        "alternately in the driver and on the worker node):", "",
        f"* per job: {overhead['per_job_overhead_seconds']:+.2f} s (median over {overhead['jobs']} jobs of "
        f"{overhead['baseline_job_seconds']:.2f} s, ratio {ratio:.2f}); of it, an empty task's round trip is "
        f"{1000 * overhead['task_round_trip_seconds']:.1f} ms and bringing a {overhead['payload_mb']:.0f} MB "
        f"checkpoint home {1000 * overhead['transfer_seconds']:.0f} ms;",
        f"* once per worker process: {overhead['cold_worker_seconds']:.1f} s (start, unpack the shipped package, "
        "import torch and the package);",
        f"* once per run: {overhead['connect_and_ship_seconds']:.2f} s to join the cluster and ship the package.",
        "", f"Wall time on nodes of this machine's size ({cores} cores, one job per core), jobs scheduled longest "
        "first. On Ray every job regenerates its demonstrations on its node (the local pool shares one set per "
        "task, variant and seed between the methods), which is the main extra CPU:", "",
        *node_table(jobs, overhead, cores), "",
        bound_sentence(jobs, overhead, cores), "",
    ]  # fmt: skip


def report(
    csv: str,
    wall_minutes: float,
    preset: str,
    target: str,
    workers: int,
    methods: list[str],
    overhead: dict[str, float] | None = None,
    cores: int = 2,
) -> str:
    """The markdown report (with the cluster section when ``overhead`` figures are given)."""
    suite = load_suite("minibehavior")
    frame = pd.read_csv(csv)
    frame = frame[frame["method"].isin(methods or suite.methods)]
    base, other = suite.preset(preset), suite.preset(target)
    trainings = frame.drop_duplicates(["task", "train_variant"])
    per_demo = demo_seconds(sorted(set(zip(trainings["task"], trainings["train_variant"], strict=True))))
    measured = shares(frame, base, per_demo)
    projected = extrapolate(measured, frame, base, other)
    total, total_p = sum(measured.values()), sum(projected.values())
    lines = [
        "# Suite time", "",
        f"Measured: `abil-bench run --suite minibehavior --preset {preset} --jobs {workers}` on this project's "
        f"2-core machine: **{wall_minutes:.1f} minutes** of wall time for {len(frame)} rows "
        f"({frame.drop_duplicates(['task', 'train_variant', 'method', 'seed']).shape[0]} training runs). "
        "Generated by `benchmarks/suite_time.py`.", "",
        "| share | CPU seconds (measured) | % | CPU seconds (" + target + " preset, extrapolated) | % |",
        "| --- | --- | --- | --- | --- |",
    ]  # fmt: skip
    for name in measured:
        lines.append(f"| {name} | {measured[name]:,.0f} | {100 * measured[name] / total:.0f} | "
                     f"{projected[name]:,.0f} | {100 * projected[name] / total_p:.0f} |")  # fmt: skip
    lines += [
        f"| total | {total:,.0f} | 100 | {total_p:,.0f} | 100 |", "",
        f"Extrapolated wall time of the `{target}` preset on {workers} workers: about "
        f"**{total_p / workers / 3600:.1f} hours** (the measured run's CPU total over {workers} workers is "
        f"{total / workers / 60:.0f} minutes against {wall_minutes:.0f} measured: runs reused from the cache count "
        "in the rows but not in the wall time, and contention from other work inflates both).", "",
    ]  # fmt: skip
    if overhead is not None:
        lines += cluster_section(job_costs(frame, base, other, per_demo), overhead, target, cores)
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--csv", default="leaderboard/minibehavior-default.csv")
    parser.add_argument("--wall-minutes", type=float, required=True, help="measured wall time of the run")
    parser.add_argument("--preset", default="default", help="the preset the run used")
    parser.add_argument("--extrapolate", default="paper", help="the preset to extrapolate to")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--methods", nargs="*", help="rows to count (default: the suite's methods)")
    parser.add_argument("--ray-overhead", help="JSON of benchmarks/ray_overhead.py: add the cluster section")
    parser.add_argument("--cores", type=int, default=2, help="cores of one cluster node")
    args = parser.parse_args()
    overhead = json.loads(Path(args.ray_overhead).read_text(encoding="utf-8")) if args.ray_overhead else None
    print(report(args.csv, args.wall_minutes, args.preset, args.extrapolate, args.workers, args.methods,
                 overhead, args.cores))  # fmt: skip


if __name__ == "__main__":
    main()
