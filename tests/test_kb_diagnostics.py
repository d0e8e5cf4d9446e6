"""Knowledge checked against reference demonstrations: a hand edit is caught, each kind of error has a diagnostic
that flags it (and never the shipped knowledge base), and ``repair-knowledge`` recovers the reference.

Issue 32: the expert used to read the file the user edits, so an edit was checked against demonstrations that
followed it. Demonstrations now come from the reference knowledge (or a named dataset, which pins its digest);
the knowledge base under test is only the learner's.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from minibehavior_abil import cli
from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.files import sha256_file
from minibehavior_abil.learners.abil.kb_diagnostics import DIAGNOSTICS, diagnose
from minibehavior_abil.learners.abil.repair import repair_knowledge
from minibehavior_abil.resources import knowledge_file
from minibehavior_abil.spec.fsm.machine import load_fsm
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.perturb.apply import grounded_signature, perturb_knowledge
from minibehavior_abil.spec.perturb.kinds import Perturbation, load_kinds
from minibehavior_abil.spec.task import load_task, variant_names

DEMOS = 8

PICK_GUARD = "    if: (not (exists (?t - table) (ontop ?p ?t)))"
"""installing_a_printer's pick guard; the issue's hand edit makes it require the printer switched on first."""
HAND_EDIT = "    if: (and (not (exists (?t - table) (ontop ?p ?t))) (toggled_on ?p))"

CASES = {
    # kind: (task, perturbation, the diagnostic that must flag it)
    "drop_condition_atom": ("laying_wood_floors", "drop_condition_atom:1:0", "slack_guard"),
    "drop_edge": ("making_tea", "drop_edge:1:0", "unexplained"),
    "rename_argument_type": ("laying_wood_floors", "rename_argument_type:1:0", "dead_edge"),
    "spurious_precondition": ("installing_a_printer", "spurious_precondition:1:0", "dead_edge"),
    "swap_subgoals": ("installing_a_printer", "swap_subgoals:1:0", "priority"),
}


@lru_cache(maxsize=32)
def _demos(task: str) -> tuple:
    spec = load_task(task)
    return tuple(expert_episode(spec, seed) for seed in range(DEMOS))


def _invoke(args: list[str]):
    if not cli.app.registered_commands:
        cli._register_commands()
    return CliRunner().invoke(cli.app, args)


def _hand_edited(tmp_path: Path) -> Path:
    text = knowledge_file("installing_a_printer").read_text(encoding="utf-8")
    assert PICK_GUARD in text
    path = tmp_path / "my_printer.yaml"
    path.write_text(text.replace(PICK_GUARD, HAND_EDIT, 1), encoding="utf-8")
    return path


def test_every_kind_has_a_case() -> None:
    assert set(CASES) == set(load_kinds().kinds)


def test_a_hand_edit_is_caught_and_the_shipped_kb_is_not(tmp_path: Path) -> None:
    edited = _hand_edited(tmp_path)
    result = _invoke(["check-knowledge", "installing_a_printer", "--kb", str(edited), "--demos", "4"])
    assert result.exit_code == 0, result.output
    assert "demonstrations of the reference expert" in result.output
    assert (
        "explained at zero cost: 0/4" in result.output and "verdict: flagged by unexplained" in result.output
    )
    result = _invoke(["check-knowledge", "installing_a_printer", "--demos", "4"])
    assert result.exit_code == 0, result.output
    assert "explained at zero cost: 4/4" in result.output
    assert "verdict: no diagnostic flags this knowledge base" in result.output


def test_a_dataset_pins_its_knowledge_and_the_check_reads_it(tmp_path: Path) -> None:
    result = _invoke(["demos", "installing_a_printer", "-n", "3", "--out", str(tmp_path / "cache")])
    assert result.exit_code == 0, result.output
    (manifest,) = (tmp_path / "cache" / "datasets").rglob("manifest.json")
    pinned = json.loads(manifest.read_text())["metadata"]["reference_knowledge"]
    assert pinned["sha256"] == sha256_file(knowledge_file("installing_a_printer"))
    shipped = str(knowledge_file("installing_a_printer"))
    result = _invoke(
        ["check-knowledge", "installing_a_printer", "--kb", shipped, "--dataset", str(manifest.parent)]
    )
    assert result.exit_code == 0, result.output
    assert "made with knowledge installing_a_printer.yaml" in result.output
    assert "warning: these demonstrations were made with this very knowledge base" in result.output
    edited = _hand_edited(tmp_path)
    dataset_id = json.loads(manifest.read_text())["dataset_id"]
    args = ["--kb", str(edited), "--dataset", dataset_id, "--cache", str(tmp_path / "cache")]
    result = _invoke(["check-knowledge", "installing_a_printer", *args])
    assert result.exit_code == 0, result.output
    assert "explained at zero cost: 0/3" in result.output and "warning" not in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--kb", "/no/such.yaml"], "--kb: no such file"),
        (["--kb", "knowledge/making_tea.yaml"], "knowledge base of task 'making_tea'"),
        (["--dataset", "minibehavior/nosuch-base-n1-s0-v0"], "--dataset: no dataset"),
        (["--kb", "knowledge/installing_a_printer.yaml", "--perturb", "drop_edge"], "exclude each other"),
    ],
)
def test_bad_input_is_one_line(args: list[str], message: str) -> None:
    root = Path(__file__).resolve().parents[1]
    args = [str(root / a) if a.startswith("knowledge/") else a for a in args]
    result = _invoke(["check-knowledge", "installing_a_printer", "--demos", "1", *args])
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output


def test_the_shipped_kb_of_every_task_is_not_flagged(task_key: str) -> None:
    spec = load_task(task_key)
    diagnosis = diagnose(list(_demos(task_key)), load_knowledge(task_key), spec)
    assert set(diagnosis.flags) <= {"dead_edge"}, diagnosis.lines()
    # a dead edge of a shipped KB is a real one: it grounds on no variant (an edge that can never apply)
    kb = load_knowledge(task_key)
    never = [
        e.index
        for e in kb.edges
        if not any(g.lifted == e.index for v in variant_names(task_key) for g in load_fsm(task_key, v).edges)
    ]
    assert diagnosis.finding("dead_edge").count <= len(never)


@pytest.mark.parametrize("kind", sorted(CASES))
def test_each_kind_is_flagged_by_its_diagnostic(kind: str) -> None:
    task, label, expected = CASES[kind]
    spec = load_task(task)
    perturbed = perturb_knowledge(task, Perturbation.parse(label))
    diagnosis = diagnose(list(_demos(task)), perturbed.kb, spec)
    assert expected in diagnosis.flags, diagnosis.lines()
    reference = diagnose(list(_demos(task)), load_knowledge(task), spec)
    assert reference.flags == () and all(reference.finding(name).count == 0 for name in DIAGNOSTICS)


@pytest.mark.parametrize("kind", sorted(CASES))
def test_repair_recovers_the_reference_for_every_kind(kind: str) -> None:
    task, label, _ = CASES[kind]
    perturbed = perturb_knowledge(task, Perturbation.parse(label))
    repair = repair_knowledge(
        perturbed.kb, yaml.safe_load(perturbed.text), list(_demos(task)), load_task(task)
    )
    assert repair.changed and repair.steps[-1].diagnosis.flags == ()
    assert grounded_signature(repair.kb) == grounded_signature(load_knowledge(task))


def test_repair_knowledge_prints_a_diff_and_writes_only_on_request(tmp_path: Path) -> None:
    edited = _hand_edited(tmp_path)
    out = tmp_path / "repaired.yaml"
    args = ["repair-knowledge", "installing_a_printer", "--kb", str(edited), "--demos", "4"]
    result = _invoke(args)
    assert result.exit_code == 0, result.output
    assert "edit 1 (drop_guard_atom)" in result.output
    assert "-  if: (and (not (exists (?t - table) (ontop ?p ?t))) (toggled_on ?p))" in result.output
    assert "+  if: (not (exists (?t - table) (ontop ?p ?t)))" in result.output and not out.exists()
    result = _invoke([*args, "--write", str(out)])
    assert result.exit_code == 0 and f"wrote {out}" in result.output
    check = _invoke(["check-knowledge", "installing_a_printer", "--kb", str(out), "--demos", "4"])
    assert "verdict: no diagnostic flags this knowledge base" in check.output, check.output
    result = _invoke(["repair-knowledge", "installing_a_printer", "--demos", "2"])
    assert result.exit_code == 0 and "no change proposed (nothing to repair" in result.output
