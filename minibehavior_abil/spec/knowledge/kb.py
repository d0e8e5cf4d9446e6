"""Knowledge bases (``knowledge/<task>.yaml``): a lifted finite-state machine over tracked symbolic atoms.

A knowledge base names the atoms perception must ground (``predicates``: lifted templates such as
``(inhand ?b - book hardback)``), the FSM ``nodes`` (name -> condition over those atoms, tested in file order),
the ``initial`` and ``accepting`` nodes, and ``edges`` (operator of ``knowledge/_domain.yaml`` with typed
arguments, an optional ``if`` guard and optional extra ``add``/``del`` effects).

This module holds the file's YAML schema (pydantic, strict), the validated frozen records (:class:`KnowledgeBase`,
:class:`Template`, :class:`Edge`), the checks of the names inside its formulas (categories, predicates, arities,
variables: each returns ``None`` when all is well, else ``(message, valid choices or None)``, so the caller
raises a :class:`~minibehavior_abil.spec.errors.SpecError` at the right key and line), the edges checked against
the nodes, the domain's operator and the tracked atoms and resolved into an :class:`Edge` (operator effects
renamed onto the edge's arguments; :class:`ParseContext` is what a file is checked against), and loading.
Grounding the FSM for every variant to check reachability and that accepting means the goal is
:func:`minibehavior_abil.spec.fsm.machine.check_knowledge_file`. Format and semantics: docs/knowledge.md.

>>> kb = load_knowledge("sorting_books")
>>> kb.initial, kb.accepting, [e.operator for e in kb.edges]
('free', ('done',), ['pick', 'place_on'])
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from minibehavior_abil.resources import knowledge_dir, knowledge_dirs, knowledge_file
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.domain import (
    Domain,
    Execute,
    OperatorSchema,
    load_domain,
    parse_domain_file,
)
from minibehavior_abil.spec.knowledge.symbols import Symbols
from minibehavior_abil.spec.knowledge.syntax import (
    Param,
    SyntaxProblem,
    is_wildcard,
    parse_atoms,
    parse_formula,
    parse_params,
    parse_template,
)
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import ACTION_INDEX, ACTION_NAMES
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

__all__ = ["Edge", "KnowledgeBase", "Template", "knowledge_files", "load_knowledge", "parse_knowledge_file"]


class OperatorUseModel(BaseModel):
    """``operators.<name>`` of a KB file: restrict the operator's actions for this task."""

    model_config = ConfigDict(extra="forbid")

    actions: list[str] = Field(min_length=1)


class EdgeModel(BaseModel):
    """One entry of ``edges``."""

    model_config = ConfigDict(extra="forbid")

    from_: str = Field(alias="from")
    to: str | list[str]
    operator: str
    args: str
    if_: str | None = Field(default=None, alias="if")
    add: str | list[str] | None = None
    del_: str | list[str] | None = Field(default=None, alias="del")
    description: str = ""


class KnowledgeModel(BaseModel):
    """A KB file at the top level."""

    model_config = ConfigDict(extra="forbid")

    task: str
    description: str = ""
    provenance: str = ""
    predicates: list[str] = Field(min_length=1)
    operators: dict[str, OperatorUseModel] = Field(default_factory=dict)
    nodes: dict[str, str] = Field(min_length=1)
    init: list[str] = Field(default_factory=list)
    initial: str
    accepting: list[str] = Field(min_length=1)
    edges: list[EdgeModel] = Field(min_length=1)


@dataclass(frozen=True)
class Template:
    """A tracked predicate template: ``(ontop ?b - book ?s - shelf)`` grounds to one atom per binding."""

    pred: str
    params: tuple[Param, ...]
    text: str


@dataclass(frozen=True)
class Edge:
    """One lifted FSM edge; ``args`` are the operator's arguments, then any auxiliary variables.

    ``pre``, ``add`` and ``delete`` are the operator's, renamed to the edge's variables, plus the edge's own
    extra effects; ``effect_actions`` are action indices (the domain's, restricted by the task's ``operators``).
    """

    index: int
    source: str
    targets: tuple[str, ...]
    operator: str
    args: tuple[Param, ...]
    arity: int
    guard: logic.Expr | None
    pre: logic.Expr | None
    add: tuple[logic.Atom, ...]
    delete: tuple[logic.Atom, ...]
    execute: Execute
    actions: tuple[int, ...]
    effect_actions: tuple[int, ...]
    description: str = ""


@dataclass(frozen=True)
class KnowledgeBase:
    """A validated knowledge base (lifted; ground it with :func:`minibehavior_abil.spec.fsm.machine.ground_fsm`)."""

    task: str
    path: str
    description: str
    predicates: tuple[Template, ...]
    nodes: tuple[tuple[str, logic.Expr], ...]
    initial: str
    accepting: tuple[str, ...]
    edges: tuple[Edge, ...]
    domain: Domain
    lines: LineMap
    init: tuple[logic.Expr, ...] = ()
    """Conditions every initial state satisfies (``init:`` formulas); states violating one are not initial."""

    @property
    def node_names(self) -> tuple[str, ...]:
        """Node names in file (classification) order."""
        return tuple(name for name, _ in self.nodes)

    def fail(self, message: str, path: tuple = (), choices=None) -> SpecError:
        """A :class:`SpecError` about this file at the YAML ``path`` (e.g. ``("edges", 2, "to")``)."""
        key = ".".join(str(p) for p in path) or None
        return SpecError(
            self.path, message, key=key, line=self.lines.line(path) if path else None, choices=choices
        )


Problem = tuple[str, Iterable[str] | None] | None


def _article(kind: str) -> str:
    """``an item``, ``furniture``, ``a door``: a type as the messages name it."""
    if kind == "furniture":
        return kind
    return f"{'an' if kind[:1] in 'aeiou' else 'a'} {kind}"


def check_categories(
    categories: Iterable[str], slot: str, symbols: Symbols, task_categories: list[str], context: str
) -> Problem:
    """Categories of one variable: known to the suite and the task, of the slot's type, allowed by ``context``."""
    for cat in categories:
        kind = symbols.category_type(cat)
        if kind is None:
            return f"unknown category {cat!r}", symbols.category_names()
        if cat not in task_categories:
            return f"the task has no instance of category {cat!r}", task_categories
        if slot != "object" and kind != slot:
            return f"category {cat!r} is {_article(kind)}, but {context} expects {_article(slot)} there", None
        problem = symbols.category_problem(cat, context)
        if problem:
            return problem
    return None


def check_condition(
    expr: logic.Expr, free: set[str], tracked: set[str], symbols: Symbols, task_categories: list[str]
) -> Problem:
    """A node condition or edge guard: bound variables, known categories, tracked predicates, arities."""
    unbound = sorted(logic.free_variables(expr) - free)
    if unbound:
        return (
            f"variable {unbound[0]} is not bound by a quantifier{' or the edge args' if free else ''}",
            None,
        )
    vocabulary = symbols.predicate_arity
    for cat in sorted(logic.quantified_types(expr)):
        if symbols.category_type(cat) is None:
            return f"unknown category {cat!r}", symbols.category_names()
        if cat not in task_categories:
            return f"the task has no instance of category {cat!r}", task_categories
    for atom in logic.iter_atoms(expr):
        if atom.pred == logic.EQUALS:
            if len(atom.args) != 2:
                return f"(= a b) takes 2 arguments, got {len(atom.args)}", None
            continue
        if atom.pred not in vocabulary:
            return f"unknown predicate {atom.pred!r}", vocabulary
        if atom.pred not in tracked:
            return f"predicate {atom.pred!r} is not tracked: add a template for it to predicates", sorted(
                tracked
            )
        if len(atom.args) != vocabulary[atom.pred]:
            return f"({atom.pred} ...) takes {vocabulary[atom.pred]} argument(s), got {len(atom.args)}", None
    return None


def rename(atom: logic.Atom, mapping: Mapping[str, str]) -> logic.Atom:
    """The atom with variables replaced by ``mapping`` (wildcards and unmapped names kept)."""
    return logic.Atom(atom.pred, tuple(mapping.get(a, a) for a in atom.args))


class ParseContext:
    """What a KB file is checked against: the domain and its suite's symbols, the task's categories (over
    every variant), the file's lines."""

    def __init__(self, path: Path, lines: LineMap, domain: Domain, specs: list[Any]):
        self.path, self.lines, self.domain, self.specs = path, lines, domain, specs
        self.symbols = domain.symbols
        self.task_categories = sorted({cat for spec in specs for cat in spec.objects_by_category()})
        self.tracked: set[str] = set()

    def fail(self, where: tuple, message: str, choices=None) -> SpecError:
        return SpecError(
            self.path,
            message,
            key=".".join(str(p) for p in where) or None,
            line=self.lines.line(where),
            choices=choices,
        )


def build_edge(i: int, em: EdgeModel, names: list[str], restrict: dict, ctx: ParseContext) -> Edge:
    """Check edge ``i`` of the file against its nodes, the domain operator and the tracked atoms; resolve it."""
    where = ("edges", i)
    targets = _check_endpoints(em, names, ctx, where)
    op = _edge_operator(em, ctx, where)
    try:
        args = parse_params(em.args)
        guard, add, delete = parse_formula(em.if_), parse_atoms(em.add), parse_atoms(em.del_)
    except SyntaxProblem as exc:
        raise ctx.fail(where, str(exc)) from None
    _check_args(args, op, ctx, where)
    _check_guard_and_effects(guard, add, delete, {var for var, _ in args}, ctx, where)
    mapping = {p: a for (p, _), (a, _) in zip(op.parameters, args, strict=False)}
    actions = restrict.get(em.operator, op.actions)
    effects = tuple(ACTION_INDEX[a] for a in op.effect_actions if a in actions)
    if not effects:
        raise ctx.fail((*where, "operator"), f"the task's actions for {em.operator!r} leave no effect action")
    return Edge(
        i,
        em.from_,
        targets,
        em.operator,
        args,
        len(op.parameters),
        guard,
        None if op.pre is None else logic.substitute(op.pre, mapping),
        tuple(rename(a, mapping) for a in op.add) + add,
        tuple(rename(a, mapping) for a in op.delete) + delete,
        Execute(op.execute.mode, mapping[op.execute.var], op.execute.then),
        tuple(ACTION_INDEX[a] for a in actions),
        effects,
        em.description,
    )


def _check_endpoints(em: EdgeModel, names: list[str], ctx: ParseContext, where: tuple) -> tuple[str, ...]:
    """The edge's ``to`` nodes; ``from`` and every ``to`` must be declared nodes."""
    if em.from_ not in names:
        raise ctx.fail((*where, "from"), f"unknown node {em.from_!r}", names)
    targets = (em.to,) if isinstance(em.to, str) else tuple(em.to)
    for target in targets:
        if target not in names:
            raise ctx.fail((*where, "to"), f"unknown node {target!r}", names)
    return targets


def _edge_operator(em: EdgeModel, ctx: ParseContext, where: tuple) -> OperatorSchema:
    """The domain operator the edge runs; its precondition may only use predicates this KB tracks."""
    if em.operator not in ctx.domain.operators:
        raise ctx.fail((*where, "operator"), f"unknown operator {em.operator!r}", ctx.domain.operators)
    op = ctx.domain.operators[em.operator]
    for atom in () if op.pre is None else logic.iter_atoms(op.pre):
        if atom.pred not in ctx.tracked:
            raise ctx.fail(
                (*where, "operator"),
                f"the precondition of operator {em.operator!r} uses "
                f"{atom.pred!r}, which this knowledge base does not track",
                sorted(ctx.tracked),
            )
    return op


def _check_args(args: tuple[Param, ...], op: OperatorSchema, ctx: ParseContext, where: tuple) -> None:
    if len(args) < len(op.parameters):
        wanted = " ".join(f"{v} - {t[0]}" for v, t in op.parameters)
        raise ctx.fail(
            (*where, "args"),
            f"operator {op.name!r} takes {len(op.parameters)} argument(s) ({wanted}), got {len(args)}",
        )
    for position, (var, cats) in enumerate(args):
        if is_wildcard(var):
            raise ctx.fail((*where, "args"), f"{var}: names starting with ?_ are reserved for del wildcards")
        slot = op.parameters[position][1][0] if position < len(op.parameters) else "object"
        problem = check_categories(cats, slot, ctx.symbols, ctx.task_categories, op.name)
        if problem:
            raise ctx.fail((*where, "args"), f"{var}: {problem[0]}", problem[1])


def _check_guard_and_effects(
    guard: logic.Expr | None,
    add: tuple[logic.Atom, ...],
    delete: tuple[logic.Atom, ...],
    variables: set[str],
    ctx: ParseContext,
    where: tuple,
) -> None:
    if guard is not None:
        problem = check_condition(guard, variables, ctx.tracked, ctx.symbols, ctx.task_categories)
        if problem:
            raise ctx.fail((*where, "if"), problem[0], problem[1])
    for field, atoms in (("add", add), ("del", delete)):
        for atom in atoms:
            effect_problem = _effect_problem(atom, variables, ctx.tracked, field == "del")
            if effect_problem:
                raise ctx.fail((*where, field), effect_problem)


def _effect_problem(atom: logic.Atom, variables: set[str], tracked: set[str], wildcards: bool) -> str | None:
    if atom.pred not in tracked:
        return f"effect on {atom.pred!r}, which this knowledge base does not track"
    for arg in atom.args:
        if arg.startswith("?") and arg not in variables and not (wildcards and is_wildcard(arg)):
            return f"variable {arg} is not an argument of the edge"
    return None


def _templates(model: KnowledgeModel, ctx: ParseContext) -> tuple[Template, ...]:
    out = []
    for i, text in enumerate(model.predicates):
        where = ("predicates", i)
        try:
            pred, params = parse_template(text)
        except SyntaxProblem as exc:
            raise ctx.fail(where, str(exc)) from None
        if pred not in ctx.domain.predicates:
            raise ctx.fail(where, f"unknown predicate {pred!r}", ctx.domain.predicates)
        if pred in ctx.symbols.untrackable:  # no FSM edge could explain a change at every turn
            raise ctx.fail(where, f"{pred} changes with every move of the agent and cannot be tracked")
        slots = ctx.domain.predicates[pred]
        if len(params) != len(slots):
            raise ctx.fail(where, f"({pred} ...) takes {len(slots)} argument(s), got {len(params)}")
        for (var, cats), slot in zip(params, slots, strict=True):
            problem = check_categories(cats, slot, ctx.symbols, ctx.task_categories, pred)
            if problem:
                raise ctx.fail(where, f"{var}: {problem[0]}", problem[1])
        out.append(Template(pred, params, text))
        ctx.tracked.add(pred)
    return tuple(out)


def _closed_condition(text: str, where: tuple[str | int, ...], ctx: ParseContext, missing: str) -> logic.Expr:
    """A formula with no free variables over tracked atoms (a node's condition, an ``init`` formula), or the
    file's error at ``where`` (``missing`` when the text is empty)."""
    try:
        expr = parse_formula(text)
    except SyntaxProblem as exc:
        raise ctx.fail(where, str(exc)) from None
    if expr is None:
        raise ctx.fail(where, missing)
    problem = check_condition(expr, set(), ctx.tracked, ctx.symbols, ctx.task_categories)
    if problem:
        raise ctx.fail(where, problem[0], problem[1])
    return expr


def _nodes(model: KnowledgeModel, ctx: ParseContext) -> tuple[tuple[str, logic.Expr], ...]:
    out = [
        (name, _closed_condition(text, ("nodes", name), ctx, "a node needs a condition"))
        for name, text in model.nodes.items()
    ]
    names = [n for n, _ in out]
    if model.initial not in names:
        raise ctx.fail(("initial",), f"unknown node {model.initial!r}", names)
    for i, name in enumerate(model.accepting):
        if name not in names:
            raise ctx.fail(("accepting", i), f"unknown node {name!r}", names)
    return tuple(out)


def _operator_actions(model: KnowledgeModel, ctx: ParseContext) -> dict[str, tuple[str, ...]]:
    out = {}
    for name, use in model.operators.items():
        if name not in ctx.domain.operators:
            raise ctx.fail(("operators", name), f"unknown operator {name!r}", ctx.domain.operators)
        allowed = ctx.domain.operators[name].actions
        for i, action in enumerate(use.actions):
            if action not in ACTION_INDEX:
                raise ctx.fail(("operators", name, "actions", i), f"unknown action {action!r}", ACTION_NAMES)
            if action not in allowed:
                raise ctx.fail(
                    ("operators", name, "actions", i),
                    f"action {action!r} is not allowed for operator {name!r} by the domain",
                    allowed,
                )
        out[name] = tuple(use.actions)
    return out


def _check_reachable(
    kb_nodes: list[str], initial: str, accepting: list[str], edges: list[Edge], ctx: ParseContext
) -> None:
    seen, frontier = {initial}, [initial]
    while frontier:
        node = frontier.pop()
        for edge in edges:
            if edge.source == node:
                for target in edge.targets:
                    if target not in seen:
                        seen.add(target)
                        frontier.append(target)
    if not seen & set(accepting):
        raise ctx.fail(("accepting",), f"no accepting node is reachable from the initial node {initial!r}")
    for name in kb_nodes:
        if name not in seen:
            raise ctx.fail(("nodes", name), f"node {name!r} is unreachable from the initial node {initial!r}")


def _specs_for(task: str, domain: Domain, path: Path, lines: LineMap) -> list:
    symbols = domain.symbols
    if task not in symbols.task_keys():
        raise SpecError(
            path,
            f"unknown task {task!r}",
            key="task",
            line=lines.line(("task",)),
            choices=symbols.task_keys(),
        )
    return [symbols.load_task(task, variant) for variant in symbols.variant_names(task)]


def _init_conditions(model: KnowledgeModel, ctx: ParseContext) -> tuple[logic.Expr, ...]:
    """The ``init`` formulas: conditions every initial state satisfies, over tracked atoms."""
    return tuple(
        _closed_condition(text, ("init", i), ctx, "an init condition needs a formula")
        for i, text in enumerate(model.init)
    )


def _domain_for(path: Path, text: str | None, catalog: Catalog | None) -> Domain:
    """The domain a knowledge file is checked against: the ``_domain.yaml`` beside it, else the package's."""
    local = path.parent / "_domain.yaml"
    if text is None and local.is_file():
        return parse_domain_file(local, None, catalog)
    if catalog is None:
        return load_domain()
    return parse_domain_file(knowledge_dir() / "_domain.yaml", None, catalog)


def parse_knowledge_file(
    path: str | Path,
    text: str | None = None,
    catalog: Catalog | None = None,
    domain: Domain | None = None,
) -> KnowledgeBase | Domain:
    """Parse and validate a knowledge file (or ``text`` standing for it), without grounding it.

    A file whose name starts with ``_`` is the domain (returns a :class:`Domain`). Otherwise the KB is
    checked against ``domain`` if given (an edited copy of a KB keeps the domain of the KB it copies, whatever
    its stand-in path), else ``_domain.yaml`` (the one next to the file, else the package's), its suite's
    symbols (Mini-BEHAVIOR's: the catalog, given or the package's) and every variant of its task. Grounding
    every variant (the search and its checks) is :func:`minibehavior_abil.spec.fsm.machine.check_knowledge_file`.
    """
    path = Path(path)
    if path.name.startswith("_"):
        return parse_domain_file(path, text, catalog)
    domain = domain or _domain_for(path, text, catalog)
    data, lines = load_yaml(path, text)
    model = validate_model(KnowledgeModel, data, path, lines)
    if text is None and model.task != path.stem:
        message = f"task {model.task!r} must equal the file name {path.stem!r}"
        raise SpecError(path, message, key="task", line=lines.line(("task",)))
    specs = _specs_for(model.task, domain, path, lines)
    ctx = ParseContext(path, lines, domain, specs)
    templates, nodes = _templates(model, ctx), _nodes(model, ctx)
    init = _init_conditions(model, ctx)
    restrict = _operator_actions(model, ctx)
    names = [n for n, _ in nodes]
    edges = [build_edge(i, em, names, restrict, ctx) for i, em in enumerate(model.edges)]
    _check_reachable(names, model.initial, model.accepting, edges, ctx)
    return KnowledgeBase(
        model.task,
        str(path),
        model.description,
        templates,
        nodes,
        model.initial,
        tuple(model.accepting),
        tuple(edges),
        domain,
        lines,
        init,
    )


def knowledge_files() -> list[Path]:
    """Every Mini-BEHAVIOR task knowledge file (``_domain.yaml`` excluded), sorted (other suites keep theirs in
    ``knowledge/<suite>/``)."""
    chosen: dict[str, Path] = {}
    for folder in knowledge_dirs():  # one per key, the first data root's (resources.knowledge_file)
        for path in sorted(folder.glob("*.yaml")):
            if not path.name.startswith("_"):
                chosen.setdefault(path.stem, path)
    return [chosen[key] for key in sorted(chosen)]


@lru_cache(maxsize=64)
def load_knowledge(key: str) -> KnowledgeBase:
    """The validated knowledge base of task ``key`` (cached; grounded per variant by ``load_fsm``).

    Raises:
        SpecError: the file is missing or invalid.
    """
    path = knowledge_file(key)
    if not path.is_file():
        raise SpecError(
            path, f"no knowledge base for task {key!r}", choices=[p.stem for p in knowledge_files()]
        )
    kb = parse_knowledge_file(path)
    assert isinstance(kb, KnowledgeBase)
    return kb
