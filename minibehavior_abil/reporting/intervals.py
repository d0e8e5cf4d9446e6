"""95% bootstrap intervals for the leaderboard: one cell over seeds and episodes, a macro average over seeds.

Both are percentile intervals of :data:`DRAWS` bootstrap draws from a generator seeded with :data:`SEED` afresh
for every interval, so a page is the same on every run and one interval does not depend on which were computed
before it.

* A cell (task x method x setting; one row per learner seed, each with its ``success_rate`` over ``episodes``):
  two levels. Draw the seeds with replacement; for each drawn seed draw its episodes again, as
  Binomial(episodes, success_rate) / episodes; the statistic is the mean over the drawn seeds. With one seed
  only the episode level is left.
* A macro average (a seeds x tasks table of success rates): draw the seeds (rows) with replacement; per task the
  mean over the drawn seeds, then the mean over tasks. It needs two seeds or more.

With three seeds a bootstrap over seeds is coarse (ten distinct resamples); the interval then says how far the
seeds we have disagree, not how far a fourth could land.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

SEED = 0
"""The bootstrap generator's seed (``np.random.default_rng(SEED)``), fixed so pages are deterministic."""
DRAWS = 2000
LEVEL = 0.95
Interval = tuple[float, float]


def _percentiles(statistics: np.ndarray) -> Interval:
    tail = 100 * (1 - LEVEL) / 2
    low, high = np.percentile(statistics, [tail, 100 - tail])
    return float(low), float(high)


def cell_interval(success_rates: Sequence[float], episodes: Sequence[int]) -> Interval:
    """The two-level bootstrap interval of the mean over seeds of ``success_rates`` (seeds, then episodes).

    >>> cell_interval([1.0, 1.0, 1.0], [100, 100, 100])
    (1.0, 1.0)
    """
    rates, counts = np.asarray(success_rates, dtype=float), np.asarray(episodes, dtype=int)
    if rates.size == 0 or rates.shape != counts.shape:
        raise ValueError("one success rate and one episode count per seed, at least one seed")
    rng = np.random.default_rng(SEED)
    drawn = rng.integers(0, rates.size, size=(DRAWS, rates.size))
    successes = rng.binomial(counts[drawn], rates[drawn])
    return _percentiles((successes / counts[drawn]).mean(axis=1))


def macro_interval(per_seed: np.ndarray) -> Interval | None:
    """The bootstrap interval over seeds of the macro average of a seeds x tasks table (``None``: fewer than
    two seeds, where resampling seeds says nothing)."""
    table = np.asarray(per_seed, dtype=float)
    if table.ndim != 2 or table.shape[1] == 0 or np.isnan(table).any():
        raise ValueError("a seeds x tasks table of success rates without gaps")
    if table.shape[0] < 2:
        return None
    rng = np.random.default_rng(SEED)
    drawn = rng.integers(0, table.shape[0], size=(DRAWS, table.shape[0]))
    return _percentiles(table[drawn].mean(axis=(1, 2)))
