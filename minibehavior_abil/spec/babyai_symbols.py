"""The BabyAI suite's knowledge symbols (``symbols:`` of ``knowledge/babyai/_domain.yaml``).

The vocabulary, slot categories, goals and initial states are in :mod:`minibehavior_abil.spec.babyai_slots`;
the task specs are :mod:`minibehavior_abil.spec.babyai`'s. See docs/babyai.md.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from minibehavior_abil.spec import babyai, babyai_slots
from minibehavior_abil.spec.babyai_categories import colour_factor, kind_factor
from minibehavior_abil.spec.fsm.initial import InitialStateError
from minibehavior_abil.spec.knowledge.symbols import Symbols


def _initial_states(spec: Any, atoms: Sequence[tuple[str, ...]]) -> list[frozenset[tuple[str, ...]]]:
    try:
        return babyai_slots.initial_states(spec, atoms)
    except ValueError as exc:
        raise InitialStateError(str(exc)) from None


def babyai_symbols(catalog: Any = None) -> Symbols:
    """The BabyAI suite's :class:`Symbols` (``catalog`` is unused: BabyAI has no object catalog)."""
    types = babyai_slots.CATEGORY_TYPES
    return Symbols(
        name="babyai",
        predicate_arity=babyai_slots.PREDICATE_ARITY,
        arg_types=("item", "door", "token", "object"),
        category_names=lambda: list(types),
        category_type=types.get,
        category_problem=lambda cat, pred: None,
        untrackable=(),
        task_keys=babyai.task_keys,
        variant_names=babyai.variant_names,
        load_task=babyai.load_babyai_task,
        initial_states=_initial_states,
        same_category_pairs=True,  # matches (o m): an object and the description row of it share the category
        # fits (k m): a key and the description of its door share the colour; matches (o m): an object and
        # its description share the category, or the kind (any_key); static relations need a shared factor
        category_factors=(colour_factor(), kind_factor()),
        interactions_act_in_front=True,  # minigrid's pickup and toggle act on the front cell
    )
