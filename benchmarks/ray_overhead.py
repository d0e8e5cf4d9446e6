"""What ``--executor ray`` adds to each job, measured on a local two-node cluster in this run.

The cluster (``tests/ray_local_cluster.py``, test scaffolding the package does not ship) has a head with no
CPUs (it only coordinates, like the driver's machine of a real cluster) and one worker node with one CPU,
each a separate set of processes with its own temporary directory. Measured:

* joining the cluster and shipping the package (once per run);
* a cold worker (process start, runtime_env unpacking, importing torch and the package: once per worker);
* the round trip of an empty task on a warm worker, and the transfer of a checkpoint-sized result;
* end to end: the same jobs run in this process (the baseline) and one at a time through the cluster (which
  regenerates their demonstrations on the node and brings every artefact home); the difference per job is
  the per-job overhead, also printed as a ratio to the baseline.

    python benchmarks/ray_overhead.py --json benchmarks/ray_overhead.json

The JSON feeds ``benchmarks/suite_time.py --ray-overhead``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from minibehavior_abil import RunOptions, plan_jobs
from minibehavior_abil.runner.cluster import NODE_FAILURE_RETRIES, ray_session, remote_job, store_artefacts
from minibehavior_abil.runner.stages import run_job


def _load_local_cluster():
    """``local_cluster`` of ``tests/ray_local_cluster.py``, loaded from its file (it is not in the package)."""
    path = Path(__file__).resolve().parent.parent / "tests" / "ray_local_cluster.py"
    spec = importlib.util.spec_from_file_location("ray_local_cluster", path)
    if spec is None or spec.loader is None:
        raise FileNotFoundError(path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up while the class is made
    spec.loader.exec_module(module)
    return module.local_cluster


local_cluster = _load_local_cluster()


def probe_jobs(seeds: int, steps: int) -> list:
    """Small real jobs: bc on installing_a_printer (smoke preset budget), one per seed."""
    options = RunOptions(
        preset="smoke",
        tasks=("installing_a_printer",),
        methods=("bc",),
        seeds=tuple(range(seeds)),
        overrides=(("bc", "steps", steps),),
    )
    return plan_jobs(options)


def timed_local(job) -> float:
    """Wall seconds of ``job`` run in this process with a fresh cache (the baseline)."""
    with tempfile.TemporaryDirectory() as cache:
        start = time.perf_counter()
        run_job(job, cache)
        return time.perf_counter() - start


def timed_remote(task, job) -> float:
    """Wall seconds of ``job`` through the cluster as ``run_on_ray`` runs it, artefacts stored at home."""
    with tempfile.TemporaryDirectory() as cache:
        start = time.perf_counter()
        _, artefacts = ray_get(task.remote(job, {}))
        store_artefacts(Path(cache), artefacts)
        return time.perf_counter() - start


def ray_get(ref):
    import ray

    return ray.get(ref)


def task_timings(ray, options: dict, payload_bytes: int, repeats: int = 20) -> dict[str, float]:
    """Cold worker start, warm empty round trip and payload transfer on the worker node, in seconds."""

    def warm_up() -> int:
        import torch

        import minibehavior_abil.runner.jobs  # noqa: F401  (what a job imports first: the package and torch)

        return torch.get_num_threads()

    def empty() -> None:
        return None

    def payload(size: int) -> bytes:
        return bytes(size)

    start = time.perf_counter()
    ray.get(ray.remote(warm_up).options(num_cpus=1, **options).remote())
    cold = time.perf_counter() - start
    task, big = (ray.remote(f).options(num_cpus=1, **options) for f in (empty, payload))
    rounds = []
    for _ in range(repeats):
        start = time.perf_counter()
        ray.get(task.remote())
        rounds.append(time.perf_counter() - start)
    transfers = []
    for _ in range(max(3, repeats // 4)):
        start = time.perf_counter()
        ray.get(big.remote(payload_bytes))
        transfers.append(time.perf_counter() - start)
    round_trip = statistics.median(rounds)
    return {
        "cold_worker_seconds": cold,
        "task_round_trip_seconds": round_trip,
        "transfer_seconds": max(0.0, statistics.median(transfers) - round_trip),
    }


def measure(seeds: int, steps: int, payload_mb: float) -> dict[str, float]:
    """Every figure of the report (seconds unless named otherwise).

    Local and remote runs of each job alternate, so that the load of the machine (shared with other work)
    weighs on both alike; the first job runs once more beforehand on each side, uncounted (it pays the
    imports of the job's code, which the cold-start figure covers).
    """
    import ray
    import torch

    torch.set_num_threads(1)  # the baseline runs with one torch thread, like a worker
    jobs = probe_jobs(seeds, steps)
    with local_cluster(workers=1, head_cpus=0) as cluster:
        start = time.perf_counter()
        with ray_session(cluster.address, 1) as options:
            connect = time.perf_counter() - start
            timings = task_timings(ray, options, int(payload_mb * 2**20))
            task = ray.remote(remote_job).options(num_cpus=1, max_retries=NODE_FAILURE_RETRIES, **options)
            timed_remote(task, jobs[0])
            timed_local(jobs[0])
            pairs = [(timed_local(job), timed_remote(task, job)) for job in jobs]
    baseline, remote = [p[0] for p in pairs], [p[1] for p in pairs]
    return {
        "connect_and_ship_seconds": connect,
        **timings,
        "payload_mb": payload_mb,
        "baseline_job_seconds": statistics.median(baseline),
        "cluster_job_seconds": statistics.median(remote),
        "per_job_overhead_seconds": statistics.median(r - b for b, r in pairs),
        "jobs": len(jobs),
    }


def report(figures: dict[str, float]) -> str:
    """The printed table."""
    ratio = figures["cluster_job_seconds"] / figures["baseline_job_seconds"]
    return "\n".join(
        [
            f"baseline: {figures['jobs']} bc jobs run in this process: median {figures['baseline_job_seconds']:.2f} s per job",
            f"the same jobs through a 2-node local Ray cluster: median {figures['cluster_job_seconds']:.2f} s per job "
            f"(ratio {ratio:.2f})",
            f"  per-job overhead, warm worker (median): {figures['per_job_overhead_seconds']:+.2f} s",
            f"once per run: join and ship package:  {figures['connect_and_ship_seconds']:.2f} s",
            f"once per worker: cold start + import: {figures['cold_worker_seconds']:.2f} s",
            f"empty task round trip (warm):         {1000 * figures['task_round_trip_seconds']:.1f} ms",
            f"{figures['payload_mb']:.1f} MB result to the driver:       {1000 * figures['transfer_seconds']:.1f} ms",
        ]
    )


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seeds", type=int, default=10, help="probe jobs (one per seed)")
    parser.add_argument("--steps", type=int, default=50, help="bc optimisation steps per probe job")
    parser.add_argument("--payload-mb", type=float, default=2.0, help="size of a checkpoint-like result")
    parser.add_argument("--json", type=Path, help="also write the figures here (for suite_time.py)")
    args = parser.parse_args()
    figures = measure(args.seeds, args.steps, args.payload_mb)
    print(report(figures))
    if args.json:
        args.json.write_text(json.dumps(figures, indent=1, sort_keys=True) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
