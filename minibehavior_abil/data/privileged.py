"""The privileged-label side file of a demonstration dataset: gzip-compressed JSON lines, one per episode.

Each line is ``{"episode": i, "seed": s, "labels": {name: column}}`` where an array column is
``{"dtype": "int64", "data": [...]}`` and a list column is ``{"list": [...]}``. The file is byte-for-byte
deterministic (sorted keys, gzip header without a timestamp), so equal labels give equal files.

The fact strings repeat a lot from one state to the next; gzip takes care of that (a few hundred bytes per
episode for small tasks).
"""

from __future__ import annotations

import gzip
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from minibehavior_abil.data.episode import Episode, Labels


def encode_labels(labels: Labels) -> dict[str, Any]:
    """Labels -> a JSON-able dict (arrays keep their dtype)."""
    out: dict[str, Any] = {}
    for key, value in labels.items():
        if isinstance(value, np.ndarray):
            if value.dtype.kind not in "biuf":
                raise TypeError(f"label {key!r}: only bool/int/float arrays can be stored, got {value.dtype}")
            out[key] = {"dtype": value.dtype.str, "shape": list(value.shape), "data": value.ravel().tolist()}
        else:
            out[key] = {"list": value}
    return out


def decode_labels(encoded: dict[str, Any]) -> Labels:
    """Inverse of :func:`encode_labels`."""
    out: Labels = {}
    for key, value in encoded.items():
        if "list" in value:
            out[key] = value["list"]
        else:
            out[key] = np.array(value["data"], dtype=np.dtype(value["dtype"])).reshape(value["shape"])
    return out


def write_privileged(path: str | Path, episodes: Sequence[Episode]) -> None:
    """Write the privileged labels of ``episodes`` (in order) to ``path`` (``*.jsonl.gz``)."""
    with open(path, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", compresslevel=6, mtime=0) as handle:
        for i, ep in enumerate(episodes):
            line = {"episode": i, "seed": ep.seed, "labels": encode_labels(ep.privileged)}
            handle.write(json.dumps(line, sort_keys=True, separators=(",", ":")).encode("utf-8") + b"\n")


def read_privileged(path: str | Path) -> list[tuple[int, Labels]]:
    """``[(seed, labels), ...]`` in episode order, from a file written by :func:`write_privileged`.

    Raises:
        ValueError: if the lines are not numbered 0, 1, 2, ... (a truncated or shuffled file).
    """
    rows: list[tuple[int, Labels]] = []
    with gzip.open(path, "rt", encoding="utf-8") as handle:
        for i, text in enumerate(handle):
            line = json.loads(text)
            if line.get("episode") != i:
                raise ValueError(f"{path}: line {i} holds episode {line.get('episode')!r}")
            rows.append((int(line["seed"]), decode_labels(line["labels"])))
    return rows
