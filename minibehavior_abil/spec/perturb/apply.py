"""Perturbed knowledge bases: apply a seeded :class:`Perturbation` to a task's KB and validate the result.

``severity`` operations of the kind are applied one after another. For each, the operation's sites in the
current KB are shuffled by a generator seeded with ``(seed, kind)`` (so severity 2 starts with severity 1's
draw) and tried in that order: the first site whose result parses and grounds on every variant of the task is
kept; every rejected site is recorded with the validation error. When no site is left (or ``max_draws`` were
tried) the perturbation is impossible for this KB: :class:`PerturbationError` carries the reasons.

>>> result = perturb_knowledge("installing_a_printer", Perturbation.parse("drop_edge:1:0"))
>>> len(result.applied), result.kb.task
(1, 'installing_a_printer')
>>> knowledge_for("installing_a_printer", "") is load_knowledge("installing_a_printer")
True
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from minibehavior_abil.resources import knowledge_file
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.fsm.machine import ground_fsm
from minibehavior_abil.spec.gym_ids import BASE
from minibehavior_abil.spec.knowledge.domain import Domain
from minibehavior_abil.spec.knowledge.kb import KnowledgeBase, load_knowledge, parse_knowledge_file
from minibehavior_abil.spec.perturb.kinds import Kind, Perturbation, load_kinds
from minibehavior_abil.spec.perturb.operations import OPERATIONS, Context
from minibehavior_abil.spec.yamlio import load_yaml

__all__ = [
    "PerturbationError",
    "PerturbedKnowledge",
    "context_of",
    "grounded_signature",
    "knowledge_for",
    "perturb_knowledge",
    "validated",
]


class PerturbationError(ValueError):
    """No valid draw of a perturbation exists for a KB; ``rejected`` holds ``(draw, reason)`` pairs."""

    def __init__(self, message: str, rejected: tuple[tuple[str, str], ...] = ()) -> None:
        super().__init__(message)
        self.rejected = rejected


@dataclass(frozen=True)
class PerturbedKnowledge:
    """A validated perturbed KB, what was applied (one line per operation) and the draws rejected on the way."""

    perturbation: Perturbation
    kb: KnowledgeBase
    applied: tuple[str, ...]
    rejected: tuple[tuple[str, str], ...]
    text: str


def _rng(perturbation: Perturbation) -> np.random.Generator:
    return np.random.default_rng([perturbation.seed, zlib.crc32(perturbation.kind.encode())])


def context_of(kb: KnowledgeBase) -> Context:
    # The task and its categories' types come from the KB's own domain (its suite's symbols), so a BabyAI KB
    # is perturbed against the BabyAI task file and slot categories, not Mini-BEHAVIOR's catalog.
    symbols = kb.domain.symbols
    base = symbols.load_task(kb.task, BASE)
    return Context(kb, {cat: symbols.category_type(cat) for cat in base.objects_by_category()})


def validated(path: Path, data: dict, label: str, domain: Domain) -> tuple[KnowledgeBase, tuple]:
    """Parse and validate KB data like a knowledge file of ``domain`` (grounding every variant); also its
    signature."""
    text = yaml.safe_dump(data, sort_keys=False, width=120)
    kb = parse_knowledge_file(Path(f"{path} [{label}]"), text, domain=domain)
    assert isinstance(kb, KnowledgeBase)
    return kb, grounded_signature(kb)  # grounding is the rest of the validation


def grounded_signature(kb: KnowledgeBase) -> tuple:
    """What a learner sees of a KB on every variant: atoms, states and edges in priority order.

    Grounds (and so validates) every variant. Two KBs with equal signatures ground to the same FSMs (node
    names aside), so ABIL would behave the same.
    """
    out = []
    symbols = kb.domain.symbols
    for variant in symbols.variant_names(kb.task):
        fsm = ground_fsm(kb, symbols.load_task(kb.task, variant))
        edges = tuple(
            (fsm.states[e.src], fsm.states[e.dst], e.operator, e.args, e.effect_actions) for e in fsm.edges
        )
        out.append(
            (
                fsm.atoms,
                frozenset(fsm.states),
                edges,
                frozenset(fsm.states[s] for s in fsm.initial_states),
                frozenset(fsm.states[s] for s in fsm.accepting_states),
            )
        )
    return tuple(out)


def _one_operation(
    kind: Kind,
    kb: KnowledgeBase,
    data: dict,
    rng: np.random.Generator,
    path: Path,
    label: str,
    max_draws: int,
    seen: list[tuple],
) -> tuple[KnowledgeBase, dict, str, list]:
    """Draw sites of one operation until a valid result: (kb, data, description, rejected draws).

    ``seen`` holds the grounded signatures (:func:`grounded_signature`) of the KB before each operation: a
    draw that grounds to one of them (a precondition that already held, swapping two edges back) is no
    perturbation and is rejected.
    """
    operation = OPERATIONS[kind.operation]
    sites = operation.sites(context_of(kb), kind.params)
    rejected: list[tuple[str, str]] = []
    for position in rng.permutation(len(sites))[:max_draws]:
        new_data, description = operation.apply(data, sites[int(position)], kb)
        try:
            new_kb, signature = validated(path, new_data, label, kb.domain)
        except SpecError as exc:
            rejected.append((description, exc.message if exc.key is None else f"{exc.key}: {exc.message}"))
            continue
        if signature in seen:
            rejected.append((description, "grounds to the same FSM as before (no effective change)"))
            continue
        return new_kb, new_data, description, rejected
    why = "it has no site for it" if not sites else f"all {min(len(sites), max_draws)} draws were invalid"
    raise PerturbationError(
        f"{label} cannot be applied to the {kb.task} knowledge base: {why}", tuple(rejected)
    )


def perturb_knowledge(key: str, perturbation: Perturbation) -> PerturbedKnowledge:
    """The KB of task ``key`` with ``perturbation`` applied and validated (see the module docstring).

    Raises:
        SpecError: unknown kind (listing the valid ones) or an invalid original KB.
        PerturbationError: no valid draw exists; its ``rejected`` says why each draw failed.
    """
    kinds = load_kinds()
    kind = kinds.get(perturbation.kind)
    path = knowledge_file(key)  # knowledge/<key>.yaml, or the one of its suite's folder (knowledge/babyai/)
    kb = load_knowledge(key)
    data, _ = load_yaml(path)
    rng, seen = _rng(perturbation), [grounded_signature(kb)]
    applied: list[str] = []
    rejected: list[tuple[str, str]] = []
    for _ in range(perturbation.severity):
        try:
            kb, new_data, description, refused = _one_operation(
                kind, kb, data, rng, path, perturbation.label, kinds.max_draws, seen
            )
        except PerturbationError as exc:
            raise PerturbationError(str(exc), (*rejected, *exc.rejected)) from None
        seen.append(grounded_signature(kb))
        data = new_data
        applied.append(description)
        rejected.extend(refused)
    text = yaml.safe_dump(data, sort_keys=False, width=120)
    return PerturbedKnowledge(perturbation, kb, tuple(applied), tuple(rejected), text)


@lru_cache(maxsize=1024)
def try_perturbation(key: str, label: str) -> PerturbedKnowledge | PerturbationError:
    """:func:`perturb_knowledge` for ``KIND:SEVERITY:SEED`` text, cached; an impossible one is returned."""
    try:
        return perturb_knowledge(key, Perturbation.parse(label))
    except PerturbationError as exc:
        return exc


def knowledge_for(key: str, perturbation: str = "") -> KnowledgeBase:
    """The KB a learner uses: task ``key``'s as written, or perturbed by ``KIND:SEVERITY:SEED`` text.

    Raises:
        PerturbationError: the perturbation has no valid draw for this KB.
        ValueError, SpecError: malformed text or an unknown kind.
    """
    if not perturbation:
        return load_knowledge(key)
    result = try_perturbation(key, perturbation)
    if isinstance(result, PerturbationError):
        raise result
    return result.kb
