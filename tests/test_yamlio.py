"""YAML is parsed once, with libyaml where PyYAML has it: the same data and key lines as the pure-Python parser.

Parameterised over every YAML file under ``tasks/`` and ``knowledge/`` (a new file is checked with no edits),
and over malformed texts whose error must name the same line whichever parser reads them.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from minibehavior_abil.resources import knowledge_dir, tasks_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.yamlio import FAST_LOADER, load_yaml

ROOT = tasks_dir().parent
FILES = sorted([*tasks_dir().rglob("*.yaml"), *knowledge_dir().rglob("*.yaml")])
HAS_LIBYAML = hasattr(yaml, "CSafeLoader")
LOADERS = [yaml.SafeLoader, *([yaml.CSafeLoader] if HAS_LIBYAML else [])]
needs_libyaml = pytest.mark.skipif(not HAS_LIBYAML, reason="PyYAML built without libyaml")


def test_the_fast_loader_is_libyaml_when_present() -> None:
    assert FAST_LOADER is (yaml.CSafeLoader if HAS_LIBYAML else yaml.SafeLoader)
    assert len(FILES) > 40  # the glob found the shipped files (tasks, suites, BabyAI, knowledge)


@needs_libyaml
@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(ROOT)) for p in FILES])
def test_libyaml_and_pure_python_give_the_same_data_and_lines(path: Path) -> None:
    fast_data, fast_lines = load_yaml(path, loader=yaml.CSafeLoader)
    slow_data, slow_lines = load_yaml(path, loader=yaml.SafeLoader)
    assert fast_data == slow_data
    assert fast_data == yaml.safe_load(path.read_text(encoding="utf-8"))  # what the two-pass loader returned
    assert fast_lines.lines == slow_lines.lines
    assert len(fast_lines.lines) > 1  # a key path per key: the walk saw the tree


# (case id, text, expected line): each must fail with that line under every loader
MALFORMED = [
    ("mapping value after a key", "a: 1\nb:\n  c: 2\n  extra: : here\n", 4),
    ("unclosed flow list", "a: 1\nb: [1, 2\nc: 3\n", 3),
    ("tab indentation", "a: 1\nb:\n\tc: 2\n", 3),
    ("dedented key", "a:\n  b: 1\n c: 2\n", 3),
    ("unclosed quote", "a: 1\nb: 'abc\nc: 2\n", 4),
    ("two documents", "a: 1\n---\nb: 2\n", 2),
    ("unhashable key", "a: 1\n? [1, 2]\n: 2\n", 2),
    ("unsafe tag", "a: 1\nb: !!python/name:os.system x\n", 2),
]


@pytest.mark.parametrize("loader", LOADERS, ids=[loader.__name__ for loader in LOADERS])
@pytest.mark.parametrize(("text", "line"), [c[1:] for c in MALFORMED], ids=[c[0] for c in MALFORMED])
def test_malformed_yaml_names_its_line_with_either_loader(text: str, line: int, loader: type) -> None:
    with pytest.raises(SpecError) as caught:
        load_yaml("broken.yaml", text, loader=loader)
    assert caught.value.line == line
    assert str(caught.value).startswith(f"broken.yaml:{line}: invalid YAML: ")


@pytest.mark.parametrize("loader", LOADERS, ids=[loader.__name__ for loader in LOADERS])
def test_a_duplicate_key_names_both_lines_with_either_loader(loader: type) -> None:
    with pytest.raises(SpecError) as caught:
        load_yaml("dup.yaml", "a: 1\nb:\n  c: 2\n  c: 3\n", loader=loader)
    assert caught.value.line == 4 and caught.value.key == "b.c"
    assert "duplicate key 'c' (first given at line 3)" in str(caught.value)


@pytest.mark.parametrize("loader", LOADERS, ids=[loader.__name__ for loader in LOADERS])
def test_a_merge_key_override_is_not_a_duplicate(loader: type) -> None:
    # One tree gives data and lines: constructing the merge must not make the walk see "x" twice.
    data, lines = load_yaml("merge.yaml", "base: &b {x: 1, y: 2}\nother:\n  <<: *b\n  x: 3\n", loader=loader)
    assert data == {"base": {"x": 1, "y": 2}, "other": {"x": 3, "y": 2}}
    assert lines.line(("other", "x")) == 4 and lines.line(("other", "y")) == 2


def test_a_real_file_error_names_the_line_with_either_loader(tmp_path: Path) -> None:
    lines = (tasks_dir() / "installing_a_printer.yaml").read_text(encoding="utf-8").splitlines()
    bad = next(i for i, line in enumerate(lines) if line.startswith("max_steps:"))
    lines[bad] += ": 40"  # "max_steps: 30: 40": a mapping value where none is allowed
    path = tmp_path / "installing_a_printer.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    for loader in LOADERS:
        with pytest.raises(SpecError) as caught:
            load_yaml(path, loader=loader)
        assert caught.value.line == bad + 1, loader.__name__
        assert str(caught.value).startswith(f"{path}:{bad + 1}: invalid YAML: mapping values are not allowed")
