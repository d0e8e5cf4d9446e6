"""Section (a) of ``learner_speed.py``: exact abduction (Viterbi) against brute-force enumeration.

Time steps per CPU second of ``learners.abil.abduction.abduce`` and ``brute_force_abduce`` (the tests'
reference enumerator, ``tests/brute_force.py``) on the same problems, and their ratio: random small FSMs with
random cost tables; a real task's grounded FSM over a short horizon with no action evidence; and that task's
full expert demonstrations with the demonstrated actions as evidence. ``learner_speed.py`` documents the measurement and runs it (``--sections a``).
"""

from __future__ import annotations

import argparse
import importlib.util
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from minibehavior_abil import expert_episode, load_suite, load_task
from minibehavior_abil.learners.abil.abduction import (
    AbductionError,
    abduce,
    cost_from_probabilities,
    edge_allowed_from_actions,
)
from minibehavior_abil.learners.abil.fit import true_atoms
from minibehavior_abil.learners.abil.symbolic import SymbolicModel, build_symbolic_model
from minibehavior_abil.spec.knowledge.kb import load_knowledge

Problem = dict
BRUTE_FORCE = Path(__file__).resolve().parents[1] / "tests" / "brute_force.py"


def brute_force_solver() -> Callable:
    """``brute_force_abduce`` of ``tests/brute_force.py``, loaded from its file.

    Why from the tests: the enumerator is the reference the DP is checked against, test scaffolding the package
    does not ship; loading it by path leaves ``sys.path`` as it was.
    """
    spec = importlib.util.spec_from_file_location("brute_force", BRUTE_FORCE)
    if spec is None or spec.loader is None:
        raise FileNotFoundError(BRUTE_FORCE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.brute_force_abduce


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of section (a)."""
    parser.add_argument(
        "--abduction-task",
        nargs="*",
        default=["making_tea", "collect_misplaced_items"],
        help="tasks whose grounded FSM the abduction benchmark uses",
    )
    parser.add_argument("--abduction-demos", type=int, default=20, help="demonstrations per abduction task")
    parser.add_argument("--problems", type=int, default=100, help="random FSM problems")
    parser.add_argument("--states", type=int, default=5, help="states of each random FSM")
    parser.add_argument("--edges", type=int, default=8, help="edges of each random FSM")
    parser.add_argument(
        "--horizons", type=int, nargs="*", default=[4, 8, 12], help="steps of the random problems"
    )
    parser.add_argument("--horizon", type=int, default=8, help="steps of the real-FSM no-evidence problems")
    parser.add_argument("--noise", type=float, default=0.2, help="std of the noise on the true atoms")
    parser.add_argument(
        "--brute-limit", type=float, default=2e6, help="skip brute force beyond this many paths"
    )
    parser.add_argument("--min-seconds", type=float, default=1.0, help="minimum timing of the DP per set")


def random_problems(count: int, states: int, edges: int, horizon: int, seed: int) -> list[Problem]:
    """Random FSMs (no self-loops) with uniform costs; each edge allowed at each step with probability 0.7."""
    rng = np.random.default_rng(seed)
    pairs = [(a, b) for a in range(states) for b in range(states) if a != b]
    out = []
    for _ in range(count):
        chosen = [pairs[i] for i in rng.integers(len(pairs), size=edges)]
        out.append(
            {
                "cost": rng.random((horizon, states)),
                "edges": chosen,
                "edge_allowed": rng.random((horizon - 1, edges)) < 0.7,
                "initial": [0],
                "accepting": sorted({int(s) for s in rng.integers(states, size=2)}),
            }
        )
    return out


def demo_problems(
    model: SymbolicModel, episodes: Sequence, horizon: int | None, noise: float, seed: int
) -> list[Problem]:
    """Abduction problems from expert demonstrations: noisy true atoms as perception.

    ``horizon`` None: the full demonstration with the demonstrated actions as evidence (ABIL's problem).
    Otherwise: the first ``horizon`` states, every edge allowed at every step, any end state.
    """
    rng = np.random.default_rng(seed)
    edges = [tuple(e) for e in model.edges.tolist()]
    out = []
    for episode in episodes:
        probs = true_atoms(episode, model)
        if horizon is not None:
            probs = probs[:horizon]
        probs = np.clip(probs + rng.normal(0.0, noise, probs.shape), 0.0, 1.0)
        cost = cost_from_probabilities(probs, model.truth, np.ones_like(model.truth))
        if horizon is None:
            allowed = edge_allowed_from_actions(np.asarray(episode.actions), model.edge_actions)
            accepting = list(model.accepting)
        else:
            allowed = np.ones((len(probs) - 1, len(edges)), dtype=bool)
            accepting = list(range(model.num_states))
        out.append(
            {
                "cost": cost,
                "edges": edges,
                "edge_allowed": allowed,
                "initial": list(model.initial),
                "accepting": accepting,
            }
        )
    return out


def brute_force_nodes(problem: Problem) -> float:
    """Partial paths ``brute_force_abduce`` explores (its search-tree size), counted by a forward pass."""
    cost, allowed = np.asarray(problem["cost"]), np.asarray(problem["edge_allowed"], dtype=bool)
    edges = np.asarray(problem["edges"], dtype=np.int64).reshape(-1, 2)
    count = np.zeros(cost.shape[1])
    count[np.unique(problem["initial"])] = 1.0
    count[~np.isfinite(cost[0])] = 0.0
    total = count.sum()
    for t in range(len(cost) - 1):
        nxt = count.copy()  # staying
        live = allowed[t]
        np.add.at(nxt, edges[live, 1], count[edges[live, 0]])
        nxt[~np.isfinite(cost[t + 1])] = 0.0
        count = nxt
        total += count.sum()
    return float(total)


def _solve_all(solver: Callable, problems: Sequence[Problem]) -> list[float]:
    out = []
    for problem in problems:
        try:
            out.append(solver(**problem).total_cost)
        except AbductionError:
            out.append(float("inf"))
    return out


def steps_per_second(solver: Callable, problems: Sequence[Problem], min_seconds: float) -> tuple[float, list]:
    """Time steps (T per problem) solved per CPU second, repeating the set for at least ``min_seconds``."""
    steps = sum(len(p["cost"]) for p in problems)
    reps, start = 0, time.process_time()
    while True:
        costs = _solve_all(solver, problems)
        reps += 1
        elapsed = time.process_time() - start
        if elapsed >= min_seconds:
            return steps * reps / elapsed, costs


def abduction_rows(args: argparse.Namespace) -> list[tuple]:
    """(label, S, E, mean T, DP steps/s, brute steps/s or None, note) per problem set."""
    return [abduction_row(label, problems, args) for label, problems in problem_sets(args)]


def problem_sets(args: argparse.Namespace) -> list[tuple[str, list[Problem]]]:
    """(label, problems): the random FSMs at every horizon, then each task's short and full demonstrations."""
    sets = [
        (
            f"random FSMs x{args.problems}, {h} steps",
            random_problems(args.problems, args.states, args.edges, h, args.seed),
        )
        for h in args.horizons
    ]
    suite = load_suite("minibehavior")
    for key in args.abduction_task:
        spec = load_task(key)
        model = build_symbolic_model(load_knowledge(key), spec)
        episodes = [expert_episode(spec, seed) for seed in suite.demo_seeds(0, args.abduction_demos)]
        short = demo_problems(model, episodes, args.horizon, args.noise, args.seed)
        full = demo_problems(model, episodes, None, args.noise, args.seed)
        sets.append((f"{key}, first {args.horizon} steps, no evidence", short))
        sets.append((f"{key}, full demos, action evidence", full))
    return sets


def abduction_row(label: str, problems: list[Problem], args: argparse.Namespace) -> tuple:
    """Time the DP on ``problems`` and, unless it would explore too many paths, brute force too."""
    states = len(problems[0]["cost"][0])
    edges = len(problems[0]["edges"])
    mean_t = float(np.mean([len(p["cost"]) for p in problems]))
    dp_rate, dp_costs = steps_per_second(abduce, problems, args.min_seconds)
    nodes = max(brute_force_nodes(p) for p in problems)
    if nodes > args.brute_limit:
        return label, states, edges, mean_t, dp_rate, None, f"brute force skipped ({nodes:.1e} paths)"
    bf_rate, bf_costs = steps_per_second(brute_force_solver(), problems, 0.0)
    same = np.allclose(dp_costs, bf_costs, rtol=1e-9, atol=1e-9)
    note = f"max {nodes:.0f} paths; optima {'agree' if same else 'DIFFER'}"
    return label, states, edges, mean_t, dp_rate, bf_rate, note


def print_abduction(args: argparse.Namespace) -> None:
    """Section (a)."""
    print("(a) abduction: time steps per CPU second, exact DP vs brute-force enumeration (same problems)")
    rows = abduction_rows(args)
    print(
        f"{'problems':54s} {'S':>4s} {'E':>4s} {'T':>6s} {'DP steps/s':>11s} {'brute steps/s':>14s} "
        f"{'ratio':>8s}  note"
    )
    for label, s, e, t, dp, bf, note in rows:
        brute = f"{bf:14,.0f}" if bf is not None else f"{'-':>14s}"
        ratio = f"{dp / bf:8.1f}" if bf is not None else f"{'-':>8s}"
        print(f"{label:54s} {s:4d} {e:4d} {t:6.1f} {dp:11,.0f} {brute} {ratio}  {note}")
