"""``abil-bench validate`` with the engine: task files are parsed and also sampled.

Three seeds per variant are sampled so that impossible placements are caught before an environment is built.
The file dispatch and parsing live in :mod:`minibehavior_abil.spec.checks`; only the sampling needs the env.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from minibehavior_abil.env.sampler import SamplingError, plan_init, sample_world
from minibehavior_abil.spec import checks
from minibehavior_abil.spec.catalog import Catalog
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.task import parse_task_file

SAMPLE_SEEDS = (0, 1, 2)


def check_sampling(path: Path, catalog: Catalog) -> list[SpecError]:
    """Parse a task file, then sample a layout of every variant with seeds 0..2."""
    errors = []
    for spec in parse_task_file(path, catalog=catalog):
        try:
            plan = plan_init(spec, catalog)
            for seed in SAMPLE_SEEDS:
                sample_world(spec, catalog, np.random.default_rng(seed), plan)
        except SamplingError as exc:
            reason = str(exc).removeprefix(f"{spec.path}: ")
            message = f"impossible placement in variant {spec.variant!r}: {reason}"
            errors.append(SpecError(path, message, key="init"))
        except Exception as exc:  # an engine failure on valid-looking data is still a problem of this file
            message = f"cannot build variant {spec.variant!r}: {type(exc).__name__}: {exc}"
            errors.append(SpecError(path, message, key="init"))
    return errors


def validate_paths(
    paths: Iterable[str | Path],
    note: checks.Note | None = None,
    warn: checks.Note | None = None,
    domain_checks: Mapping[str, checks.DomainTaskCheck] | None = None,
) -> list[SpecError]:
    """Validate files and folders like :func:`minibehavior_abil.spec.checks.validate_paths`, sampling tasks
    (``domain_checks``: the other domains' task-file checks, :func:`minibehavior_abil.domains.validate_paths`)."""
    return checks.validate_paths(
        paths, task_check=check_sampling, note=note, domain_checks=domain_checks, warn=warn
    )
