"""Register the BabyAI domain when the package is imported: every (task, variant) with gymnasium, beside the
Mini-BEHAVIOR ids (namespace ``AbilBabyAI``), and its knowledge symbols with the knowledge and suite loaders
(:func:`~minibehavior_abil.spec.knowledge.symbols.register_symbols`, domain ``babyai``).

Registration reads only the ids each file declares
(:func:`~minibehavior_abil.babyai.ids.declared_babyai_ids`), so it is cheap and never raises: a broken task
file is registered under the ids it declares (``gymnasium.make`` of one raises the file's
:class:`~minibehavior_abil.spec.errors.SpecError`, as for Mini-BEHAVIOR), and ``abil-bench validate`` reports
it; a file without a ``name`` declares no id and is not registered.
"""

from __future__ import annotations

from minibehavior_abil.babyai.ids import babyai_task_files, declared_babyai_ids
from minibehavior_abil.babyai.symbols import babyai_symbols
from minibehavior_abil.env.registration import register_declared
from minibehavior_abil.spec.knowledge.symbols import register_symbols

DOMAIN = "babyai"
"""The domain key (``domain: babyai`` in the suite file and in ``knowledge/babyai/_domain.yaml``)."""

ENTRY_POINT = "minibehavior_abil.babyai.env:BabyAIEnv"


def register_babyai() -> list[str]:
    """Register the BabyAI symbols and the ids of every BabyAI task file; idempotent. Returns the ids, by task,
    then variant order."""
    register_symbols(DOMAIN, babyai_symbols)
    return register_declared(((path, declared_babyai_ids(path)) for path in babyai_task_files()), ENTRY_POINT)
