"""``abil-bench run --suite babyai``: the suite's environment plumbing reaches every stage of a job.

Jobs of the BabyAI suite carry its domain key (``domain: babyai`` in ``tasks/suites/babyai.yaml``), whose task
module, env builder and expert ``minibehavior_abil/domains.py`` names;
one job trains BC on BabyAIBot demonstrations (stored as a Minari dataset) and evaluates on its targets. A
split with knowledge perturbations plans, keys and runs perturbed BabyAI jobs (their KBs are
``knowledge/babyai/``'s, perturbed against the BabyAI task files).
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from minibehavior_abil.babyai.env import BabyAIEnv
from minibehavior_abil.babyai.expert import babyai_expert_episode
from minibehavior_abil.babyai.task import BabyTaskSpec
from minibehavior_abil.domains import suite_domain
from minibehavior_abil.env.household import HouseholdEnv
from minibehavior_abil.files import sha256_file
from minibehavior_abil.reporting.paper import load_paper_results
from minibehavior_abil.reporting.rows import ResultRow
from minibehavior_abil.runner.jobs import Job
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.perturbations import applicable
from minibehavior_abil.runner.plan import plan_jobs
from minibehavior_abil.runner.stages import run_job
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.perturb.apply import grounded_signature, knowledge_for
from minibehavior_abil.spec.perturb.kinds import load_kinds
from minibehavior_abil.spec.suite import load_suite, parse_suite_file

SUITE = load_suite("babyai")


def test_suite_names_its_environment_and_splits() -> None:
    domain = suite_domain(SUITE)
    assert domain.make_env is BabyAIEnv and domain.expert_episode is babyai_expert_episode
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
    assert suite_domain(load_suite("minibehavior")).make_env is HouseholdEnv


def test_plan_jobs_of_the_smoke_preset() -> None:
    jobs = plan_jobs(RunOptions(suite="babyai", preset="smoke", methods=("bc", "bot")))
    assert {(j.task, j.method) for j in jobs} == {
        (t, m) for t in ("goto", "pickup_open") for m in ("bc", "bot")
    }
    assert all(j.domain == SUITE.domain == "babyai" for j in jobs)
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


# ------------------------------------------------------------------------------------ perturbed knowledge
PERTURBED_TASKS = ("goto", "put")
"""Between them, every kind of ``knowledge/_perturbations.yaml`` has a valid severity-1 draw at seed 0 (goto:
drop_condition_atom, spurious_precondition, swap_subgoals; put: the rest too)."""
TINY = tuple(("abil-oracle", field, value) for field, value in (("max_epochs", 1), ("min_epoch_steps", 1)))


@pytest.fixture(scope="module")
def perturbed_jobs() -> list[Job]:
    """The smoke preset's jobs of the BabyAI suite with a kb_robustness-like split (one seed, severity 1)."""
    data = yaml.safe_load(Path(SUITE.path).read_text(encoding="utf-8"))
    data["splits"]["kb_robustness"] = {
        "tasks": list(PERTURBED_TASKS),
        "train": "base",
        "eval": ["base"],
        "methods": ["abil-oracle"],
        "perturbations": {"severities": [1]},
        "on_request": True,
    }
    suite = parse_suite_file(SUITE.path, yaml.safe_dump(data, sort_keys=False))
    options = RunOptions(
        suite="babyai", preset="smoke", tasks=PERTURBED_TASKS, splits=("kb_robustness",), overrides=TINY
    )
    return plan_jobs(options, suite)


def test_a_perturbed_babyai_run_plans_every_kind_with_a_valid_draw(perturbed_jobs: list[Job]) -> None:
    kinds = sorted(load_kinds().kinds)
    planned = {(job.task, job.perturbation) for job in perturbed_jobs if job.perturbation}
    for task in PERTURBED_TASKS:
        valid = {f"{kind}:1:0" for kind in kinds if applicable(task, f"{kind}:1:0")}
        assert {label for t, label in planned if t == task} == valid
    assert {label.split(":")[0] for _, label in planned} == set(kinds)  # the test covers every kind
    assert len({job.train_key() for job in perturbed_jobs}) == len(perturbed_jobs)  # each has its own key


def test_a_perturbed_babyai_job_reads_and_keys_the_babyai_knowledge(perturbed_jobs: list[Job]) -> None:
    kinds_file = sha256_file(Path(load_kinds().path))
    for job in (job for job in perturbed_jobs if job.perturbation):
        kb = knowledge_for(job.task, job.perturbation)
        original = load_knowledge(job.task)
        assert Path(original.path).parent.name == "babyai" and kb.domain.symbols.name == "babyai"
        assert grounded_signature(kb) != grounded_signature(original), job.label
        inputs = job.inputs()
        assert (
            inputs["knowledge"] == sha256_file(Path(original.path)) and inputs["perturbations"] == kinds_file
        )


def test_a_perturbed_babyai_job_runs_end_to_end(tmp_path, perturbed_jobs: list[Job]) -> None:
    job = next(
        job for job in perturbed_jobs if job.task == "put" and job.perturbation.startswith("drop_edge")
    )
    rows = run_job(job, tmp_path)
    assert [(r["perturbation"], r["severity"], r["perturbation_seed"]) for r in rows] == [("drop_edge", 1, 0)]
    assert rows[0]["suite"] == "babyai" and 0.0 <= rows[0]["success_rate"] <= 1.0
