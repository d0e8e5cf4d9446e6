"""Expert demonstrations per second per task, and the projected time for 1,000 demonstrations of each task.

A demonstration is what ``abil-bench demos`` stores: reset, the knowledge-driven expert rolled out to success
through ``env.step`` (observations, facts, privileged labels recorded: ``data.expert_episodes.expert_episode``).
Times are CPU seconds of this process (``time.process_time``). The target of issue 3: 15,000 demonstrations
(1,000 per task, base variants) in under 3 minutes on this 2-core machine, i.e. two worker processes.

    python benchmarks/demo_speed.py [--demos 100] [--tasks making_tea ...]
"""

from __future__ import annotations

import argparse
import time

from minibehavior_abil import expert_episode, load_task, task_keys

TARGET_SECONDS = 180.0
PER_TASK = 1000
WORKERS = 2


def demo_seconds(key: str, demos: int) -> tuple[float, float]:
    """CPU seconds per demonstration and mean episode length over seeds ``0..demos-1``."""
    spec = load_task(key)
    expert_episode(spec, 10**6)  # warm the caches (knowledge base, ground FSM)
    steps = 0
    start = time.process_time()
    for seed in range(demos):
        steps += len(expert_episode(spec, seed).actions)
    return (time.process_time() - start) / demos, steps / demos


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--demos", type=int, default=100, help="demonstrations per task")
    parser.add_argument("--tasks", nargs="*", help="task keys (default: all fifteen)")
    args = parser.parse_args()
    keys = args.tasks or task_keys()
    print(f"{'task':36s} {'demos/s':>8s} {'ms/demo':>8s} {'steps':>6s} {'1000 demos (s)':>15s}")
    total = 0.0
    for key in keys:
        seconds, steps = demo_seconds(key, args.demos)
        total += seconds * PER_TASK
        print(f"{key:36s} {1 / seconds:8.1f} {seconds * 1e3:8.2f} {steps:6.1f} {seconds * PER_TASK:15.1f}")
    print(
        f"\n{PER_TASK} demonstrations of each of {len(keys)} tasks: {total:.0f} CPU s in one process, "
        f"{total / WORKERS:.0f} s on {WORKERS} workers (target {TARGET_SECONDS:.0f} s for 15 tasks): "
        f"{'OK' if total / WORKERS * 15 / len(keys) < TARGET_SECONDS else 'TOO SLOW'}"
    )


if __name__ == "__main__":
    main()
