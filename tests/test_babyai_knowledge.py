"""The BabyAI knowledge bases (knowledge/babyai/): valid, grounded on every variant, and followed edge for edge
by every bot demonstration (parameterised over the BabyAI registry, like test_kb_consistency for Mini-BEHAVIOR)."""

from __future__ import annotations

from pathlib import Path

import pytest

from minibehavior_abil.babyai.expert import babyai_expert_episode
from minibehavior_abil.babyai.task import all_babyai_specs, task_keys
from minibehavior_abil.data.episode import str_to_fact
from minibehavior_abil.resources import knowledge_dir, knowledge_file
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.fsm.machine import check_knowledge_file, follow, load_fsm
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase, load_knowledge

SPECS = all_babyai_specs()
SEEDS = range(40)
KB_DIR = knowledge_dir() / "babyai"


@pytest.mark.parametrize("key", task_keys())
def test_every_babyai_task_has_a_valid_knowledge_base(key: str) -> None:
    path = knowledge_file(key)
    assert path.parent == KB_DIR
    kb = check_knowledge_file(path)
    assert isinstance(kb, KnowledgeBase) and kb.domain.symbols.name == "babyai"
    assert load_knowledge(key).task == key


@pytest.mark.parametrize("level_spec", SPECS, ids=lambda s: s.gym_id)
def test_bot_demonstrations_follow_the_knowledge_base_edge_for_edge(level_spec) -> None:
    spec = level_spec
    fsm = load_fsm(spec.key, spec.variant)
    assert set(fsm.initial_states) and set(fsm.accepting_states)
    for seed in SEEDS:
        episode = babyai_expert_episode(spec, seed)
        facts = [{str_to_fact(f) for f in step} for step in episode.privileged["facts"]]
        trace = follow(fsm, facts, episode.actions)
        assert trace.left_at is None and trace.accepted, (spec.gym_id, seed, trace)
        fired = [e for e in trace.fired_edges if e >= 0]
        effects = [t for t, a in enumerate(episode.actions) if a in (3, 9, 12)]  # toggle, pickup, drop
        assert len(fired) >= len(effects)  # every pickup, drop and toggle is an edge


@pytest.mark.parametrize("level_spec", SPECS, ids=lambda s: s.gym_id)
def test_static_atoms_carry_the_prior_and_the_row_slots_match_the_observation(level_spec) -> None:
    spec = level_spec
    from minibehavior_abil.babyai.env import BabyAIEnv

    fsm = load_fsm(spec.key, spec.variant)
    assert (fsm.state_prior >= 0).all() and len(fsm.state_prior) == len(fsm.states)
    obs, _ = BabyAIEnv(spec).reset(seed=0)
    names = [name for name, _ in spec.instances()]
    assert len(names) <= len(obs["objects"]) and names[spec.num_rows] == "m0"


def _kb(tmp_path: Path, text: str) -> Path:
    (tmp_path / "_domain.yaml").write_text((KB_DIR / "_domain.yaml").read_text())
    path = tmp_path / "unlock.yaml"
    path.write_text(text)
    return path


UNLOCK = (KB_DIR / "unlock.yaml").read_text()


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("(inhand ?k - key)", "(ontop ?k - key)", "unknown predicate 'ontop'"),
        ("(inhand ?k - key)", "(inhand ?k - printer)", "unknown category 'printer'"),
        ("(inhand ?k - key)", "(inhand ?k - ball)", "the task has no instance of category 'ball'"),
        ("(fits ?k - key ?m - mission)", "(fits ?k - key ?m - key)", "expects a token there"),
        (
            "(forn (1) (?k - key) (fits ?k ?m))",
            "(forn (0) (?k - key) (fits ?k ?m))",
            "no accepting state is reachable",
        ),
        (
            "(forn (1) (?d - door) (matches ?d ?m))",
            "(forn (9) (?d - door) (matches ?d ?m))",
            "no initial state",
        ),
        ("(forn (1) (?d - door) (matches ?d ?m))", "(forn (1) (?d - door) (locked ?d))", "unknown predicate"),
    ],
)
def test_malformed_babyai_knowledge_is_refused_with_one_line(
    tmp_path: Path, old: str, new: str, message: str
):
    assert old in UNLOCK
    with pytest.raises(SpecError) as err:
        check_knowledge_file(_kb(tmp_path, UNLOCK.replace(old, new)))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_babyai_domain_must_declare_its_vocabulary(tmp_path: Path) -> None:
    text = (KB_DIR / "_domain.yaml").read_text().replace("  fits: [object, token]", "")
    (tmp_path / "_domain.yaml").write_text(text)
    with pytest.raises(SpecError, match="missing predicate"):
        check_knowledge_file(tmp_path / "_domain.yaml")
    bad = (KB_DIR / "_domain.yaml").read_text().replace("domain: babyai", "domain: babyia")
    (tmp_path / "_domain.yaml").write_text(bad)
    with pytest.raises(SpecError, match="unknown domain 'babyia'") as err:
        check_knowledge_file(tmp_path / "_domain.yaml")
    assert err.value.key == "domain" and "babyai" in err.value.choices and "\n" not in str(err.value)
