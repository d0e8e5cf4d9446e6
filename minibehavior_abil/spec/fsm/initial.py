"""The initial symbolic states of a task: the tracked atoms' truth at reset, derived from the task's init.

The sampler makes the init atoms true and places everything else at random, so some tracked atoms are known at
reset (``(inhand x)`` is false, ``(ontop book_3 shelf_0)`` true) and some are not (whether two boards lie side by
side, or an item inside a box also counts as on top of it). Each item's *chain* of placements (``x ontop
plate_2``, ``plate_2 ontop countertop_0``) decides the spatial atoms; a category target (``(ontop ?h plate)``)
stands for each of its instances in turn. An atom whose truth differs between the possibilities, or that the
placement leaves open, is *free*: the initial states are every assignment of the free atoms (a symmetric
relation's two directions change together). Ability states follow init (default false) and the reset dynamics.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.task import TaskSpec

Fact = tuple[str, ...]
Chain = tuple[tuple[str, str], ...]
SYMMETRIC = ("nextto", "atsamelocation")
MAX_FREE = 12


class InitialStateError(ValueError):
    """Too many tracked atoms have a random truth at reset."""


class _Init:
    """A task's init grouped per object: placements (relation, target) and ability values."""

    def __init__(self, spec: TaskSpec, catalog: Catalog) -> None:
        self.catalog = catalog
        self.category = dict(spec.instances())
        self.by_category = spec.objects_by_category()
        self.placement: dict[str, tuple[str, str]] = {}
        self.states: dict[tuple[str, str], bool] = {}
        for expr in spec.init:
            for atom in logic.conjuncts(logic.ground(expr, self.by_category)):
                value = not isinstance(atom, logic.Not)
                fact = (atom.item if isinstance(atom, logic.Not) else atom).fact()  # type: ignore[union-attr]
                if fact[0] in ("ontop", "inside", "under") and len(fact) == 3:
                    self.placement[fact[1]] = (fact[0], fact[2])
                elif fact[0] == "onfloor":
                    self.placement.pop(fact[1], None)
                elif fact[0] != "inroom":
                    self.states[(fact[0], fact[1])] = value
        self.chains = {name: self._chains(name) for name in self.category}

    def furniture(self, name: str) -> bool:
        return self.catalog[self.category[name]].furniture

    def _chains(self, name: str, depth: int = 0) -> list[Chain]:
        if self.furniture(name) or name not in self.placement or depth > 8:
            return [()]
        relation, target = self.placement[name]
        targets = [target] if target in self.category else self.by_category.get(target, [])
        out: list[Chain] = []
        for t in targets:
            below = [()] if self.furniture(t) else self._chains(t, depth + 1)
            out.extend(((relation, t), *rest) for rest in below)
        return out or [()]


def _holder(chain: Chain) -> str | None:
    return chain[-1][1] if chain else None


def _share(a: str, ca: Chain, b: str, cb: Chain, init: _Init) -> bool | None:
    """Whether items ``a`` and ``b`` share a cell (``None``: the placement leaves it open)."""
    if b in (t for _, t in ca) or a in (t for _, t in cb):
        return True
    if _holder(ca) is None or _holder(cb) is None or _holder(ca) != _holder(cb):
        return False
    root_a = ca[-2][1] if len(ca) > 1 else a
    root_b = cb[-2][1] if len(cb) > 1 else b
    if root_a != root_b and ca[-1][0] == cb[-1][0] and ca[-1][0] in ("ontop", "inside"):
        return False  # different top slots / distinct cells of the same furniture
    return None


def _onfloor(a: str, ca: Chain, init: _Init) -> bool | None:
    """Whether ``(onfloor a)`` holds for ``a`` placed by the chain ``ca`` (``None``: it depends on the draw)."""
    if init.furniture(a):
        return False
    if not ca:
        return True
    if ca[0][0] == "ontop":
        return False
    if len(ca) == 1:
        zero = 0 in init.catalog[init.category[ca[0][1]]].levels
        return (not zero) if ca[0][0] == "under" else (False if zero else None)
    return None


def _spatial(fact: Fact, chains: dict[str, Chain], init: _Init) -> bool | None:
    pred, a = fact[0], fact[1]
    b = fact[2] if len(fact) > 2 else ""
    ca = chains.get(a, ())
    if pred == "onfloor":
        return _onfloor(a, ca, init)
    if pred in ("inside", "under"):
        if _holder(ca) != b:
            return False
        return True if ca == ((pred, b),) else None
    if pred == "ontop":
        if init.furniture(b):
            if _holder(ca) != b or ca == (("under", b),):
                return False
            if ca == (("inside", b),):  # inside at the top level is also on top (a box, a sink)
                box = init.catalog[init.category[b]]
                return None if box.top_level in box.contain_levels else False
            return True if all(rel == "ontop" for rel, _ in ca) else None
        if b in (t for _, t in ca):
            return True
        if a in (t for _, t in chains.get(b, ())):
            return False
        return None if _share(a, ca, b, chains.get(b, ()), init) is not False else False
    if pred == "atsamelocation":
        fa, fb = init.furniture(a), init.furniture(b)
        if fa and fb:
            return False
        if fa or fb:
            item, piece = (b, a) if fa else (a, b)
            return _holder(chains.get(item, ())) == piece
        return _share(a, ca, b, chains.get(b, ()), init)
    return None  # nextto: random


def _ability(fact: Fact, init: _Init) -> bool | None:
    state, name = fact
    if state == "frozen":
        if init.furniture(name):
            return False
        values = set()
        for chain in init.chains[name]:
            holder = _holder(chain)
            cold = holder is not None and "cold_source" in init.catalog[init.category[holder]].roles
            values.add((True if chain == (("inside", holder),) else None) if cold else False)
        return values.pop() if len(values) == 1 else None
    value = init.states.get((state, name), False)
    role = {"dusty": "cleaner", "stained": "scrubber", "soaked": "water_source"}.get(state)
    if role is None or value == (state == "soaked"):
        return value
    for other, cat in init.category.items():
        if other == name or role not in init.catalog[cat].roles:
            continue
        if role == "scrubber" and not init.states.get(("soaked", other), False):
            continue
        if role == "water_source" and not init.states.get(("toggled_on", other), False):
            continue
        if _truth(("atsamelocation", name, other), init) is not False:
            return None  # the reset dynamics may change it
    return value


def _truth(fact: Fact, init: _Init) -> bool | None:
    pred = fact[0]
    if pred == "handsfree":
        return True
    if pred in ("inhand", "inreach"):
        return False
    if pred not in ("onfloor", "ontop", "inside", "under", *SYMMETRIC):
        return _ability(fact, init)
    names = [n for n in fact[1:] if not init.furniture(n)]
    values = set()
    for combo in itertools.product(*(init.chains[n] for n in names)):
        values.add(_spatial(fact, dict(zip(names, combo, strict=True)), init))
    return values.pop() if len(values) == 1 else None


def initial_states(spec: TaskSpec, catalog: Catalog, atoms: Sequence[Fact]) -> list[frozenset[Fact]]:
    """Every symbolic state (set of true tracked ``atoms``) the task can start in, in a fixed order."""
    init = _Init(spec, catalog)
    fixed: set[Fact] = set()
    groups: dict[Fact, list[Fact]] = {}
    for fact in atoms:
        value = _truth(fact, init)
        if value is True:
            fixed.add(fact)
        elif value is None:
            key = (fact[0], *sorted(fact[1:])) if fact[0] in SYMMETRIC else fact
            groups.setdefault(key, []).append(fact)
    if len(groups) > MAX_FREE:
        raise InitialStateError(
            f"{len(groups)} tracked atoms have a random truth at reset (at most {MAX_FREE}): "
            + ", ".join("(" + " ".join(k) + ")" for k in groups)
        )
    out = []
    for choice in itertools.product((False, True), repeat=len(groups)):
        state = set(fixed)
        for on, members in zip(choice, groups.values(), strict=True):
            if on:
                state.update(members)
        out.append(frozenset(state))
    return out
