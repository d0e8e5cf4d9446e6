"""Content-addressed cache: every artefact is stored under the hash of the config that produced it.

Writes are atomic (temp file + ``os.replace``), JSON records carry a checksum of their payload, and binary
artefacts a sidecar digest, so a corrupted file is detected and recomputed, never silently used.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any


def config_hash(config: Any) -> str:
    """A short stable hash of a JSON-serialisable config (key order does not matter)."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (a reader sees the old file or the new one, never half).

    A temporary file in the same directory is written, synced and renamed over ``path``; an existing file's
    permissions are kept. Every writer of results, checkpoints and leaderboards goes through here.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = path.stat().st_mode & 0o777 if path.exists() else 0o644
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _digest(payload: Any) -> str:
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()


def write_record(path: str | Path, payload: Any) -> None:
    """Write a JSON record with a checksum of its payload."""
    body = {"sha256": _digest(payload), "payload": payload}
    atomic_write_bytes(path, json.dumps(body, indent=1, sort_keys=True, default=str).encode())


def read_record(path: str | Path) -> Any | None:
    """The payload of a record, or ``None`` if it is missing or corrupted (bad JSON or checksum)."""
    try:
        body = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    if not isinstance(body, dict) or "payload" not in body or body.get("sha256") != _digest(body["payload"]):
        return None
    return body["payload"]


def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's bytes."""
    sha = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            sha.update(block)
    return sha.hexdigest()


def verified_file(path: str | Path) -> bool:
    """Whether ``path`` exists and matches the digest recorded beside it by :func:`seal_file`."""
    path = Path(path)
    record = read_record(path.with_name(path.name + ".sha256.json"))
    if record is None or not path.is_file():
        return False
    return record.get("sha256") == file_digest(path)


def seal_file(path: str | Path, extra: dict[str, Any] | None = None) -> None:
    """Record the digest of a finished artefact (and ``extra`` metadata) beside it."""
    path = Path(path)
    write_record(path.with_name(path.name + ".sha256.json"), {"sha256": file_digest(path), **(extra or {})})


def sealed_metadata(path: str | Path) -> dict[str, Any] | None:
    """The ``extra`` metadata recorded by :func:`seal_file`, if the file verifies."""
    path = Path(path)
    if not verified_file(path):
        return None
    return read_record(path.with_name(path.name + ".sha256.json"))
