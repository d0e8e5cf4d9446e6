"""The kb_robustness split: job planning (perturbations in the job config and cache key, BC unperturbed, on
request only) and its leaderboard section (table, figure, fit-loss correlation, impossible perturbations)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from minibehavior_abil.reporting.leaderboard import render_markdown, write_leaderboard
from minibehavior_abil.reporting.rows import ResultRow, read_rows, upsert_rows
from minibehavior_abil.runner.jobs import Job
from minibehavior_abil.runner.options import RunOptions
from minibehavior_abil.runner.perturbations import (
    applicable,
    perturbation_records,
    reads_knowledge,
    write_perturbation_log,
)
from minibehavior_abil.runner.plan import plan_jobs, planned_perturbations
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.perturb.kinds import PERTURBATION_LOG as LOG_NAME
from minibehavior_abil.spec.perturb.kinds import Perturbation
from minibehavior_abil.spec.suite import load_suite, parse_suite_file
from minibehavior_abil.spec.task import task_keys

SUITE = load_suite("minibehavior")
ROBUST = RunOptions(splits=("kb_robustness",), tasks=("installing_a_printer",), seeds=(0,))


def test_the_split_runs_only_when_asked_and_never_in_the_default_preset() -> None:
    assert SUITE.plan("kb_robustness").on_request and "kb_robustness" not in SUITE.default_splits()
    jobs = plan_jobs(RunOptions())
    assert not any(job.perturbation for job in jobs)
    assert not any(t.split == "kb_robustness" for job in jobs for t in job.targets)


def test_the_split_covers_five_tasks_four_methods_two_severities_and_every_kind() -> None:
    plan, entries = SUITE.plan("kb_robustness"), SUITE.splits["kb_robustness"]
    assert len(entries) >= 5 and set(plan.methods) == {"abil-bc", "abil-dt", "abil-oracle", "bc"}
    assert plan.severities == (1, 2) and len(plan.kinds) >= 5
    assert SUITE.preset("robustness").seeds == (0, 1, 2)


def test_perturbed_jobs_only_for_methods_that_read_knowledge() -> None:
    jobs = plan_jobs(ROBUST)
    by_method: dict[str, set[str]] = {}
    for job in jobs:
        by_method.setdefault(job.method, set()).add(job.perturbation)
    assert by_method["bc"] == {""} and not reads_knowledge("bc")
    for method in ("abil-bc", "abil-dt", "abil-oracle"):
        assert reads_knowledge(method) and "" in by_method[method] and len(by_method[method]) > 1
        assert all(not p or applicable("installing_a_printer", p) for p in by_method[method])
        assert all(not p or Perturbation.parse(p).seed == 0 for p in by_method[method])  # the learner seed


def test_the_cache_key_and_the_row_cells_cover_the_perturbation() -> None:
    jobs = [job for job in plan_jobs(ROBUST) if job.method == "abil-bc"]
    keys = {str(sorted(job.train_config().items())) for job in jobs}
    assert len(keys) == len({job.train_key() for job in jobs}) == len(jobs)
    # the perturbation is a row column of its own: rows of one method share a learner config (never relabelled)
    assert len({job.learner_config_hash for job in jobs}) == 1
    perturbed = next(job for job in jobs if job.perturbation)
    assert perturbed.learner_overrides()["kb_perturbation"] == perturbed.perturbation
    kind, severity, seed = perturbed.perturbation.split(":")
    assert perturbed.perturbation_columns() == {
        "perturbation": kind,
        "severity": int(severity),
        "perturbation_seed": int(seed),
    }
    plain = next(job for job in jobs if not job.perturbation)
    assert "kb_perturbation" not in plain.train_config()
    assert plain.perturbation_columns()["perturbation"] == "none"


def test_run_methods_restrict_the_split_methods() -> None:
    jobs = plan_jobs(
        RunOptions(
            splits=("kb_robustness",), tasks=("installing_a_printer",), seeds=(0,), methods=("bc", "abil-bc")
        )
    )
    assert {job.method for job in jobs} == {"bc", "abil-bc"}


def test_every_planned_perturbation_is_recorded_applied_or_impossible() -> None:
    planned = planned_perturbations(ROBUST)
    records = perturbation_records(planned)
    assert len(records) == len(set(planned)) > 0
    for record in records:
        assert record["status"] in ("applied", "impossible")
        assert record["applied"] if record["status"] == "applied" else record["reason"]


def test_a_later_run_adds_its_perturbations_to_the_record_instead_of_replacing_it(tmp_path: Path) -> None:
    """Seeds run one after another into the same leaderboard keep every seed's record (as the rows do)."""
    path = tmp_path / LOG_NAME
    first = planned_perturbations(ROBUST)
    later = planned_perturbations(RunOptions(splits=ROBUST.splits, tasks=ROBUST.tasks, seeds=(1,)))
    write_perturbation_log(path, first)
    write_perturbation_log(path, later)
    with path.open(newline="", encoding="utf-8") as handle:
        kept = {(r["task"], r["perturbation"]) for r in csv.DictReader(handle)}
    assert kept == set(first) | set(later) and set(later) - set(first)
    write_perturbation_log(path, later)  # planned again: replaced, not duplicated
    assert len(path.read_text().splitlines()) == len(kept) + 1


@pytest.mark.parametrize(
    ("split", "message"),
    [
        ("{train: base, eval: [base], perturbations: {kinds: [explode]}}", "unknown perturbation kind"),
        ("{train: base, eval: [base], methods: [nope]}", "unknown method"),
        ("{train: base, eval: [base], perturbations: {severities: [0]}}", "severities"),
    ],
)
def test_bad_split_options_are_one_line_errors(split: str, message: str) -> None:
    text = f"""suite: s
version: 0
tasks: [{task_keys()[0]}]
splits: {{x: {split}}}
methods: [bc]
seeds: {{demos: 0, stride: 1000, eval: 100000}}
presets: {{p: {{demos: 1, eval_episodes: 1, seeds: [0]}}}}
"""
    with pytest.raises(SpecError, match=message):
        parse_suite_file("s.yaml", text)


# ------------------------------------------------------------------------------------------- leaderboard
FIXED = {
    "suite": "minibehavior",
    "suite_version": 0,
    "split": "kb_robustness",
    "task_version": 0,
    "train_variant": "base",
    "eval_variant": "base",
    "demos": 20,
    "episodes": 10,
    "mean_steps": 10.0,
    "seconds_per_episode": 0.1,
    "train_seconds": 1.0,
    "grounding_accuracy": math.nan,
    "config_hash": "c",
    "package_version": "0.1.0",
    "git_commit": "abc",
    "date": "2026-01-01",
    "preset": "robustness_check",
    "code_hash": "code",
}
"""The fields that every kb_robustness row of these tests shares."""


def row(
    method: str,
    task: str,
    seed: int,
    success: float,
    kind: str = "none",
    severity: int = 0,
    fit: float = math.nan,
) -> ResultRow:
    """A kb_robustness row."""
    return ResultRow(
        **FIXED,
        task=task,
        method=method,
        seed=seed,
        success_rate=success,
        goal_fraction=success,
        learner_config_hash="l" + method,
        perturbation=kind,
        severity=severity,
        perturbation_seed=seed,
        kb_fit_explained=fit,
        kb_fit_mean_cost=0.0 if fit == 1.0 else 2.0,
    )


def robustness_rows() -> list[ResultRow]:
    rows = []
    for task in ("installing_a_printer", "making_tea"):
        for seed in (0, 1):
            rows += [row("abil-bc", task, seed, 0.8, fit=1.0), row("bc", task, seed, 0.3)]
            rows.append(row("abil-bc", task, seed, 0.8, "swap_subgoals", 1, fit=1.0))
            rows.append(row("abil-bc", task, seed, 0.4 + 0.16 * seed, "drop_edge", 1, fit=0.5 + 0.2 * seed))
    rows.append(row("abil-bc", "making_tea", 0, 0.0, "drop_edge", 2, fit=0.0))
    return rows


def test_the_section_shows_success_against_severity_beside_the_unperturbed_kb(tmp_path: Path) -> None:
    csv_path = tmp_path / "minibehavior-robustness_check.csv"
    upsert_rows(csv_path, robustness_rows())
    (tmp_path / f"minibehavior-robustness_check-{LOG_NAME}").write_text(
        "task,perturbation,kind,severity,seed,status,applied,rejected_draws,reason\n"
        "opening_packages,drop_edge:1:0,drop_edge,1,0,impossible,,0,no site\n"
    )
    text = render_markdown(csv_path, "minibehavior")
    section = text.split("## Knowledge robustness")[1].split("\n## ")[0]
    cells = [
        [c.strip() for c in line.strip("|").split("|")]
        for line in section.splitlines()
        if line.startswith("|")
    ]
    assert ["abil-bc", "drop_edge", "1", "2", "4", "0.800", "0.480", "-0.320", "0.600"] in cells
    assert ["abil-bc", "drop_edge", "2", "1", "1", "0.800", "0.000", "-0.800", "0.000"] in cells
    assert ["abil-bc", "swap_subgoals", "1", "2", "4", "0.800", "0.800", "0.000", "1.000"] in cells
    assert ["bc", "(reads no KB)", "0", "2", "4", "0.300", "—", "—", "—"] in cells
    assert "opening_packages" in section and "no site" in section
    # the fit predicts the loss: here the loss is 0.8 * (1 - fit) exactly
    assert ["abil-bc", "9", "0.711", "0.231", "-1.000"] in cells, section
    assert "## Split `kb_robustness`" not in text  # not repeated as a generic split
    written = write_leaderboard(csv_path, tmp_path, "minibehavior")
    figure = tmp_path / "minibehavior-robustness_check-kb_robustness.png"
    assert figure in written and figure.read_bytes()[:4] == b"\x89PNG"
    assert "(minibehavior-robustness_check-kb_robustness.png)" in text


def test_a_csv_without_the_new_columns_still_reads(tmp_path: Path) -> None:
    path = tmp_path / "old.csv"
    upsert_rows(path, [row("bc", "installing_a_printer", 0, 0.5)])
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    keep = [
        i
        for i, name in enumerate(header)
        if name
        not in ("perturbation", "severity", "perturbation_seed", "kb_fit_explained", "kb_fit_mean_cost")
    ]
    path.write_text("\n".join(",".join(line.split(",")[i] for i in keep) for line in lines) + "\n")
    (old,) = read_rows(path)
    assert (old.perturbation, old.severity, old.perturbation_seed) == ("none", 0, 0)
    assert math.isnan(old.kb_fit_explained)


def test_job_default_has_no_perturbation() -> None:
    assert Job.__dataclass_fields__["perturbation"].default == ""
