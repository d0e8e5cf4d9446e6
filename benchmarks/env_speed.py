"""Random-action steps per second and resets per second of every task, as ratios to minigrid.

The baseline, minigrid's ``MiniGrid-Empty-16x16-v0``, is measured in the same run, so the ratios hold on any
machine. Times are CPU seconds of this process (``time.process_time``), which a busy machine disturbs less
than wall time.

    python benchmarks/env_speed.py [--steps 20000] [--resets 300] [--tasks installing_a_printer ...]
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import minibehavior_abil  # noqa: F401  (registers the MiniBehavior ids)
from minibehavior_abil.env.registration import register_envs

BASELINE = "MiniGrid-Empty-16x16-v0"


def steps_per_second(env: gym.Env, steps: int, seed: int = 0) -> float:
    """Random actions (seeded) with resets at episode ends; CPU time only."""
    rng = np.random.default_rng(seed)
    actions = rng.integers(env.action_space.n, size=steps)
    env.reset(seed=seed)
    episode = 0
    start = time.process_time()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(int(action))
        if terminated or truncated:
            episode += 1
            env.reset(seed=seed + episode)
    return steps / (time.process_time() - start)


def reset_times(env: gym.Env, resets: int) -> list[float]:
    """CPU seconds of each of ``resets`` seeded resets."""
    out = []
    for seed in range(resets):
        start = time.process_time()
        env.reset(seed=seed)
        out.append(time.process_time() - start)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--steps", type=int, default=20000, help="random steps per env")
    parser.add_argument("--resets", type=int, default=300, help="resets per env")
    parser.add_argument("--ids", nargs="*", help="gym ids (default: every MiniBehavior id)")
    args = parser.parse_args()
    import minigrid  # noqa: F401  (registers the baseline)

    base = gym.make(BASELINE).unwrapped
    base_sps = steps_per_second(base, args.steps)
    base_reset = statistics.median(reset_times(base, args.resets))
    print(f"baseline {BASELINE}: {base_sps:,.0f} steps/s, median reset {base_reset * 1e3:.3f} ms (CPU)\n")
    print(f"{'id':48s} {'steps/s':>10s} {'ratio':>6s} {'reset ms':>9s} {'resets/s':>9s} {'ratio':>6s}")
    ratios = []
    for env_id in args.ids or register_envs():
        env = gym.make(env_id).unwrapped
        sps = steps_per_second(env, args.steps)
        times = reset_times(env, args.resets)
        median = statistics.median(times)
        ratios.append(sps / base_sps)
        print(
            f"{env_id:48s} {sps:10,.0f} {sps / base_sps:6.2f} {median * 1e3:9.3f} {1 / statistics.mean(times):9,.0f}"
            f" {base_reset / median:6.2f}"
        )
    print(f"\nsteps/s ratio to {BASELINE}: min {min(ratios):.2f}, median {statistics.median(ratios):.2f}")


if __name__ == "__main__":
    main()
