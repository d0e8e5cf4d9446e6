"""The BabyAI suite's knowledge symbols (``symbols:`` of ``knowledge/babyai/_domain.yaml``).

The vocabulary, slot categories, goals and initial states are in :mod:`minibehavior_abil.babyai.vocabulary`;
the task specs are :mod:`minibehavior_abil.babyai.task`'s. See docs/babyai.md. The package's import registers
:func:`babyai_symbols` as the ``babyai`` domain's (:mod:`minibehavior_abil.babyai.registration`), so this module
imports the task specs only when the factory runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from minibehavior_abil.babyai import vocabulary
from minibehavior_abil.spec.knowledge.symbols import Symbols


def _initial_states(spec: Any, atoms: Sequence[tuple[str, ...]]) -> list[frozenset[tuple[str, ...]]]:
    from minibehavior_abil.spec.fsm.initial import InitialStateError

    try:
        return vocabulary.initial_states(spec, atoms)
    except ValueError as exc:
        raise InitialStateError(str(exc)) from None


def babyai_symbols(catalog: Any = None) -> Symbols:
    """The BabyAI suite's :class:`Symbols` (``catalog`` is unused: BabyAI has no object catalog)."""
    from minibehavior_abil.babyai import task

    types = vocabulary.CATEGORY_TYPES
    return Symbols(
        name="babyai",
        predicate_arity=vocabulary.PREDICATE_ARITY,
        arg_types=("item", "door", "token", "object"),
        category_names=lambda: list(types),
        category_type=types.get,
        category_problem=lambda cat, pred: None,
        untrackable=(),
        task_keys=task.task_keys,
        variant_names=task.variant_names,
        load_task=task.load_babyai_task,
        initial_states=_initial_states,
        same_category_pairs=True,  # matches (o m): an object and the description row of it share the category
        # fits (k m): a key and the description of its door share the colour; matches (o m): an object and
        # its description share the category, or the kind (any_key); static relations need a shared factor
        category_factors=(vocabulary.colour_factor(), vocabulary.kind_factor()),
        interactions_act_in_front=True,  # minigrid's pickup and toggle act on the front cell
    )
