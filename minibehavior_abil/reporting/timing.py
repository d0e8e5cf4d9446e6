"""Measured seconds of one job from a leaderboard's rows: what ``abil-bench run`` estimates the rest of a run by.

A job trains once and evaluates once per variant, but writes one row per (split, evaluated variant): its
training is counted once (same task, training variant, method, seed, demonstrations, learner config, commit and
knowledge perturbation), and an evaluation shared by two splits once. ``benchmarks/measured_time.py`` reports
the same sums per method and size.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable

from minibehavior_abil.reporting.rows import ResultRow

TRAINING_COLUMNS = (
    "task",
    "train_variant",
    "method",
    "seed",
    "demos",
    "learner_config_hash",
    "git_commit",
    "perturbation",
    "severity",
    "perturbation_seed",
)
"""The columns that identify one training: its rows share ``train_seconds``."""


def job_seconds(rows: Iterable[ResultRow]) -> dict[tuple[str, int], float]:
    """Mean seconds of one job per ``(method, demos)``: its training plus each of its evaluations.

    A row that recorded CPU time (``train_cpu_seconds``, ``eval_cpu_seconds``: the worker's process time) counts
    its CPU seconds, what the job costs on a quiet core whatever else the machine ran then; an older row, its
    wall seconds. Rows without a measured training time (NaN) are left out.
    """
    trained: dict[tuple, float] = {}
    evaluated: defaultdict[tuple, float] = defaultdict(float)
    seen: set[tuple] = set()
    for row in rows:
        if math.isnan(row.train_seconds):
            continue
        key = tuple(getattr(row, column) for column in TRAINING_COLUMNS)
        trained[key] = row.train_seconds if math.isnan(row.train_cpu_seconds) else row.train_cpu_seconds
        if (key, row.eval_variant) not in seen:
            seen.add((key, row.eval_variant))
            wall = row.seconds_per_episode * row.episodes
            evaluated[key] += wall if math.isnan(row.eval_cpu_seconds) else row.eval_cpu_seconds
    per_size: defaultdict[tuple[str, int], list[float]] = defaultdict(list)
    method, demos = TRAINING_COLUMNS.index("method"), TRAINING_COLUMNS.index("demos")
    for key, seconds in trained.items():
        per_size[(key[method], key[demos])].append(seconds + evaluated[key])
    return {size: sum(times) / len(times) for size, times in per_size.items()}
