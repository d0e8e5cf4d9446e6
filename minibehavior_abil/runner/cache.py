"""Content-addressed cache: every artefact is stored under the hash of the config that produced it.

Writes are atomic (:func:`minibehavior_abil.files.atomic_write_bytes`), JSON records carry a checksum of their payload, and binary
artefacts a sidecar digest, so a corrupted file is detected and recomputed, never silently used.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from minibehavior_abil.files import atomic_write_bytes, sha256_file


def config_hash(config: Any) -> str:
    """A short stable hash of a JSON-serialisable config (key order does not matter)."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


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


def verified_file(path: str | Path) -> bool:
    """Whether ``path`` exists and matches the digest recorded beside it by :func:`seal_file`."""
    path = Path(path)
    record = read_record(path.with_name(path.name + ".sha256.json"))
    if record is None or not path.is_file():
        return False
    return record.get("sha256") == sha256_file(path)


def seal_file(path: str | Path, extra: dict[str, Any] | None = None) -> None:
    """Record the digest of a finished artefact (and ``extra`` metadata) beside it."""
    path = Path(path)
    write_record(path.with_name(path.name + ".sha256.json"), {"sha256": sha256_file(path), **(extra or {})})


def sealed_metadata(path: str | Path) -> dict[str, Any] | None:
    """The ``extra`` metadata recorded by :func:`seal_file`, if the file verifies."""
    path = Path(path)
    if not verified_file(path):
        return None
    return read_record(path.with_name(path.name + ".sha256.json"))
