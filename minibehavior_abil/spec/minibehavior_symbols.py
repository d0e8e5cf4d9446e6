"""Mini-BEHAVIOR's knowledge symbols: the default ``symbols:`` of a knowledge domain.

The vocabulary is ``spec/vocabulary.py``'s, the categories the object catalog's, the task specs
``tasks/*.yaml`` and the initial states :func:`minibehavior_abil.spec.fsm.initial.initial_states`. It lives
beside the task specs it serves, not in ``spec/knowledge``, which the FSM grounding builds on. The package
``__init__`` registers it as the ``minibehavior`` domain's (:func:`~minibehavior_abil.spec.knowledge.symbols.register_symbols`),
so this module imports its sources only when the factory runs: importing the package loads no task spec.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from minibehavior_abil.spec.knowledge.symbols import Symbols


def minibehavior_symbols(catalog: Any = None) -> Symbols:
    """Mini-BEHAVIOR's :class:`Symbols` (``catalog``: the object catalog, by default the shipped one)."""
    from minibehavior_abil.spec.catalog import load_catalog
    from minibehavior_abil.spec.fsm.initial import initial_states
    from minibehavior_abil.spec.task import load_task, task_keys, variant_names
    from minibehavior_abil.spec.vocabulary import ABILITIES, PREDICATE_ARITY

    def current() -> Any:  # the catalog is read when a knowledge base needs it, not when the domain loads
        return catalog or load_catalog()

    def category_type(cat: str) -> str | None:
        if cat not in current():
            return None
        return "furniture" if current()[cat].furniture else "item"

    def category_problem(cat: str, pred: str) -> tuple[str, Sequence[str]] | None:
        if pred in ABILITIES and pred not in current()[cat].abilities:
            return f"category {cat!r} has no ability {pred!r}", current()[cat].abilities
        return None

    return Symbols(
        name="minibehavior",
        predicate_arity=PREDICATE_ARITY,
        arg_types=("item", "furniture", "object"),
        category_names=lambda: current().names(),
        category_type=category_type,
        category_problem=category_problem,
        untrackable=("inreach",),
        task_keys=task_keys,
        variant_names=variant_names,
        load_task=load_task,
        initial_states=lambda spec, atoms: initial_states(spec, current(), atoms),
    )
