"""Synthetic leaderboard rows for the leaderboard tests: one valid row, and the rows behind the golden markdown."""

from __future__ import annotations

import math

from minibehavior_abil.reporting.rows import ResultRow

SUITE = "minibehavior"


def make_row(**overrides: object) -> ResultRow:
    """A valid row; keyword arguments replace fields."""
    values: dict[str, object] = {
        "suite": SUITE,
        "suite_version": 0,
        "preset": "default",
        "split": "basic",
        "task": "installing_a_printer",
        "task_version": 0,
        "train_variant": "base",
        "eval_variant": "base",
        "method": "bc",
        "learner_config_hash": "lc0",
        "seed": 0,
        "demos": 100,
        "episodes": 100,
        "success_rate": 0.9,
        "goal_fraction": 0.95,
        "mean_steps": 12.5,
        "seconds_per_episode": 0.02,
        "train_seconds": 30.0,
        "grounding_accuracy": math.nan,
        "config_hash": "cfg0",
        "code_hash": "code0",
        "package_version": "0.1.0",
        "git_commit": "abc1234",
        "date": "2026-01-01",
    }
    values.update(overrides)
    return ResultRow(**values)  # type: ignore[arg-type]


def golden_rows() -> list[ResultRow]:
    """Synthetic rows: two tasks x {basic, gen} x {bc, abil-bc, expert} x 2 seeds, compositional,
    data efficiency, one extra split, and a row of an older suite version (hidden)."""
    return [
        *_basic_and_gen_rows(),
        *_compositional_rows(),
        *_data_efficiency_rows(),
        make_row(split="distractor", eval_variant="gen", success_rate=0.5),
        make_row(suite_version=-1, success_rate=0.0),
        make_row(suite="other_suite", success_rate=0.0),
    ]


def _basic_and_gen_rows() -> list[ResultRow]:
    """Two tasks x {basic, gen} x {bc, abil-bc, expert} x 2 seeds; gen is harder, the expert always succeeds."""
    rows = []
    quality = {"bc": 0.6, "abil-bc": 0.7, "expert": 1.0}
    for task_index, task in enumerate(["installing_a_printer", "opening_packages"]):
        for split, variant, drop in [("basic", "base", 0.0), ("gen", "gen", 0.3)]:
            for method, base in quality.items():
                for seed in (0, 1):
                    success = 1.0 if method == "expert" else base + 0.1 * task_index - drop + 0.02 * seed
                    rows.append(_method_row(task, split, variant, method, seed, success))
    return rows


def _method_row(task: str, split: str, variant: str, method: str, seed: int, success: float) -> ResultRow:
    """One row of :func:`_basic_and_gen_rows`: timings, commit and date vary with the method and seed."""
    return make_row(
        split=split,
        task=task,
        eval_variant=variant,
        method=method,
        seed=seed,
        demos=0 if method == "expert" else 100,
        success_rate=round(success, 3),
        goal_fraction=round(min(1.0, success + 0.05), 3),
        seconds_per_episode=0.01 * (1 + seed) * (2 if method == "abil-bc" else 1),
        train_seconds=0.0 if method == "expert" else 60.0 + 10 * seed,
        grounding_accuracy=0.9 if method == "abil-bc" else math.nan,
        git_commit="abc1234" if seed == 0 else "def5678",
        date=f"2026-01-0{1 + seed}",
    )


def _compositional_rows() -> list[ResultRow]:
    """opening_packages trained on n1, evaluated on n1, base and n3; abil-bc 0.3 above bc."""
    rows = []
    for variant, success in [("n1", 0.95), ("base", 0.4), ("n3", 0.2)]:
        for method in ("bc", "abil-bc"):
            rows.append(
                make_row(
                    split="compositional",
                    task="opening_packages",
                    train_variant="n1",
                    eval_variant=variant,
                    method=method,
                    success_rate=success if method == "bc" else min(1.0, success + 0.3),
                )
            )
    return rows


def _data_efficiency_rows() -> list[ResultRow]:
    """Three demonstration counts x 2 seeds."""
    return [
        make_row(split="data_efficiency", demos=demos, seed=seed, success_rate=success - 0.05 * seed)
        for demos, success in [(10, 0.3), (50, 0.6), (100, 0.8)]
        for seed in (0, 1)
    ]
