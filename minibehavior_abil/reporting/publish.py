"""Publishing a run's rows into a leaderboard: the only way rows enter the committed ``leaderboard/``.

``abil-bench run`` writes its rows to the user's results folder (``results/``). :func:`publish_rows` upserts the
rows of one such CSV into the leaderboard file of their suite and preset (``<suite>.csv`` for the protocol
preset, ``<suite>-<preset>.csv`` for the others), and refuses when that would leave rows of different code
versions in one file, unless told to. The code version of a row is its ``code_hash`` (the package's Python
sources): rows of two commits with the same hash ran the same code (one commit changed only docs or data
covered by the config hash), so they do not count as mixed. Smoke rows are never published.
"""

from __future__ import annotations

import dataclasses
import shutil
from collections import Counter
from pathlib import Path

from minibehavior_abil.reporting.leaderboard import perturbation_log_path
from minibehavior_abil.reporting.rows import LeaderboardError, ResultRow, atomic_write, format_csv, read_rows
from minibehavior_abil.spec.suite import load_suite

SMOKE_PRESET = "smoke"
"""The preset that checks a run works: its numbers mean nothing and are never published."""


@dataclasses.dataclass(frozen=True)
class Published:
    """What :func:`publish_rows` did: the leaderboard file written, its suite, and how many rows were added or
    replaced."""

    csv_path: Path
    suite: str
    added: int
    replaced: int


def publish_rows(source: Path, out_dir: Path, allow_mixed: bool = False) -> Published:
    """Upsert the rows of the results CSV ``source`` into their leaderboard file in ``out_dir``.

    The perturbation log beside ``source`` (``<stem>-kb_perturbations.csv``), when there is one, is copied beside
    the leaderboard file, since its page lists it. The markdown and figures are not written here (see
    :func:`minibehavior_abil.reporting.leaderboard.write_leaderboard`).

    Raises:
        LeaderboardError: ``source`` or the leaderboard file is malformed, ``source`` has no rows, mixes suites or
            presets, holds smoke rows, or the merged file would mix code versions and ``allow_mixed`` is false;
            the message is one line naming the files.
    """
    rows = read_rows(source)
    suite, preset = _one_suite_and_preset(source, rows)
    target = out_dir / f"{load_suite(suite).leaderboard_stem(preset)}.csv"
    existing = {row.key: row for row in read_rows(target)} if target.exists() else {}
    merged = {**existing, **{row.key: row for row in rows}}
    if not allow_mixed:
        _check_one_code_version(source, target, rows, list(existing.values()))
    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write(target, format_csv(merged.values()).encode("utf-8"))
    log = perturbation_log_path(source)
    if log.is_file() and log.resolve() != perturbation_log_path(target).resolve():
        shutil.copyfile(log, perturbation_log_path(target))
    replaced = sum(row.key in existing for row in rows)
    return Published(target, suite, added=len(rows) - replaced, replaced=replaced)


def _one_suite_and_preset(source: Path, rows: list[ResultRow]) -> tuple[str, str]:
    """The one suite and preset of ``rows`` (a leaderboard file holds one of each); smoke rows refused."""
    if not rows:
        raise LeaderboardError(f"{source}: no rows to publish")
    pairs = Counter((row.suite, row.preset) for row in rows)
    if len(pairs) > 1:
        listed = ", ".join(f"{count} of {suite}/{preset}" for (suite, preset), count in sorted(pairs.items()))
        raise LeaderboardError(
            f"{source}: rows of {len(pairs)} suite/preset pairs ({listed}); a leaderboard file holds one"
        )
    ((suite, preset),) = pairs
    if preset == SMOKE_PRESET:
        raise LeaderboardError(
            f"{source}: rows of the {SMOKE_PRESET} preset are never published (it checks that a run works;"
            " its numbers mean nothing)"
        )
    return suite, preset


def _check_one_code_version(
    source: Path, target: Path, new: list[ResultRow], existing: list[ResultRow]
) -> None:
    """Refuse when the new rows and the rows they leave in ``target`` span more than one ``code_hash``.

    ``existing``: the rows ``target`` holds now; those the new rows replace do not count.
    """
    replaced = {row.key for row in new}
    old = [row for row in existing if row.key not in replaced]
    versions = {row.code_hash for row in [*new, *old]}
    if len(versions) < 2:
        return
    parts = [_versions(f"{source.name}:", new), *([_versions(f"{target.name} keeps", old)] if old else [])]
    raise LeaderboardError(
        f"{target}: publishing would mix {len(versions)} code versions in one file ({'; '.join(parts)});"
        " publish rows of one code version, or pass --allow-mixed"
    )


def _versions(label: str, rows: list[ResultRow]) -> str:
    """``label`` and the rows' count per (commit, code hash), most rows first."""
    counts = Counter((row.git_commit, row.code_hash) for row in rows)
    listed = ", ".join(
        f"{count} row{'s' if count > 1 else ''} of commit {commit or '?'} (code {code})"
        for (commit, code), count in sorted(counts.items(), key=lambda item: (-item[1], item[0]))
    )
    return f"{label} {listed}"
