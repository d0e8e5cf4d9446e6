"""Learner speed: exact abduction against brute force, training seconds and evaluation seconds per episode.

(a) Abduction time steps per second of ``learners.abil.abduction.abduce`` (Viterbi) and ``brute_force_abduce``
    (enumeration) on the same problems, and their ratio, measured in the same run: random small FSMs with random
    cost tables; a real task's grounded FSM over a short horizon with no action evidence (every edge may fire at
    every step, any end state); and that task's full expert demonstrations with the demonstrated actions as
    evidence (the problem ABIL solves in training). Costs are the squared distance of noisy true atoms to each
    state's truth assignment. Brute force is skipped where it would explore more than ``--brute-limit``
    partial paths (counted beforehand).
(b) Training seconds per method and task on ``--demos`` expert demonstrations (default configs: trained to
    convergence, epochs with early stopping), for every ``--demos`` count given (e.g. 100 and 1000).
(c) Evaluation seconds per episode per method (and the expert) on the suite's evaluation seeds: as
    ``evaluate`` runs them (episodes in lockstep for policies with ``act_many``) and one episode at a time
    (``ms/step`` is of the latter), beside the paper's 1.5 s (BC) to 3.0 s (ABIL-DT) per evaluation and this
    repo's target of 0.05 s per episode (``OK`` when both ways meet it).

(d) Training throughput: samples per CPU second of today's training loop against the reference loop of the
    code before issue 8 (batch 64, default AdamW, features built every step; kept in ``throughput.py``), for BC,
    an ABIL operator head and ABIL perception on the same data, and their ratio (target: >= 5x).
(e) FLOP rate: each network's achieved GFLOP/s in training (BC, DT, ABIL perception with ABIL-BC's and with
    ABIL-DT's config, the ABIL-BC and ABIL-DT operator heads; forward and backward FLOPs counted by torch's
    ``FlopCounterMode``, ``flop_rate.py``) beside a plain fp32 and bf16 matmul measured in the same run, and
    the ratio achieved / fp32 matmul, against matmuls timed just before and after each fit (issue 29's target
    for the DT: >= 0.5). ``--quick`` runs only (e), small
    (under a minute), as the tests do.

Times are CPU seconds of this process (``time.process_time``) with one torch thread.

    python benchmarks/learner_speed.py [--demos 100 1000] [--tasks installing_a_printer opening_packages]
        [--methods bc dt abil-bc abil-dt] [--episodes 20] [--abduction-task making_tea ...] [--horizons 4 8 12]
        [--sections a b d e] [--throughput-task making_tea --throughput-demos 100 --throughput-seconds 5]
        [--flops-steps 100 --flops-repeats 3] [--quick]
"""

from __future__ import annotations

import argparse
import time

import abduction_speed
import flop_rate
import pandas as pd
import torch
from throughput import throughput_rows

from minibehavior_abil import evaluate, expert_episode, get_learner, load_suite, load_task, make_config

PAPER_SECONDS = {"bc": 1.5, "abil-dt": 3.0}
"""The paper's reported seconds per evaluation (BC fastest, ABIL-DT slowest)."""
TARGET_SECONDS = 0.05
"""Target here: evaluation seconds per episode, every method, this CPU."""


# ------------------------------------------------------------------------------------------- (b), (c) learners
class OneAtATime:
    """Hides a policy's ``act_many``, so :func:`evaluate` runs its episodes one after another."""

    def __init__(self, policy) -> None:
        self.policy = policy
        if hasattr(policy, "bind"):
            self.bind = policy.bind

    def reset(self, task=None) -> None:
        self.policy.reset(task)

    def act(self, obs, info=None) -> int:
        return self.policy.act(obs, info)


def learner_rows(args: argparse.Namespace) -> list[tuple]:
    """(task, demos, method, train s, eval s/episode lockstep, one at a time, success, mean steps) per run."""
    suite = load_suite("minibehavior")
    rows = []
    for key, demos in ((key, demos) for key in args.tasks for demos in args.demos):
        spec = load_task(key)
        start = time.process_time()
        episodes = [expert_episode(spec, seed) for seed in suite.demo_seeds(0, demos)]
        print(f"  {key}: {demos} demonstrations in {time.process_time() - start:.1f} s", flush=True)
        for method in [*args.methods, "expert"]:
            learner = get_learner(method)
            config = make_config(learner.config_cls, {}, args.seed)
            start = time.process_time()
            policy = learner.fit(episodes, config, task=spec)
            train = time.process_time() - start
            seeds = suite.eval_seeds(args.episodes)
            start = time.process_time()
            summary = evaluate(policy, spec, spec.variant, seeds)
            per_episode = (time.process_time() - start) / summary.episodes
            start = time.process_time()
            evaluate(OneAtATime(policy), spec, spec.variant, seeds)
            sequential = (time.process_time() - start) / summary.episodes
            rows.append(
                (key, demos, method, train, per_episode, sequential, summary.success_rate, summary.mean_steps)
            )
            print(
                f"  {key} {demos} {method}: trained in {train:.1f} s, {per_episode * 1e3:.1f} ms/episode "
                f"({sequential * 1e3:.1f} one at a time)",
                flush=True,
            )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--demos", type=int, nargs="*", default=[100], help="training demonstration counts")
    parser.add_argument(
        "--tasks",
        nargs="*",
        default=["installing_a_printer", "opening_packages"],
        help="tasks to train and evaluate on (base variants)",
    )
    parser.add_argument("--methods", nargs="*", default=["bc", "dt", "abil-bc", "abil-dt"])
    parser.add_argument("--episodes", type=int, default=20, help="evaluation episodes per method and task")
    parser.add_argument("--seed", type=int, default=0, help="learner seed")
    abduction_speed.add_arguments(parser)
    parser.add_argument(
        "--sections",
        nargs="*",
        choices=["a", "b", "d", "e"],
        help="a: abduction, b: training and evaluation (with c), d: training throughput, e: FLOP rate "
        "(default: all; with --quick: e)",
    )
    parser.add_argument("--costs-csv", help="also write (b)'s per-job costs here (input of suite_time.py)")
    parser.add_argument(
        "--throughput-task", default="making_tea", help="task of the throughput and FLOP-rate measurements"
    )
    parser.add_argument(
        "--throughput-demos", type=int, help="demonstrations they train on (default 100; with --quick: 20)"
    )
    parser.add_argument("--throughput-seconds", type=float, default=5.0, help="CPU seconds per measurement")
    parser.add_argument(
        "--flops-steps", type=int, help="(e): optimisation steps per network (default 100; with --quick: 10)"
    )
    parser.add_argument(
        "--flops-repeats", type=int, help="(e): timed fits per network, median (default 3; with --quick: 1)"
    )
    parser.add_argument("--quick", action="store_true", help="(e) only, with small budgets: under a minute")
    args = parser.parse_args()
    quick = args.quick
    args.sections = args.sections or (["e"] if quick else ["a", "b", "d", "e"])
    args.throughput_demos = args.throughput_demos or (20 if quick else 100)
    args.flops_steps = args.flops_steps or (10 if quick else 100)
    args.flops_repeats = args.flops_repeats or (1 if quick else 3)
    torch.set_num_threads(1)
    if "e" in args.sections:
        print_flop_rate(args)
    if "d" in args.sections:
        print_throughput(args)
    if "a" in args.sections:
        abduction_speed.print_abduction(args)
    if "b" in args.sections:
        print_learners(args)


def print_flop_rate(args: argparse.Namespace) -> None:
    """Section (e)."""
    spec = load_task(args.throughput_task)
    seeds = load_suite("minibehavior").demo_seeds(0, args.throughput_demos)
    episodes = [expert_episode(spec, seed) for seed in seeds]
    rounds, repeats = (3, 3) if args.quick else (5, 10)
    fp32 = flop_rate.matmul_gflops(torch.float32, repeats, rounds)
    bf16 = flop_rate.matmul_gflops(torch.bfloat16, repeats, rounds)
    size = flop_rate.MATMUL_SIZE
    print(
        f"(e) FLOP rate of training on {args.throughput_demos} demonstrations of {spec.key}: "
        f"{args.flops_steps} steps per network through its learner's training loop, forward + backward FLOPs "
        f"counted by FlopCounterMode, CPU seconds (median of {args.flops_repeats} fits, each between two fp32 "
        "matmul measurements), one torch thread"
    )
    print(
        f"fp32 matmul {size} x {size} @ {size} x {size}: {fp32:7.1f} GFLOP/s (median of {rounds} x {repeats})"
    )
    print(f"bf16 matmul {size} x {size} @ {size} x {size}: {bf16:7.1f} GFLOP/s ({bf16 / fp32:.2f}x fp32)")
    print(
        f"\n{'network':32s} {'batch':>5s} {'MFLOP/sample':>12s} {'ms/step':>8s} {'GFLOP/s':>8s} "
        f"{'fp32 matmul':>11s} {'/ fp32 matmul':>13s}"
    )

    def ceiling() -> float:  # one round: the baseline beside each timed fit
        return flop_rate.matmul_gflops(torch.float32, repeats, 1)

    for network in flop_rate.networks(episodes, spec, args.flops_steps):
        rate = flop_rate.measure(network, args.flops_repeats, ceiling)
        print(
            f"{rate.label:32s} {rate.batch_size:5d} {rate.flops / rate.samples / 1e6:12.3f} "
            f"{rate.seconds / rate.steps * 1e3:8.2f} {rate.gflops:8.2f} {rate.ceiling:11.1f} {rate.ratio:13.3f}",
            flush=True,
        )
    print()


def print_throughput(args: argparse.Namespace) -> None:
    """Section (d)."""
    spec = load_task(args.throughput_task)
    seeds = load_suite("minibehavior").demo_seeds(0, args.throughput_demos)
    episodes = [expert_episode(spec, seed) for seed in seeds]
    print(
        f"(d) training throughput on {args.throughput_demos} demonstrations of {spec.key}: samples per CPU "
        "second, one torch thread, reference loop vs today's (same run, same data)"
    )
    rows = throughput_rows(episodes, spec, args.throughput_seconds)
    print(f"{'network':28s} {'samples':>8s} {'reference/s':>12s} {'new/s':>10s} {'ratio':>6s}  target >= 5x")
    for label, size, reference, new in rows:
        ok = "OK" if new / reference >= 5 else "below"
        print(f"{label:28s} {size:8,d} {reference:12,.0f} {new:10,.0f} {new / reference:6.1f}  {ok}")
    print()


def print_learners(args: argparse.Namespace) -> None:
    """Sections (b) and (c)."""
    print(
        f"\n(b, c) training and evaluation ({args.demos} demos, {args.episodes} evaluation episodes, default "
        "configs, one torch thread)"
    )
    rows = learner_rows(args)
    print(
        f"\n{'task':24s} {'demos':>5s} {'method':8s} {'train s':>8s} {'eval s/ep':>10s} {'1-by-1 s/ep':>12s} "
        f"{'ms/step':>8s} {'success':>8s} {'steps':>6s} {'paper s/eval':>13s} {'target':>7s}"
    )
    for key, demos, method, train, per_episode, sequential, success, steps in rows:
        paper = f"{PAPER_SECONDS[method]:13.1f}" if method in PAPER_SECONDS else f"{'':13s}"
        ok = "OK" if max(per_episode, sequential) < TARGET_SECONDS else "SLOW"
        print(
            f"{key:24s} {demos:5d} {method:8s} {train:8.1f} {per_episode:10.4f} {sequential:12.4f} "
            f"{sequential / steps * 1e3:8.2f} {success:8.2f} {steps:6.1f} {paper} {ok:>7s}"
        )
    print(
        f"\npaper: {PAPER_SECONDS['bc']} s (BC) to {PAPER_SECONDS['abil-dt']} s (ABIL-DT) per evaluation; "
        f"target here: < {TARGET_SECONDS} s per episode for every method"
    )
    if args.costs_csv:
        columns = ["task", "demos", "method", "train_seconds", "eval_seconds_per_episode", "success_rate"]
        records = [(r[0], r[1], r[2], r[3], r[4], r[6]) for r in rows]
        pd.DataFrame(records, columns=columns).to_csv(args.costs_csv, index=False)


if __name__ == "__main__":
    main()
