"""The leaderboard's 95% bootstrap intervals (issue 31.4): per cell over seeds and episodes, per macro over seeds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from synthetic_rows import SUITE, golden_rows, make_row

from minibehavior_abil.reporting.intervals import cell_interval, macro_interval
from minibehavior_abil.reporting.leaderboard import render_markdown
from minibehavior_abil.reporting.rows import upsert_rows


def test_a_cell_that_always_succeeds_has_the_interval_one_to_one() -> None:
    assert cell_interval([1.0, 1.0, 1.0], [100, 100, 100]) == (1.0, 1.0)
    assert cell_interval([0.0], [20]) == (0.0, 0.0)


def test_seeds_that_disagree_give_a_wide_interval_around_their_mean() -> None:
    low, high = cell_interval([0.0, 1.0], [100, 100])
    assert low <= 0.05 and high >= 0.95 and low < 0.5 < high


def test_one_seed_leaves_the_episode_level() -> None:
    low, high = cell_interval([0.5], [100])  # Binomial(100, 0.5) / 100: about 0.40 to 0.60
    assert 0.35 <= low <= 0.42 and 0.58 <= high <= 0.65
    few_low, few_high = cell_interval([0.5], [20])  # fewer episodes, a wider interval
    assert few_high - few_low > high - low


def test_seeds_are_resampled_not_only_episodes() -> None:
    one_level = cell_interval([0.5, 0.5, 0.5], [100, 100, 100])
    spread = cell_interval([0.3, 0.5, 0.7], [100, 100, 100])  # same mean, the seeds disagree
    assert spread[1] - spread[0] > one_level[1] - one_level[0] + 0.1


def test_the_bootstrap_is_deterministic() -> None:
    rates, episodes = [0.35, 0.64, 0.5], [100, 100, 100]
    assert cell_interval(rates, episodes) == cell_interval(rates, episodes)
    table = np.array([[0.2, 0.9], [0.4, 0.8], [0.3, 0.7]])
    assert macro_interval(table) == macro_interval(table)


def test_the_macro_interval_resamples_seeds_of_the_per_seed_macro() -> None:
    # per-seed macros 0.3 and 0.7: resampled pairs average 0.3, 0.5 or 0.7
    assert macro_interval(np.array([[0.2, 0.4], [0.6, 0.8]])) == pytest.approx((0.3, 0.7))
    assert macro_interval(np.array([[0.5, 0.7], [0.5, 0.7]])) == pytest.approx((0.6, 0.6))
    assert macro_interval(np.array([[0.5, 0.7]])) is None  # one seed: nothing to resample


def test_bad_inputs_are_refused() -> None:
    with pytest.raises(ValueError):
        cell_interval([], [])
    with pytest.raises(ValueError):
        cell_interval([0.5, 0.5], [100])
    with pytest.raises(ValueError):
        macro_interval(np.array([[0.5, np.nan], [0.5, 0.7]]))


def test_the_page_shows_cell_and_macro_intervals(tmp_path: Path) -> None:
    path = tmp_path / "minibehavior.csv"
    rows = [r for r in golden_rows() if not (r.method == "bc" and r.task == "installing_a_printer")]
    rows += [make_row(seed=0, success_rate=0.0), make_row(seed=1, success_rate=1.0)]  # bc printer Basic
    rows += [make_row(split="gen", eval_variant="gen", seed=s, success_rate=0.2) for s in (0, 1)]
    upsert_rows(path, rows)
    text = render_markdown(path, SUITE)
    section = text[text.index("## Per-task 95% intervals") : text.index("## Compositional")]
    printer = next(line for line in section.splitlines() if line.startswith("| installing_a_printer"))
    low, high = cell_interval([0.0, 1.0], [100, 100])
    assert f"| 0.50 [{low:.2f}, {high:.2f}] |" in printer
    summary = text[text.index("## Summary") : text.index("## Main table")]
    abil_basic = next(
        line for line in summary.splitlines() if line.startswith("| abil-bc ") and "Basic" in line
    )
    per_seed = np.array([[0.7, 0.8], [0.72, 0.82]])  # golden abil-bc Basic: seeds x (printer, packages)
    macro_low, macro_high = macro_interval(per_seed)
    assert f"[{macro_low:.3f}, {macro_high:.3f}]" in abil_basic
    assert "95% interval" in summary and "bootstrap" in text
