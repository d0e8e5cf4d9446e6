"""A multi-node Ray cluster on this machine, for the tests and ``benchmarks/ray_overhead.py``.

Each node (head and workers) is a separate set of processes from ``ray.cluster_utils.Cluster`` with a
temporary directory of its own: Ray's session files and the node's ``TMPDIR`` (where jobs keep their scratch
caches) live there, so no node sees another's files, and the nodes start without ``PYTHONPATH``, so they
cannot import a checkout: they run what the driver ships. The head node runs no dashboard.

What the cluster runs is found among its own processes (the nodes' Ray processes and their descendants), never
by scanning the machine: another cluster on the same machine (another test's, another user's) is not its.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import tempfile
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from minibehavior_abil.runner.cluster import interruptible_children

CLIENT_SERVER_START_SECONDS = 120.0
"""How long the head's Ray Client server may take to listen (a Python process started on a busy machine)."""
HIDDEN_FROM_NODES = ("PYTHONPATH",)
"""Variables of the test process a node must not inherit (a node has the environment, not the checkout)."""


@dataclass
class LocalCluster:
    """A running test cluster: ``address`` for ``RAY_ADDRESS``; each node's temporary directory."""

    cluster: Any
    root: Path
    client_port: int | None = None
    node_dirs: dict[str, Path] = field(default_factory=dict)
    nodes: dict[str, Any] = field(default_factory=dict)

    @property
    def address(self) -> str:
        """The head's GCS address (``host:port``)."""
        return self.cluster.address

    @property
    def client_address(self) -> str:
        """The head's Ray Client address (``ray://host:port``); only with a ``client_port``."""
        if self.client_port is None:
            raise ValueError("this cluster was started without a Ray Client server (client_port)")
        host = self.address.rpartition(":")[0]
        return f"ray://{host}:{self.client_port}"

    def add_worker(self, name: str, cpus: int = 1, env: Mapping[str, str] | None = None) -> Any:
        """Start a worker node ``name`` with ``cpus`` CPUs in its own directory; return Ray's node handle.

        ``env`` adds variables to the node's environment (its processes and their job workers inherit them),
        e.g. a ``PYTHONPATH`` that breaks an import on that node only.
        """
        node_dir = self._node_dir(name)
        with _node_environment(node_dir, env or {}), interruptible_children():
            node = self.cluster.add_node(num_cpus=cpus, temp_dir=str(node_dir))
        self.nodes[name] = node
        self.cluster.wait_for_nodes()
        return node

    def remove_worker(self, name: str) -> None:
        """Kill every process of worker ``name`` at once (a lost machine, not a graceful shutdown)."""
        self.cluster.remove_node(self.nodes.pop(name), allow_graceful=False)

    def shutdown(self) -> None:
        """Stop every node (idempotent): afterwards the cluster is gone and no process of it runs."""
        if self.cluster.head_node is not None or self.cluster.worker_nodes:
            self.cluster.shutdown()
        self.nodes.clear()

    def busy_nodes(self) -> list[str]:
        """The live nodes holding a job's scratch cache right now (see ``cluster.remote_job``)."""
        return [name for name in self.nodes if any(self.node_dirs[name].glob("abil-job-*"))]

    def node_id(self, name: str) -> str:
        """Ray's id of node ``name`` (hex), as ``ray.nodes()`` and ``ray status`` show it."""
        return self.nodes[name].node_id

    def process_titles(self) -> dict[int, str]:
        """The command line (a Ray worker's is its title, e.g. ``ray::remote_job``) of every process of this
        cluster: its nodes' Ray processes and everything they started, by PID."""
        listing = subprocess.run(
            ["ps", "-eo", "pid=,ppid=,args="], capture_output=True, text=True, check=True
        )
        titles, children = {}, {}
        for line in listing.stdout.splitlines():
            pid, ppid, *args = line.split(maxsplit=2)
            titles[int(pid)] = args[0] if args else ""
            children.setdefault(int(ppid), []).append(int(pid))
        mine = [
            info.process.pid
            for node in self.nodes.values()
            for infos in node.all_processes.values()
            for info in infos
        ]
        found = set()
        while mine:
            pid = mine.pop()
            if pid not in found:
                found.add(pid)
                mine.extend(children.get(pid, []))
        return {pid: titles[pid] for pid in sorted(found) if pid in titles}

    def busy_workers(self) -> list[str]:
        """This cluster's Ray workers executing a job right now (a worker names itself after its task)."""
        return [title for title in self.process_titles().values() if title.startswith("ray::remote_job")]

    def _node_dir(self, name: str) -> Path:
        node_dir = self.root / name
        (node_dir / "ray").mkdir(parents=True)  # Ray writes <TMPDIR>/ray/ray_current_cluster for the head
        self.node_dirs[name] = node_dir
        return node_dir


@contextlib.contextmanager
def _node_environment(node_dir: Path, extra: Mapping[str, str] | None = None) -> Iterator[None]:
    """The environment a node's processes inherit: its own TMPDIR, no checkout on the path, and ``extra``."""
    extra = extra or {}
    saved = {name: os.environ.get(name) for name in ("TMPDIR", *HIDDEN_FROM_NODES, *extra)}
    os.environ["TMPDIR"] = str(node_dir)
    for name in HIDDEN_FROM_NODES:
        os.environ.pop(name, None)
    os.environ.update(extra)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _wait_until_listening(host: str, port: int, timeout: float = CLIENT_SERVER_START_SECONDS) -> None:
    """Return once ``host:port`` accepts connections; the Ray Client server starts after the head is up."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            with socket.create_connection((host, port), timeout=1.0):
                return
        except OSError:
            if time.monotonic() > deadline:
                raise TimeoutError(
                    f"the Ray Client server did not listen on {host}:{port} within {timeout} s"
                ) from None
            time.sleep(0.2)


@contextlib.contextmanager
def local_cluster(
    workers: int = 1, cpus: int = 1, head_cpus: int | None = None, client_port: int | None = None
) -> Iterator[LocalCluster]:
    """A head (``head_cpus``, default ``cpus``) and ``workers`` worker nodes of ``cpus`` CPUs each.

    Every process and file of the cluster is gone on exit. A head with 0 CPUs runs no jobs: the driver's
    machine then only coordinates, as on a real cluster. With ``client_port``, the head also runs a Ray Client
    server there (``ray://``, needs ``ray[client]``), as ``ray start --head`` does on 10001.

    The node directories sit in a fresh directory directly under the system's temporary directory, because
    Ray's socket paths inside them must stay under 108 bytes. The cluster runs without token authentication
    (it listens on this machine only, for the duration of a test), so it neither needs nor writes a token file.
    """
    from ray.cluster_utils import Cluster

    cluster = Cluster(enable_token_auth=False)
    handle = LocalCluster(cluster, Path(tempfile.mkdtemp(prefix="abil-rc-")), client_port)
    try:
        head_dir = handle._node_dir("head")
        with _node_environment(head_dir), interruptible_children():
            handle.nodes["head"] = cluster.add_node(
                num_cpus=cpus if head_cpus is None else head_cpus,
                temp_dir=str(head_dir),
                include_dashboard=False,
                ray_client_server_port=client_port,
            )
        for index in range(workers):
            handle.add_worker(f"worker{index + 1}", cpus)
        if client_port is not None:
            _wait_until_listening(handle.address.rpartition(":")[0], client_port)
        yield handle
    finally:
        handle.shutdown()
        shutil.rmtree(handle.root, ignore_errors=True)
