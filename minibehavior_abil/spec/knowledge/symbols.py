"""What a knowledge domain is grounded against: a suite's predicate vocabulary, categories and task specs.

A knowledge domain (``_domain.yaml``) names, under ``domain:``, the registered domain whose factory returns
its :class:`Symbols`; without it the domain is Mini-BEHAVIOR's (:mod:`minibehavior_abil.spec.minibehavior_symbols`:
the engine's vocabulary, the object catalog, ``tasks/*.yaml``). Another domain (BabyAI:
``knowledge/babyai/_domain.yaml`` says ``domain: babyai``) has its own, so its knowledge bases are checked
against its vocabulary, its row slots and its initial states, with no domain-specific code in the loader or
the grounding. The same symbols are a suite's task index (its ``domain:``): the task keys and variants the suite
loader checks a suite file against.

Each domain registers its factory with :func:`register_symbols` when the package is imported (the package
``__init__``; BabyAI's in :mod:`minibehavior_abil.babyai.registration`), as gymnasium ids are registered: the
knowledge loader and the suite loader, in this layer, find a domain by its key and import none of the
domain's code. The runner's wiring of the same domains (env builder, expert, adapter) is
:mod:`minibehavior_abil.domains`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

Fact = tuple[str, ...]
DEFAULT_DOMAIN = "minibehavior"
"""The domain of a knowledge domain file or a suite file without ``domain:``."""


@dataclass(frozen=True)
class Symbols:
    """A suite's symbols, as the knowledge loader and the FSM grounding need them.

    ``predicate_arity`` is the vocabulary a domain must declare exactly; ``arg_types`` the argument types
    predicates and operator parameters may use (``object`` accepts every type); ``category_type(cat)`` the
    type of a category (``None``: unknown); ``category_problem(cat, pred)`` why a category may not be an
    argument of ``pred`` (``None``: it may); ``untrackable`` predicates change with every move of the agent.
    ``task_keys``, ``variant_names`` and ``load_task`` give the task specs (with ``key``, ``variant``,
    ``instances()``, ``objects_by_category()``, ``grounded_goal()`` and ``goal_text``), and
    ``initial_states(spec, atoms)`` the symbolic states a variant can start in; ``same_category_pairs`` and
    ``category_factors`` inputs of ABIL's perception, ``interactions_act_in_front`` a rule of its agent.
    """

    name: str
    predicate_arity: Mapping[str, int]
    arg_types: tuple[str, ...]
    category_names: Callable[[], Sequence[str]]
    category_type: Callable[[str], str | None]
    category_problem: Callable[[str, str], tuple[str, Sequence[str] | None] | None]
    untrackable: tuple[str, ...]
    task_keys: Callable[[], list[str]]
    variant_names: Callable[[str], list[str]]
    load_task: Callable[[str, str], Any]
    initial_states: Callable[[Any, Sequence[Fact]], list[frozenset[Fact]]]
    same_category_pairs: bool = False
    """Perception's pair head also reads whether its two rows have the same category (BabyAI: an object and
    the mission's description row of it, whose category is the described colour and kind)."""
    category_factors: tuple[tuple[int, ...], ...] = ()
    """Factors shared across categories, one table per factor: the factor's value per category index (0: the
    category has none). Perception's pair head reads, per factor, whether its two rows share a nonzero value
    (BabyAI: the colour, so a key and the description of the door of its colour share one input; and the
    kind). Declaring factors also declares that a static relation between two rows (``fits``, ``matches``)
    holds only through a shared category or factor."""
    interactions_act_in_front: bool = False
    """An interaction acts on the cell in front of the agent only (BabyAI's pickup and toggle), so ABIL's agent
    lets an operator that faces its target (or a cell beside it) interact only while it does."""


SymbolsFactory = Callable[[Any], Symbols]
"""``factory(catalog) -> Symbols`` (``catalog``: Mini-BEHAVIOR's object catalog, or ``None`` for the shipped one)."""

_FACTORIES: dict[str, SymbolsFactory] = {}


def register_symbols(domain: str, factory: SymbolsFactory) -> None:
    """Register the symbols factory of ``domain`` (idempotent: a second registration replaces the first)."""
    _FACTORIES[domain] = factory


def domain_keys() -> tuple[str, ...]:
    """The registered domains, in registration order."""
    return tuple(_FACTORIES)


def load_symbols(domain: str, catalog: Any = None) -> Symbols:
    """The :class:`Symbols` of the registered ``domain`` (its factory called with ``catalog``).

    Raises:
        KeyError: ``domain`` is not registered (:func:`domain_keys` are the valid ones).
    """
    factory = _FACTORIES.get(domain)
    if factory is None:
        raise KeyError(domain)
    return factory(catalog)
