"""The domain registry (``minibehavior_abil/domains.py``): every suite names a registered domain by key, the
registry's references agree with what each domain registers at package import, and no YAML names Python."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import minibehavior_abil
from minibehavior_abil.domains import DOMAINS, get_domain, suite_domain
from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.symbols import DEFAULT_DOMAIN, domain_keys, load_symbols
from minibehavior_abil.spec.suite import load_suite, parse_suite_file, suite_names

REPO = Path(minibehavior_abil.__file__).resolve().parents[1]


def test_the_registry_and_the_symbols_registrations_name_the_same_domains() -> None:
    assert set(DOMAINS) == set(domain_keys()) and DEFAULT_DOMAIN in DOMAINS


@pytest.mark.parametrize("key", sorted(DOMAINS))
def test_each_domain_registers_the_symbols_factory_of_its_entry(key: str) -> None:
    domain = get_domain(key)
    assert domain.key == key
    registered, listed = load_symbols(key), domain.symbols(None)
    assert registered.name == listed.name == key
    assert dict(registered.predicate_arity) == dict(listed.predicate_arity)
    assert registered.task_keys() == domain.tasks.task_keys()


@pytest.mark.parametrize("key", sorted(DOMAINS))
def test_each_domain_builds_an_env_of_its_first_task(key: str) -> None:
    domain = get_domain(key)
    first = domain.tasks.task_keys()[0]
    spec = domain.tasks.load_task(first, domain.tasks.variant_names(first)[0])
    env = domain.make_env(spec)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert all(name.startswith("minibehavior_abil.") for name in domain.code_roots().values())


@pytest.mark.parametrize("name", suite_names())
def test_every_suite_names_a_registered_domain(name: str) -> None:
    suite = load_suite(name)
    assert suite_domain(suite).key == suite.domain
    assert set(suite.tasks) <= set(suite_domain(suite).tasks.task_keys())


def test_an_unknown_suite_domain_is_one_line_naming_the_file_key_and_choices(tmp_path: Path) -> None:
    text = (tasks_dir() / "suites" / "babyai.yaml").read_text(encoding="utf-8")
    path = tmp_path / "babyai.yaml"
    path.write_text(text.replace("domain: babyai", "domain: babyia"), encoding="utf-8")
    with pytest.raises(SpecError) as err:
        parse_suite_file(path)
    message = err.value.format()
    assert str(path) in message and "unknown domain 'babyia'" in message and "\n" not in message
    assert err.value.key == "domain" and err.value.line is not None
    assert set(DOMAINS) <= set(err.value.choices or ())
    with pytest.raises(SpecError, match="unknown domain 'babyia'"):
        get_domain("babyia")


def test_no_yaml_file_names_a_python_import_path() -> None:
    pattern = re.compile(r"minibehavior_abil\.\w+")
    files = [*tasks_dir().rglob("*.yaml"), *knowledge_dir().rglob("*.yaml")]
    named = [f"{p}: {m.group(0)}" for p in files for m in pattern.finditer(p.read_text(encoding="utf-8"))]
    assert files and named == []


def test_an_edit_to_a_domain_package_changes_only_that_domains_keys(tmp_path: Path, monkeypatch) -> None:
    """The package ``__init__`` reaches BabyAI's package to register it, so every import closure holds it; the
    keys leave it out of the code of the domains and learners none of whose roots is in it."""
    import dataclasses

    from minibehavior_abil.runner import keys

    graph = keys.package_graph()
    edited = tmp_path / "task.py"
    edited.write_bytes(graph.files["minibehavior_abil.babyai.task"].read_bytes() + b"\n# an edit\n")
    files = {**graph.files, "minibehavior_abil.babyai.task": edited}

    def digests() -> tuple[str, ...]:
        for cached in (keys.demos_code, keys.evaluation_code, keys.learner_code):
            cached.cache_clear()
        return (
            keys.demos_code("installing_a_printer"),
            keys.evaluation_code(),
            keys.learner_code("bc"),
            keys.demos_code("goto", "babyai"),
            keys.evaluation_code("babyai"),
            keys.learner_code("bot"),
        )

    before = digests()
    monkeypatch.setattr(keys, "package_graph", lambda: dataclasses.replace(graph, files=files))
    after = digests()
    monkeypatch.undo()
    digests()  # the caches hold the package's own digests again
    assert before[:3] == after[:3]  # Mini-BEHAVIOR's demonstrations, evaluation and BC: unchanged
    assert all(b != a for b, a in zip(before[3:], after[3:], strict=True))  # BabyAI's and the bot's: changed
