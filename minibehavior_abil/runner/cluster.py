"""Running jobs on Ray: join a cluster (or start a local instance), ship the package and the task data to its
nodes, check every node, run the jobs as Ray tasks and bring every artefact home to the driver's cache.

**Joining.**
``--executor ray`` connects to an existing cluster when an address is given (``--ray-address``, else the
``RAY_ADDRESS`` environment variable): ``auto``, ``host:port`` or ``ray://host:port`` (Ray Client). Only without
one does it start a local instance with ``--jobs`` CPUs. A cluster that cannot be reached is a
:class:`ClusterError` (one line, the CLI exits 2) after a short TCP probe, because ``ray.init`` itself retries a
dead address for minutes.

Nodes need the same Python environment (the package's dependencies and Ray), not the checkout: the job-level
``runtime_env`` carries a ``working_dir`` holding a copy of the package with the task and knowledge YAMLs
inside it (``minibehavior_abil/_data``, the layout of an installed wheel), so every node imports the driver's
code and reads the driver's tasks, and computes the same cache keys.

**Checking the nodes** before a run dispatches a job to one, and keeping the jobs off those that fail. A node whose Python lacks one of the package's dependencies fails every job it gets, and fails it in a second,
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

**Running.** A job runs on a node in a scratch cache of its own (a temporary directory on that node, removed when the job
ends). The driver sends it what the driver's cache already holds for it (a verified checkpoint, cached
evaluation results), so a rerun resumes instead of retraining; the task returns its rows and every file it
wrote except the demonstrations (checkpoints, training records and their digest sidecars, results), and the
driver writes them into its own ``--cache``: data files first and digest sidecars last, so a driver killed in
between leaves an unverified file that is recomputed, never trusted. Demonstrations are regenerated on the node
(they are deterministic), once per job. A job whose whole output is already in the driver's cache runs on the
driver, reading it, with no cluster work.

A node excluded by the check is named through ``on_excluded`` and gets no jobs.

Faults: a task whose node or worker dies is retried by Ray (``NODE_FAILURE_RETRIES`` times, on any node); a
job that raises is reported to ``on_failure`` once and never retried, and the other jobs go on. If the driver
is interrupted, the queued jobs are never submitted and the running ones are cancelled (politely first, so a
job removes its scratch directory, then by force).
"""

from __future__ import annotations

import contextlib
import logging
import os
import shutil
import signal
import socket
import sys
import tempfile
import threading
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

from minibehavior_abil.files import atomic_write_bytes
from minibehavior_abil.learners import ENTRY_POINT_GROUP, LEARNERS
from minibehavior_abil.resources import ENV_VAR, EXTRA_VAR, data_root, extra_roots
from minibehavior_abil.runner.cache import read_record, verified_file
from minibehavior_abil.runner.jobs import Job, checkpoint_path, result_path
from minibehavior_abil.runner.stages import run_job

ADDRESS_ENV_VAR = "RAY_ADDRESS"
PACKAGE_NAME = "minibehavior_abil"
EXTRA_FOLDER = "_extra"
"""Where the shipped package holds copies of the driver's ``ABIL_BENCH_EXTRA`` folders."""
PROBE_SECONDS = 5.0
ADDRESS_FORMS = "auto, host:port, ray://host:port"


class ClusterError(RuntimeError):
    """The Ray cluster cannot be used (bad or unreachable address, Ray missing); a one-line message."""

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), self.args)


def requested_address(option: str | None) -> str | None:
    """The cluster to join: ``--ray-address`` first, then ``RAY_ADDRESS``; ``None`` means start locally."""
    address = option if option is not None else os.environ.get(ADDRESS_ENV_VAR, "")
    return address.strip() or None  # an empty RAY_ADDRESS means none, as for Ray itself


def _host_port(address: str, source: str) -> tuple[str, int]:
    """``host:port`` of an address (``ray://`` stripped); a malformed one is a :class:`ClusterError`."""
    bare = address.removeprefix("ray://")
    host, sep, port = bare.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ClusterError(f"{source}: invalid Ray address {address!r} (expected one of: {ADDRESS_FORMS})")
    return host, int(port)


def _resolve_auto(source: str) -> str:
    """The address ``auto`` stands for (the latest cluster started on this machine), as ``host:port``."""
    from ray._private.services import canonicalize_bootstrap_address

    try:
        resolved = canonicalize_bootstrap_address("auto")
    except (ConnectionError, ValueError) as exc:
        raise ClusterError(f"{source}: no running Ray cluster found for 'auto' ({exc})") from None
    if resolved is None:
        raise ClusterError(f"{source}: no running Ray cluster found for 'auto'")
    return resolved


@contextlib.contextmanager
def interruptible_children() -> Iterator[None]:
    """Processes started inside (Ray's nodes and workers) get SIGINT's default action even when this process
    ignores SIGINT, as a shell without job control makes every background command do (``cmd &``).

    An ignored SIGINT is inherited, and Ray cancels a running job by sending its worker SIGINT: under an ignored
    one, a cancelled job would run on until the forced kill, leaving its scratch files behind.
    """
    ignored = signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    if not ignored or threading.current_thread() is not threading.main_thread():
        yield
        return
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def check_reachable(address: str, source: str) -> None:
    """Fail fast, in one line, when nothing listens at ``address`` (``ray.init`` would retry for minutes)."""
    probe = _resolve_auto(source) if address == "auto" else address
    host, port = _host_port(probe, source)
    try:
        with socket.create_connection((host, port), timeout=PROBE_SECONDS):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ClusterError(f"{source}: cannot reach a Ray cluster at {address!r} ({reason})") from None


def check_address(option: str | None) -> None:
    """Fail fast on the cluster asked for (``--ray-address``, else ``RAY_ADDRESS``); no address is fine."""
    address = requested_address(option)
    if address is not None:
        check_reachable(address, "--ray-address" if option is not None else ADDRESS_ENV_VAR)


@contextlib.contextmanager
def shipped_package() -> Iterator[Path]:
    """A temporary ``working_dir`` with a copy of the package and, inside it, the driver's tasks and knowledge,
    and the folders ``ABIL_BENCH_EXTRA`` adds (``_extra/<i>``: :func:`runtime_env` names them for the nodes)."""
    import minibehavior_abil

    package = (
        Path(minibehavior_abil.__file__).resolve().parent
    )  # the whole package, wherever this module sits
    root = data_root()
    with tempfile.TemporaryDirectory(prefix="abil-ship-") as stage:
        target = Path(stage) / package.name
        ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "_data")
        shutil.copytree(package, target, ignore=ignore)
        for name in ("tasks", "knowledge"):
            shutil.copytree(root / name, target / "_data" / name, ignore=ignore)
        for i, extra in enumerate(extra_roots()):
            for name in ("tasks", "knowledge"):
                if (extra / name).is_dir():
                    shutil.copytree(extra / name, target / EXTRA_FOLDER / str(i) / name, ignore=ignore)
        yield Path(stage)


def runtime_env(stage: Path) -> dict[str, Any]:
    """The job-level runtime_env: the shipped package, one thread per job, no node-local data override, and the
    shipped extra task folders (relative paths: a Ray worker's current directory is its ``working_dir``)."""
    extras = sorted((stage / PACKAGE_NAME / EXTRA_FOLDER).glob("*"), key=lambda p: int(p.name))
    shipped = os.pathsep.join(str(p.relative_to(stage)) for p in extras)
    return {
        "working_dir": str(stage),
        "env_vars": {
            ENV_VAR: "",
            EXTRA_VAR: shipped,
            "OMP_NUM_THREADS": "1",
            "OMP_WAIT_POLICY": "PASSIVE",
        },
    }


def _init(address: str | None, cpus: int, env: dict[str, Any]) -> None:
    import ray

    init = partial(ray.init, log_to_driver=False, logging_level=logging.WARNING, runtime_env=env)
    try:
        if address is None:  # "local": a new instance even when this machine runs a cluster
            with interruptible_children():
                init(address="local", num_cpus=cpus, include_dashboard=False)
        else:
            init(address=address)
    except (ConnectionError, ValueError, RuntimeError) as exc:
        first_line = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        where = f"the Ray cluster at {address!r}" if address else "a local Ray instance"
        raise ClusterError(f"cannot connect to {where}: {first_line}") from None


@contextlib.contextmanager
def ray_session(address_option: str | None, cpus: int) -> Iterator[dict[str, Any]]:
    """Connect to the requested cluster, or start a local one with ``cpus`` CPUs; yield extra task options.

    The session is shut down on exit (a joined cluster keeps running; a started one stops). An already
    initialised Ray (a caller's own session) is used as it is and left running; its tasks then carry the
    shipped package as a task-level runtime_env, which the yielded options hold.
    """
    try:
        import ray
    except ImportError:
        raise ClusterError(
            "--executor ray needs the optional extra: pip install 'minibehavior-abil[ray]'"
        ) from None
    if ray.is_initialized():
        with shipped_package() as stage:
            yield {"runtime_env": runtime_env(stage)}
        return
    check_address(address_option)
    address = requested_address(address_option)
    with shipped_package() as stage:
        _init(address, cpus, runtime_env(stage))  # uploads the working_dir: the stage may go afterwards
    try:
        yield {}
    finally:
        ray.shutdown()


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


NODE_FAILURE_RETRIES = 3
"""Ray retries of a job whose node or worker process died (system failures only, never the job's errors)."""
CANCEL_GRACE_SECONDS = 5.0
"""How long cancelled jobs get to stop by themselves (and clean their scratch) before they are killed."""
SIDECAR_SUFFIX = ".sha256.json"
NODE_ONLY = ("datasets",)
"""Top-level cache folders that stay on the node (demonstrations, regenerated where they are needed)."""

Artefacts = dict[str, bytes]
"""Cache files by their POSIX path relative to the cache root."""
RowsCallback = Callable[[Job, list[dict[str, Any]]], None]
FailureCallback = Callable[[Job, BaseException, str], None]
"""``on_failure(job, error, details)``: the job's own exception (Ray's error when the job never finished, e.g.
its node died more often than retried) and the traceback text from where it ran."""
NoteCallback = Callable[[str], None]
"""``on_excluded(line)``: one node that failed the check before the first job, and why, in one line."""


def collect_artefacts(root: Path, skip: Artefacts | None = None) -> Artefacts:
    """Every finished file under ``root``, except node-only folders, temporary files and unchanged ``skip`` entries."""
    skip = skip or {}
    found: Artefacts = {}
    for path in sorted(root.rglob("*")):
        relative = path.relative_to(root)
        if not path.is_file() or relative.parts[0] in NODE_ONLY or path.name.startswith("."):
            continue
        data = path.read_bytes()
        if skip.get(relative.as_posix()) != data:
            found[relative.as_posix()] = data
    return found


def store_artefacts(root: Path, artefacts: Artefacts) -> None:
    """Write ``artefacts`` under ``root`` atomically, every digest sidecar after the file it describes."""
    for name in sorted(artefacts, key=lambda name: (name.endswith(SIDECAR_SUFFIX), name)):
        target = (root / name).resolve()
        if root.resolve() not in target.parents:  # a path from another process must stay inside the cache
            raise ValueError(f"artefact {name!r} would be written outside the cache {root}")
        atomic_write_bytes(target, artefacts[name])


def driver_inputs(job: Job, cache: Path) -> tuple[Artefacts, bool]:
    """What the driver's cache holds for ``job`` (verified files only), and whether that is all it needs."""
    inputs: Artefacts = {}
    checkpoint = checkpoint_path(job, cache)
    trained = verified_file(checkpoint)
    if trained:
        for path in (checkpoint, checkpoint.with_name(checkpoint.name + SIDECAR_SUFFIX)):
            inputs[path.relative_to(cache).as_posix()] = path.read_bytes()
    evaluated = True
    for target in job.targets:
        path = result_path(job, target, cache)
        if read_record(path) is None:
            evaluated = False
        else:
            inputs[path.relative_to(cache).as_posix()] = path.read_bytes()
    return inputs, trained and evaluated


def remote_job(job: Job, inputs: Artefacts) -> tuple[list[dict[str, Any]], Artefacts]:
    """The Ray task body: run ``job`` in a scratch cache seeded with ``inputs``; return its rows and new files."""
    import torch

    torch.set_num_threads(1)  # one job per CPU; the runtime_env sets OMP_NUM_THREADS=1 and a passive wait
    with tempfile.TemporaryDirectory(prefix="abil-job-") as scratch:
        root = Path(scratch)
        store_artefacts(root, inputs)
        rows = run_job(job, root)
        return rows, collect_artefacts(root, skip=inputs)


def _failure(error: BaseException) -> BaseException:
    """The job's own exception when Ray wraps one (``RayTaskError.cause``), else Ray's error itself."""
    import ray

    if isinstance(error, ray.exceptions.RayTaskError) and isinstance(error.cause, BaseException):
        return error.cause
    return error


def _cancel(refs: list[Any]) -> None:
    import ray

    for ref in refs:
        ray.cancel(ref)
    _, running = ray.wait(refs, num_returns=len(refs), timeout=CANCEL_GRACE_SECONDS)
    for ref in running:
        ray.cancel(ref, force=True)


def run_on_ray(
    jobs: Sequence[Job],
    cache: Path,
    concurrency: int,
    on_rows: RowsCallback,
    on_failure: FailureCallback,
    address: str | None = None,
    on_excluded: NoteCallback | None = None,
) -> None:
    """Run ``jobs`` with at most ``concurrency`` on the cluster at once; report each job's rows or failure.

    ``address`` is ``--ray-address`` (``None``: ``RAY_ADDRESS``, else a local instance with ``concurrency``
    CPUs). Rows reach ``on_rows`` in the driver only after the job's artefacts are in ``cache``. Each node that
    fails the check before the first job is one line to ``on_excluded`` (default: standard error); when no node
    passes, no job runs and the error is a ``ClusterError``.
    """
    import ray

    cache = Path(cache)
    with ray_session(address, concurrency) as task_options:
        task = None  # made for the first job the cluster runs: a rerun served by the cache checks no node
        methods = sorted({job.method for job in jobs})
        queued = deque(jobs)
        running: dict[Any, Job] = {}  # a Ray object ref -> its job
        try:
            while queued or running:
                while queued and len(running) < concurrency:
                    job = queued.popleft()
                    inputs, complete = driver_inputs(job, cache)
                    if complete:  # resumed from the driver's cache: nothing to send anywhere
                        _run_on_driver(job, cache, on_rows, on_failure)
                    else:
                        if task is None:
                            task = _job_task(task_options, on_excluded or _to_stderr, methods)
                        running[task.remote(job, inputs)] = job
                if running:
                    done, _ = ray.wait(list(running), num_returns=1, timeout=1.0)
                    for ref in done:
                        _collect(ref, running.pop(ref), cache, on_rows, on_failure)
        except BaseException:
            if running:  # do not leave the cluster busy with jobs nobody collects
                _cancel(list(running))
            raise


def _job_task(task_options: dict[str, Any], on_excluded: NoteCallback, methods: list[str]) -> Any:
    """The Ray task that runs the jobs of ``methods``, placed on the nodes that pass the check (each other one
    is reported)."""
    import ray

    placement = job_placement(task_options, on_excluded, methods)
    return ray.remote(remote_job).options(
        num_cpus=1, max_retries=NODE_FAILURE_RETRIES, retry_exceptions=False, **task_options, **placement
    )


def _to_stderr(line: str) -> None:
    print(f"warning: {line}", file=sys.stderr)


def _run_on_driver(job: Job, cache: Path, on_rows: RowsCallback, on_failure: FailureCallback) -> None:
    try:
        rows = run_job(job, cache)
    except Exception as error:  # a job's own failure is recorded like a remote one, the others go on
        on_failure(job, error, traceback.format_exc())
        return
    on_rows(job, rows)


def _collect(ref: Any, job: Job, cache: Path, on_rows: RowsCallback, on_failure: FailureCallback) -> None:
    import ray

    try:
        rows, artefacts = ray.get(ref)
    except ray.exceptions.RayError as error:
        on_failure(job, _failure(error), str(error))  # a RayTaskError's text is the remote traceback
        return
    store_artefacts(cache, artefacts)
    on_rows(job, rows)
