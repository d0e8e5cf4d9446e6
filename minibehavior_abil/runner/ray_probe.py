"""Check every Ray node before a run dispatches a job to it, and keep the jobs off the nodes that fail.

A node whose Python lacks one of the package's dependencies fails every job it gets, and fails it in a second,
so it keeps asking for more: one such node among eight made seven of eight jobs fail with ``No module named
'gymnasium'``. Before the first job, one cheap task pinned to each node that has a CPU (its ``ray.io/node-id``
label, Ray's replacement for a hard node affinity) imports what a job imports (:data:`JOB_MODULES`, the shipped
package last, which loads the rest of its dependencies, and the modules of methods from outside the package,
:func:`method_modules`, which are not shipped) and reports their versions and the package's code hash.

A node that cannot import one of them, has a different version of one than the driver, runs other code than the
driver ships, or does not answer within :data:`PROBE_SECONDS`, is named in one line and **excluded**: the jobs
carry a label selector naming the nodes that passed, so they run, and are retried after a lost node, on those
nodes only. Excluding rather than stopping, because a job's result does not depend on which good node runs
it, so a broken node costs only its share of the cluster, while stopping would let one bad node of a shared
cluster block every run. Only when no node passes does the run stop (a :class:`ClusterError`, exit 2). Nodes
that join after the check get no jobs of this run: they were not checked.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any

from minibehavior_abil.learners import ENTRY_POINT_GROUP, LEARNERS
from minibehavior_abil.runner.ray_cluster import ClusterError

JOB_MODULES = ("numpy", "torch", "gymnasium", "minigrid", "minari", "minibehavior_abil")
"""What a job imports from the node's Python, in the order of their dependencies (the package imports the others)."""
CODE = "code"
"""The probe's entry for the package's code hash (not a module)."""
PROBE_SECONDS = 120.0
"""How long a node gets to answer (a first task on a node starts a worker and unpacks the shipped package)."""
NODE_ID_LABEL = "ray.io/node-id"
"""The label Ray gives every node: its node id."""
MINIMUM_RAY = (2, 49)
"""The first Ray with label selectors on tasks (the ``[ray]`` extra asks for it)."""

Versions = dict[str, str]
"""Module name (or :data:`CODE`) to its version (or the code hash)."""
Errors = dict[str, str]
"""Module name (or :data:`CODE`) to the first line of the error that importing it raised."""
Probe = Callable[[Sequence[str]], tuple[Versions, Errors]]


@dataclass(frozen=True)
class NodeCheck:
    """One node's answer: ``problems`` is empty when it can run jobs."""

    node_id: str
    address: str
    problems: tuple[str, ...]

    def line(self) -> str:
        """The node and what is wrong with it, in one line."""
        return f"Ray node {self.node_id} at {self.address}: {'; '.join(self.problems)}"


def method_modules(methods: Iterable[str]) -> tuple[str, ...]:
    """The modules of ``methods`` that come from outside this package: a ``module:factory``'s module, an
    installed entry point's module. Only this package is shipped, so every node must have these itself."""
    plugins = {ep.name: ep.module for ep in entry_points(group=ENTRY_POINT_GROUP)}
    found = []
    for method in methods:
        if method in LEARNERS:
            continue
        module = plugins.get(method) or method.partition(":")[0]
        if module and module not in found:
            found.append(module)
    return tuple(found)


def environment_probe() -> Probe:
    """The probe's body: ``probe(modules) -> (versions, errors)``, run on a node and, for reference, here.

    It is made inside this function so that Ray pickles it by value (Ray pickles a module-level function by
    reference, and the node would have to import this package, the very import that may fail, before the probe
    could run). For the same reason it uses nothing from this module: it imports what it needs itself.
    """

    def probe(modules: Sequence[str]) -> tuple[dict[str, str], dict[str, str]]:
        import importlib

        versions: dict[str, str] = {}
        errors: dict[str, str] = {}
        for name in modules:
            try:
                module = importlib.import_module(name)
            except Exception as exc:  # any import error names the node; the probe itself must not fail
                text = str(exc).strip().splitlines()
                errors[name] = text[0] if text else type(exc).__name__
                continue
            versions[name] = str(getattr(module, "__version__", "unknown"))
        if "minibehavior_abil" in versions:
            try:
                from minibehavior_abil.runner.keys import code_hash

                versions["code"] = code_hash()
            except Exception as exc:  # reported like an import error
                errors["code"] = f"{type(exc).__name__}: {exc}"
        return versions, errors

    return probe


def problems(reference: Versions, versions: Versions, errors: Errors) -> tuple[str, ...]:
    """What keeps a node from running jobs like the driver: import errors first, then differing versions."""
    found = list(dict.fromkeys(errors.values()))  # a missing gymnasium also breaks minigrid: say it once
    for name, expected in reference.items():
        actual = versions.get(name)
        if actual is None or actual == expected:
            continue
        if name == CODE:
            found.append(f"runs package code {actual}, not the driver's {expected}")
        else:
            found.append(f"{name} {actual} (the driver has {expected})")
    return tuple(found)


def check_nodes(
    task_options: Mapping[str, Any], modules: Sequence[str] = JOB_MODULES, timeout: float = PROBE_SECONDS
) -> list[NodeCheck]:
    """Probe every alive node with a CPU (the only ones a job can run on) at once; one check per node.

    ``task_options`` are the session's extra task options (its runtime_env, when it is a caller's session);
    ``modules`` are what every node must import as the driver does.
    """
    import ray

    if (
        _major_minor(ray.__version__) < MINIMUM_RAY
    ):  # older Ray has no label selectors: jobs could not be placed
        minimum = ".".join(map(str, MINIMUM_RAY))
        raise ClusterError(
            f"--executor ray needs Ray {minimum} or newer (found {ray.__version__}):"
            " pip install 'minibehavior-abil[ray]'"
        )
    reference, driver_errors = environment_probe()(modules)
    if driver_errors:  # cannot happen in a driver that planned the jobs, unless its own install is broken
        raise ClusterError(f"the driver cannot import what a job needs: {'; '.join(driver_errors.values())}")
    nodes = [
        node for node in ray.nodes() if node.get("Alive") and node.get("Resources", {}).get("CPU", 0) >= 1
    ]
    if not nodes:
        return []
    remote = ray.remote(environment_probe())
    pending = {
        remote.options(
            num_cpus=0,  # runs beside the node's busy workers: a check never waits for a CPU
            max_retries=0,
            label_selector={NODE_ID_LABEL: node["NodeID"]},
            **task_options,
        ).remote(modules): node
        for node in nodes
    }
    ready, late = ray.wait(list(pending), num_returns=len(pending), timeout=timeout)
    checks = []
    for ref in ready:
        node = pending[ref]
        try:
            versions, errors = ray.get(ref)
            found = problems(reference, versions, errors)
        except ray.exceptions.RayError as exc:  # e.g. the node could not set up the shipped package
            found = (_first_line(exc),)
        checks.append(NodeCheck(node["NodeID"], node["NodeManagerAddress"], found))
    for ref in late:
        ray.cancel(ref, force=True)
        node = pending[ref]
        checks.append(
            NodeCheck(node["NodeID"], node["NodeManagerAddress"], (f"did not answer within {timeout:.0f} s",))
        )
    return sorted(checks, key=lambda check: (check.address, check.node_id))


def _first_line(error: BaseException) -> str:
    lines = str(error).strip().splitlines()
    return lines[0] if lines else type(error).__name__


def _major_minor(version: str) -> tuple[int, ...]:
    """``"2.61.0"`` -> ``(2, 61)``; a development version's non-numeric parts count as 0."""
    return tuple(int(part) if part.isdigit() else 0 for part in version.split(".")[:2])


def job_placement(
    task_options: Mapping[str, Any], on_excluded: Callable[[str], None], methods: Iterable[str] = ()
) -> dict[str, Any]:
    """The task options that keep the jobs of ``methods`` on the nodes that passed :func:`check_nodes`.

    Each excluded node is one line to ``on_excluded``; no node passing is a :class:`ClusterError`.
    """
    checks = check_nodes(task_options, (*JOB_MODULES, *method_modules(methods)))
    good = [check.node_id for check in checks if not check.problems]
    if not checks:
        raise ClusterError("the Ray cluster has no node with a CPU to run jobs on")
    if not good:
        lines = "; ".join(check.line() for check in checks)
        raise ClusterError(f"no node of the Ray cluster can run a job: {lines}")
    for check in checks:
        if check.problems:
            on_excluded(f"{check.line()}; it gets no jobs")
    return {"label_selector": {NODE_ID_LABEL: f"in({','.join(good)})"}}
