"""The abduction's fit of a knowledge base on expert demonstrations (``learners/abil/fit.py``) and its reports.

Every correct knowledge base explains every expert demonstration at zero cost (over the registry: every task
and variant); removing an edge the expert uses lowers the fit. ABIL stores the fit with a trained model, and a
knowledge base that explains no demonstration still trains (to a policy that does nothing) instead of failing.
"""

from __future__ import annotations

from functools import lru_cache

import pytest
import yaml
from typer.testing import CliRunner

from minibehavior_abil import cli
from minibehavior_abil.data.episode import str_to_fact
from minibehavior_abil.data.expert_episodes import expert_episode
from minibehavior_abil.learners.abil.fit import explainable, knowledge_fit
from minibehavior_abil.learners.abil.symbolic import build_symbolic_model
from minibehavior_abil.resources import knowledge_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.fsm.machine import check_knowledge_file, follow, ground_fsm, load_fsm
from minibehavior_abil.spec.knowledge.kb import load_knowledge
from minibehavior_abil.spec.perturb.apply import knowledge_for
from minibehavior_abil.spec.perturb.operations import OPERATIONS
from minibehavior_abil.spec.task import TaskSpec, load_task
from minibehavior_abil.spec.yamlio import load_yaml

DEMOS = 3


@lru_cache(maxsize=64)
def demos(key: str, variant: str = "base") -> tuple:
    """A few expert demonstrations (the expert always uses the correct knowledge base)."""
    spec = load_task(key, variant)
    return tuple(expert_episode(spec, seed) for seed in range(DEMOS))


def test_every_correct_kb_explains_every_expert_demonstration(spec: TaskSpec) -> None:
    model = build_symbolic_model(load_knowledge(spec.key), spec)
    fit = knowledge_fit(demos(spec.key, spec.variant), model)
    assert (fit.share_explained, fit.mean_cost, fit.unexplainable) == (1.0, 0.0, 0)


def _follows(fsm, episodes) -> bool:
    """Every episode's true facts follow ``fsm`` from an initial to an accepting state (trace semantics)."""
    for ep in episodes:
        facts = [{str_to_fact(f) for f in step} for step in ep.privileged["facts"]]
        if not follow(fsm, facts, list(ep.actions)).accepted:
            return False
    return True


def _used_edges(key: str) -> list[int]:
    """Lifted edges the expert's demonstrations fire, in order of first use."""
    fsm = load_fsm(key)
    used: dict[int, None] = {}
    for ep in demos(key):
        facts = [{str_to_fact(f) for f in step} for step in ep.privileged["facts"]]
        trace = follow(fsm, facts, list(ep.actions))
        used.update((fsm.edges[e].lifted, None) for e in trace.fired_edges if e >= 0)
    return list(used)


def test_dropping_an_edge_the_expert_needs_lowers_the_fit(task_key: str) -> None:
    """Fit 1.0 exactly when the demonstrations still follow the smaller FSM; lower for a needed edge."""
    kb, path = load_knowledge(task_key), knowledge_dir() / f"{task_key}.yaml"
    data, _ = load_yaml(path)
    spec = load_task(task_key)
    needed = 0
    for index in _used_edges(task_key):
        dropped, _ = OPERATIONS["drop_edge"].apply(data, (index,), kb)
        try:  # most needed edges cannot go: the KB would be invalid (dead ends, no accepting state)
            smaller = check_knowledge_file(path, yaml.safe_dump(dropped, sort_keys=False))
            fsm, model = ground_fsm(smaller, spec), build_symbolic_model(smaller, spec)
        except SpecError:
            continue
        fit = knowledge_fit(demos(task_key), model)
        still = _follows(fsm, demos(task_key))  # another edge may explain the same steps (laying_wood_floors)
        assert (fit.share_explained == 1.0) == still, f"edge {index}"
        needed += not still
    if not needed:
        pytest.skip(f"{task_key}: no edge the expert needs can be dropped with the KB staying valid")


def test_the_shipped_drop_edge_kind_is_noticed_on_making_tea() -> None:
    spec = load_task("making_tea")
    model = build_symbolic_model(knowledge_for("making_tea", "drop_edge:1:0"), spec)
    fit = knowledge_fit(demos("making_tea"), model)
    assert fit.share_explained < 1.0
    assert fit.unexplainable == sum(not explainable(ep, model) for ep in demos("making_tea"))


def test_abil_trains_on_a_kb_that_explains_nothing_and_reports_the_fit() -> None:
    from minibehavior_abil.learners import get_learner
    from minibehavior_abil.runner.configs import make_config

    learner = get_learner("abil-oracle")
    spec = load_task("making_tea")
    config = make_config(
        learner.config_cls, {"max_epochs": 2, "kb_perturbation": "drop_edge:1:0", "device": "cpu"}, 0
    )
    policy = learner.fit(list(demos("making_tea")), config, task=spec)
    assert policy.diagnostics["demos_used"] == 0 and policy.diagnostics["kb_fit_explained"] == 0.0
    correct = learner.fit(
        list(demos("installing_a_printer")),
        make_config(learner.config_cls, {"max_epochs": 2}, 0),
        task=load_task("installing_a_printer"),
    )
    assert correct.diagnostics["kb_fit_explained"] == 1.0 and correct.diagnostics["kb_fit_mean_cost"] == 0.0


def _invoke(args: list[str]):
    if not cli.app.registered_commands:
        cli._register_commands()
    return CliRunner().invoke(cli.app, args)


def test_check_knowledge_prints_the_fit_and_refuses_bad_input() -> None:
    result = _invoke(["check-knowledge", "installing_a_printer", "--demos", "2"])
    assert result.exit_code == 0, result.output
    assert "explained at zero cost: 2/2 (1.000)" in result.output and "true atoms" in result.output
    assert "operators the demonstrations carry out: pick, place_on, toggle_on" in result.output
    result = _invoke(["check-knowledge", "making_tea", "--demos", "2", "--perturb", "drop_edge"])
    assert result.exit_code == 0 and "applied: dropped edge" in result.output
    assert "explained at zero cost: 0/2" in result.output
    for args, message in (
        (["--perturb", "nope"], "unknown perturbation kind"),
        (["--perturb", "rename_argument_type"], "cannot be applied"),
    ):
        result = _invoke(["check-knowledge", "installing_a_printer", "--demos", "1", *args])
        assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output


def test_check_knowledge_reads_another_suite_and_names_the_valid_choices() -> None:
    result = _invoke(["check-knowledge", "pickup_open", "--suite", "babyai", "--demos", "2"])
    assert result.exit_code == 0, result.output
    assert (
        "knowledge/babyai/pickup_open.yaml" in result.output
        and "explained at zero cost: 2/2" in result.output
    )
    assert "operators the demonstrations carry out: pick, toggle" in result.output
    perturbed = ["check-knowledge", "pickup_open", "--suite", "babyai", "--demos", "2"]
    result = _invoke([*perturbed, "--perturb", "drop_condition_atom"])  # docs/babyai.md, section 8
    assert result.exit_code == 0, result.output
    assert "knowledge/babyai/pickup_open.yaml perturbed by drop_condition_atom:1:0" in result.output
    assert "applied: " in result.output and "explained at zero cost: " in result.output
    for args, message in (
        (["installing_a_printer", "--suite", "babyai"], "valid choices: gotosingle"),
        (["pickup", "--suite", "babyai", "--variant", "n9"], "valid choices: base, gen"),
        (["pickup", "--suite", "nosuch"], "unknown suite 'nosuch'"),
    ):
        result = _invoke(["check-knowledge", *args, "--demos", "1"])
        assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output
