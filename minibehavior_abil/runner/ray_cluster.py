"""Join a Ray cluster (or start a local instance) and ship the package and the task data to its nodes.

``--executor ray`` connects to an existing cluster when an address is given (``--ray-address``, else the
``RAY_ADDRESS`` environment variable): ``auto``, ``host:port`` or ``ray://host:port`` (Ray Client). Only without
one does it start a local instance with ``--jobs`` CPUs. A cluster that cannot be reached is a
:class:`ClusterError` (one line, the CLI exits 2) after a short TCP probe, because ``ray.init`` itself retries a
dead address for minutes.

Nodes need the same Python environment (the package's dependencies and Ray), not the checkout: the job-level
``runtime_env`` carries a ``working_dir`` holding a copy of the package with the task and knowledge YAMLs
inside it (``minibehavior_abil/_data``, the layout of an installed wheel), so every node imports the driver's
code and reads the driver's tasks, and computes the same cache keys.
"""

from __future__ import annotations

import contextlib
import logging
import os
import shutil
import signal
import socket
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from minibehavior_abil.resources import ENV_VAR, EXTRA_VAR, data_root, extra_roots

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

    quiet = {"log_to_driver": False, "logging_level": logging.WARNING, "runtime_env": env}
    try:
        if address is None:  # "local": a new instance even when this machine runs a cluster
            with interruptible_children():
                ray.init(address="local", num_cpus=cpus, include_dashboard=False, **quiet)
        else:
            ray.init(address=address, **quiet)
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
