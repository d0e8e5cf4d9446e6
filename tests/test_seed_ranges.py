"""No flag trains on evaluation layouts (issue 27.3): every seed range a run, ``train`` or ``eval`` uses is checked
against the evaluation seeds before any work.

The property test compares :func:`check_seed_ranges` with a brute-force intersection of seed sets on small seed
schemes; the command-line tests reproduce ``--seeds 1000`` (the shipped scheme's evaluation seeds) for ``run``,
``train`` and ``eval``, each refused with one line and nothing written.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from cli_invoke import invoke
from hypothesis import given, settings
from hypothesis import strategies as st

from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.seed_ranges import SeedOverlap, check_seed_ranges, seed_ranges
from minibehavior_abil.spec.suite import load_suite, parse_suite_file

TASK = "installing_a_printer"


def refused(ranges) -> bool:
    try:
        check_seed_ranges(ranges)
    except SeedOverlap:
        return True
    return False


schemes = st.fixed_dictionaries(
    {
        "demo_seed": st.integers(0, 40),
        "seed_stride": st.integers(1, 25),
        "eval_seed": st.integers(0, 300),
    }
)
counts = st.lists(st.integers(1, 30), min_size=1, max_size=3)


@settings(max_examples=400, deadline=None)
@given(
    scheme=schemes,
    learner_seeds=st.lists(st.integers(0, 20), min_size=1, max_size=4),
    demo_counts=counts,
    eval_counts=counts,
    validation=st.lists(st.tuples(st.integers(0, 20), st.integers(1, 30)), max_size=2),
)
def test_the_check_refuses_exactly_when_a_learned_seed_is_a_scored_one(
    scheme, learner_seeds, demo_counts, eval_counts, validation
):
    suite = dataclasses.replace(load_suite("minibehavior"), **scheme)
    stride, first = scheme["seed_stride"], scheme["demo_seed"]
    demos = {first + s * stride + i for s in learner_seeds for n in demo_counts for i in range(n)}
    valid = {first + v * stride + i for v, n in validation for i in range(n)}
    scored = {scheme["eval_seed"] + j for j in range(max(eval_counts))}
    expected = bool(demos & scored or valid & scored or demos & valid)
    ranges = seed_ranges(suite, learner_seeds, demo_counts, eval_counts, validation)
    assert refused(ranges) == expected


def test_the_message_names_both_ranges():
    suite = load_suite("minibehavior")
    with pytest.raises(SeedOverlap) as caught:
        check_seed_ranges(seed_ranges(suite, [0, 1000], [100], [20]))
    assert str(caught.value) == (
        "demonstration seeds 1000000000..1000000099 (learner seed 1000, 100 episodes) overlap the evaluation "
        "seeds 1000000000..1000000019 (20 episodes): the method would learn from layouts it is scored on"
    )


def test_seed_999_and_1001_are_apart_from_the_shipped_evaluation_seeds():
    suite = load_suite("minibehavior")
    check_seed_ranges(seed_ranges(suite, [999, 1001], [1000], [100]))  # below and above: no overlap


def test_a_preset_whose_seeds_reach_the_evaluation_seeds_is_refused_by_the_loader(tmp_path):
    path = Path(load_suite("minibehavior").path)
    text = path.read_text(encoding="utf-8").replace("    seeds: [0]\n", "    seeds: [0, 1000]\n", 1)
    broken = tmp_path / "minibehavior.yaml"
    broken.write_text(text, encoding="utf-8")
    with pytest.raises(SpecError) as caught:
        parse_suite_file(broken)
    message = caught.value.format()
    assert "preset 'default': demonstration seeds 1000000000..100000004" in message  # the first count, 50
    assert "(learner seed 1000, 50 episodes) overlap the evaluation seeds 1000000000..1000000019" in message
    assert caught.value.key == "seeds" and caught.value.line is not None


# ------------------------------------------------------------------------------------------- command line
def one_error_line(result) -> str:
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    return lines[0]


def files_under(folder: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if p.is_file()] if folder.exists() else []


@pytest.mark.parametrize("extra", [(), ("--demos-only",)], ids=["run", "demos-only"])
def test_run_with_seeds_1000_is_refused_before_any_work(tmp_path, extra):
    cache, out = tmp_path / "cache", tmp_path / "lb"
    result = invoke("run", "--preset", "smoke", "--seeds", "0,1000", *extra, "--out", out, "--cache", cache)
    line = one_error_line(result)
    assert "--seeds: demonstration seeds 1000000000..1000000003 (learner seed 1000, 4 episodes)" in line
    assert "overlap the evaluation seeds 1000000000..1000000002 (3 episodes)" in line
    assert files_under(cache) == [] and files_under(out) == []


def test_run_checks_every_demonstration_count_of_its_splits():
    """With the first demonstration at 999,999,500, learner seed 999's 50 demonstrations end before the
    evaluation seeds and its 1000 (the data-efficiency split's largest count) run into them."""
    from minibehavior_abil.runner.options import RunOptions
    from minibehavior_abil.runner.plan import plan_jobs

    options = RunOptions(
        preset="smoke", seeds=(999,), splits=("data_efficiency",), methods=("bc",), tasks=("making_tea",)
    )
    suite = load_suite("minibehavior")
    assert len(plan_jobs(options, suite)) == 4
    shifted = dataclasses.replace(suite, demo_seed=999_500)
    with pytest.raises(SpecError) as caught:
        plan_jobs(options, shifted)
    assert "learner seed 999, 1000 episodes" in caught.value.format() and caught.value.key == "--seeds"


def test_train_with_seed_1000_is_refused_before_any_work(tmp_path):
    cache, out = tmp_path / "cache", tmp_path / "runs" / "bc.pt"
    result = invoke("train", "bc", TASK, "--demos", 2, "--seed", 1000, "--out", out, "--cache", cache)
    line = one_error_line(result)
    assert "--seed 1000: demonstration seeds 1000000000..1000000001 (learner seed 1000, 2 episodes)" in line
    assert "evaluation seeds 1000000000..1000000099 (100 episodes)" in line
    assert not cache.exists() and not out.parent.exists()


def test_eval_of_a_checkpoint_trained_on_the_evaluation_seeds_is_refused(tmp_path):
    """A checkpoint made before the check (or by hand) records learner seed 1000: eval refuses it."""
    from minibehavior_abil.learners.checkpoints import save_checkpoint

    for name, meta in {
        "train.pt": {"method": "bc", "seed": 1000, "demos": 5},
        "run.pt": {"job": {"method": "bc", "seed": 1000, "demos": 5, "demo_seed": 1_000_000_000}},
    }.items():
        save_checkpoint(tmp_path / name, {}, {}, meta)
        line = one_error_line(invoke("eval", tmp_path / name, TASK, "--episodes", 3))
        assert line == (
            f"error: {tmp_path / name}: demonstration seeds 1000000000..1000000004 (learner seed 1000, 5 episodes) "
            "overlap the evaluation seeds 1000000000..1000000002 (3 episodes): the method would learn from "
            "layouts it is scored on"
        )
