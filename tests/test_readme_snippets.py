"""The python examples of the README and of docs/usage.md (moved there from the README) run as pasted, each as
one block, in a fresh directory.

A block is run after the ``abil-bench`` commands of the shell block just before it in the same section (the
Minari example reads the dataset that ``abil-bench demos`` writes there). Nothing outside the temporary
directory is read: the cache variables are unset and ``HOME`` points into it, so ``~/.minari`` is empty.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
from cli_invoke import invoke

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = (README, ROOT / "docs" / "usage.md")
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def python_blocks(page: Path = README) -> list[tuple[str, list[str]]]:
    """Each python block of ``page`` with the ``abil-bench`` command lines that set it up."""
    if not page.is_file():
        return []
    text = page.read_text(encoding="utf-8")
    blocks, previous_shell, previous_end = [], None, 0
    for match in FENCE.finditer(text):
        language, body = match.group(1), match.group(2)
        if language == "bash":
            previous_shell, previous_end = body, match.end()
        elif language == "python":
            between = text[previous_end : match.start()]
            same_section = previous_shell is not None and not re.search(r"^#", between, re.M)
            setup = [line for line in (previous_shell or "").splitlines() if line.startswith("abil-bench ")]
            blocks.append((body, setup if same_section else []))
    return blocks


BLOCKS = [block for page in PAGES for block in python_blocks(page)]


def test_the_readme_has_the_minari_example_with_its_setup() -> None:
    if not all(page.is_file() for page in PAGES):
        pytest.skip("README.md or docs/usage.md is not part of this checkout")
    minari = [setup for body, setup in BLOCKS if "minari" in body]
    assert minari and any(line.startswith("abil-bench demos ") for line in minari[0])


@pytest.mark.parametrize(("body", "setup"), BLOCKS, ids=[f"block{i}" for i in range(len(BLOCKS))])
def test_a_python_block_of_the_readme_runs_pasted_as_one(body, setup, tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    for variable in ("ABIL_BENCH_CACHE", "MINARI_DATASETS_PATH"):
        monkeypatch.setenv(variable, "")  # recorded, so what the block sets is undone afterwards
        monkeypatch.delenv(variable)
    for line in setup:
        result = invoke(*shlex.split(line.split("#")[0])[1:])
        assert result.exit_code == 0, (line, result.output)
    exec(compile(body, str(README), "exec"), {"__name__": "__readme__"})
    assert capsys.readouterr().out.strip(), "a README example prints what it shows"
