"""``abil-bench run --suite babyai``: the suite's environment plumbing reaches every stage of a job.

Jobs of the BabyAI suite carry its task module, env builder and expert (from ``tasks/suites/babyai.yaml``);
one job trains BC on BabyAIBot demonstrations (stored as a Minari dataset) and evaluates on its targets.
"""

from __future__ import annotations

import pytest

from minibehavior_abil.reporting.paper import load_paper_results
from minibehavior_abil.reporting.rows import ResultRow
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.plan import plan_jobs
from minibehavior_abil.runner.stages import run_job
from minibehavior_abil.spec.babyai import BabyTaskSpec
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.suite import load_suite

SUITE = load_suite("babyai")


def test_suite_names_its_environment_and_splits() -> None:
    env = SUITE.environment
    assert env.builder.endswith(":BabyAIEnv") and env.expert.endswith(":babyai_expert_episode")
    assert [t.task for t in SUITE.splits["basic"]] == [
        "gotosingle",
        "goto",
        "pickup",
        "open",
        "put",
        "unlock",
    ]
    (comp,) = SUITE.splits["compositional"]
    assert (comp.task, comp.train_variant, comp.eval_variants) == (
        "pickup_open",
        "base",
        ("pickup", "open", "unlock"),
    )
    assert load_suite("minibehavior").environment.builder.endswith(":HouseholdEnv")


def test_plan_jobs_of_the_smoke_preset() -> None:
    jobs = plan_jobs(RunOptions(suite="babyai", preset="smoke", methods=("bc", "bot")))
    assert {(j.task, j.method) for j in jobs} == {
        (t, m) for t in ("goto", "pickup_open") for m in ("bc", "bot")
    }
    assert all(j.environment == SUITE.environment for j in jobs)
    assert all(isinstance(j.spec(j.train_variant), BabyTaskSpec) for j in jobs)


@pytest.mark.parametrize("method", ["bc", "bot"])
def test_one_job_end_to_end(tmp_path, method: str) -> None:
    options = RunOptions(
        suite="babyai",
        preset="smoke",
        tasks=("pickup_open",),
        methods=(method,),
        overrides=((method, "max_epochs", 1),) if method == "bc" else (),
    )
    (job,) = plan_jobs(options)
    rows = run_job(job, tmp_path)
    assert [r["eval_variant"] for r in rows] == ["pickup", "open", "unlock"]
    results = [ResultRow(**r) for r in rows]
    assert all(r.suite == "babyai" and r.episodes == 3 for r in results)
    if method == "bot":
        assert all(r.success_rate == 1.0 for r in results)
    else:  # trained on BabyAIBot demonstrations cached as a Minari dataset, under BabyAI's own namespace
        assert any((tmp_path / "datasets").rglob("*.hdf5"))
        assert [p.name for p in (tmp_path / "datasets").glob("[!.]*")] == ["abilbabyai"]  # (.staging: writes)
    again = run_job(job, tmp_path)  # cached: a rerun recomputes nothing (same training time, same numbers)
    fields = ("config_hash", "success_rate", "seconds_per_episode", "train_seconds")
    assert [[r[f] for f in fields] for r in again] == [[r[f] for f in fields] for r in rows]


def test_paper_numbers_of_the_suite() -> None:
    paper = load_paper_results(suite="babyai")
    main = paper.loc[paper["table"] == "main"]
    assert set(main["task"]) == {"gotosingle", "goto", "pickup", "open", "put", "unlock"}
    comp = paper.loc[(paper["table"] == "compositional") & (paper["method"] == "abil-bc")]
    assert dict(zip(comp["eval_variant"], comp["success_mean"], strict=True)) == {
        "pickup": 0.937,
        "open": 1.0,
        "unlock": 0.98,
    }


def test_the_bot_serves_only_babyai() -> None:
    with pytest.raises(SpecError, match="method 'bot' serves only the suites babyai"):
        plan_jobs(RunOptions(suite="minibehavior", preset="smoke", methods=("bc", "bot")))
