"""A task's reference knowledge: the shipped knowledge base its demonstrations are made from, pinned by digest.

Demonstrations always come from the reference knowledge (the expert reads the shipped ``knowledge/<task>.yaml``)
or from a dataset the user names; a knowledge base a user edits or perturbs is only ever the learner's. So that
an edit is never checked against demonstrations that follow it, every dataset records the digest of the
knowledge base that made it (:func:`reference_record`, kept under ``reference_knowledge`` in the dataset's
manifest metadata), and ``abil-bench check-knowledge --kb FILE`` compares it with the file under test.

>>> record = reference_record("installing_a_printer")
>>> sorted(record), record["file"]
(['domain_sha256', 'file', 'sha256'], 'installing_a_printer.yaml')
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from minibehavior_abil.files import sha256_file
from minibehavior_abil.resources import knowledge_dir, knowledge_file

METADATA_KEY = "reference_knowledge"
"""The key of a dataset manifest's metadata that pins the knowledge base the demonstrations were made with."""


def reference_record(task: str) -> dict[str, Any]:
    """``{"file", "sha256", "domain_sha256"}`` of task ``task``'s shipped knowledge base (and the domain file
    beside it: ``knowledge/_domain.yaml``, or the suite folder's)."""
    path = knowledge_file(task)
    domain = path.parent / "_domain.yaml"
    if not domain.is_file():
        domain = knowledge_dir() / "_domain.yaml"
    return {
        "file": _relative(path),
        "sha256": sha256_file(path) if path.is_file() else "",
        "domain_sha256": sha256_file(domain) if domain.is_file() else "",
    }


def _relative(path: Path) -> str:
    try:
        return str(path.relative_to(knowledge_dir()))
    except ValueError:
        return str(path)
