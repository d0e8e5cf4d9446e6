"""Knowledge bases (``knowledge/<task>.yaml``): a lifted finite-state machine over tracked symbolic atoms.

A knowledge base names the atoms perception must ground (``predicates``: lifted templates such as
``(inhand ?b - book hardback)``), the FSM ``nodes`` (name -> condition over those atoms, tested in file order),
the ``initial`` and ``accepting`` nodes, and ``edges`` (operator of ``knowledge/_domain.yaml`` with typed
arguments, an optional ``if`` guard and optional extra ``add``/``del`` effects). Loading validates every name
against the domain, the catalog and the task (edges: ``edges.py``); grounding the FSM for every variant to
check reachability and that accepting means the goal is
:func:`minibehavior_abil.spec.fsm.machine.check_knowledge_file`.
Format and semantics: docs/knowledge.md.

>>> kb = load_knowledge("sorting_books")
>>> kb.initial, kb.accepting, [e.operator for e in kb.edges]
('free', ('done',), ['pick', 'place_on'])
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from minibehavior_abil.resources import knowledge_dir, knowledge_dirs, knowledge_file
from minibehavior_abil.spec import logic
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.knowledge.domain import Domain, load_domain, parse_domain_file
from minibehavior_abil.spec.knowledge.edges import ParseContext, build_edge
from minibehavior_abil.spec.knowledge.model import Edge, KnowledgeBase, KnowledgeModel, Template
from minibehavior_abil.spec.knowledge.syntax import (
    SyntaxProblem,
    parse_formula,
    parse_template,
)
from minibehavior_abil.spec.knowledge.terms import check_categories, check_condition
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import ACTION_INDEX, ACTION_NAMES
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

__all__ = ["Edge", "KnowledgeBase", "Template", "knowledge_files", "load_knowledge", "parse_knowledge_file"]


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


def _nodes(model: KnowledgeModel, ctx: ParseContext) -> tuple[tuple[str, logic.Expr], ...]:
    out = []
    for name, text in model.nodes.items():
        where = ("nodes", name)
        try:
            expr = parse_formula(text)
        except SyntaxProblem as exc:
            raise ctx.fail(where, str(exc)) from None
        if expr is None:
            raise ctx.fail(where, "a node needs a condition")
        problem = check_condition(expr, set(), ctx.tracked, ctx.symbols, ctx.task_categories)
        if problem:
            raise ctx.fail(where, problem[0], problem[1])
        out.append((name, expr))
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
    out = []
    for i, text in enumerate(model.init):
        where = ("init", i)
        try:
            expr = parse_formula(text)
        except SyntaxProblem as exc:
            raise ctx.fail(where, str(exc)) from None
        if expr is None:
            raise ctx.fail(where, "an init condition needs a formula")
        problem = check_condition(expr, set(), ctx.tracked, ctx.symbols, ctx.task_categories)
        if problem:
            raise ctx.fail(where, problem[0], problem[1])
        out.append(expr)
    return tuple(out)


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
