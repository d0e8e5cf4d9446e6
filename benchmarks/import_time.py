"""How long ``import minibehavior_abil`` takes, against ``import gymnasium`` measured in the same run.

Every spawned test subprocess, CLI call and runner worker pays the package import, which registers every task
with gymnasium. Each repeat imports each module in a fresh interpreter (``python -c``), alternating the two so
that load on a shared machine touches both alike; the child times only the import statement (interpreter
start-up is not counted), in wall seconds (``time.perf_counter``) and CPU seconds (``time.process_time``).
Medians over the repeats are printed, with the package's ratio to gymnasium, which the package imports and
cannot be faster than. Target (issue 28): the package's import under 0.5 s on this machine (checked on the CPU
median, the figure that the other processes on a busy machine disturb least).

    python benchmarks/import_time.py [--repeats 15]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

PACKAGE = "minibehavior_abil"
BASELINE = "gymnasium"
TARGET_SECONDS = 0.5

CHILD = (
    "import time\n"
    "wall, cpu = time.perf_counter(), time.process_time()\n"
    "import {module}\n"
    "print(time.perf_counter() - wall, time.process_time() - cpu)\n"
)


def import_seconds(module: str) -> tuple[float, float]:
    """Wall and CPU seconds of ``import module`` in a fresh interpreter (same ``sys.path`` settings as ours)."""
    out = subprocess.run(
        [sys.executable, "-c", CHILD.format(module=module)], capture_output=True, text=True, check=True
    )
    wall, cpu = out.stdout.split()
    return float(wall), float(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--repeats", type=int, default=15, help="fresh interpreters per module")
    args = parser.parse_args()
    import_seconds(PACKAGE)  # warm the file-system cache and the bytecode of both before timing
    import_seconds(BASELINE)
    times: dict[str, list[tuple[float, float]]] = {PACKAGE: [], BASELINE: []}
    for _ in range(args.repeats):
        for module in times:
            times[module].append(import_seconds(module))
    median = {
        module: (statistics.median(t[0] for t in runs), statistics.median(t[1] for t in runs))
        for module, runs in times.items()
    }
    print(f"{'import':20s} {'wall s':>8s} {'CPU s':>8s}   (median of {args.repeats} fresh interpreters)")
    for module, (wall, cpu) in median.items():
        print(f"{module:20s} {wall:8.3f} {cpu:8.3f}")
    (wall, cpu), (base_wall, base_cpu) = median[PACKAGE], median[BASELINE]
    print(f"{'ratio':20s} {wall / base_wall:8.2f} {cpu / base_cpu:8.2f}   ({PACKAGE} / {BASELINE})")
    verdict = "OK" if cpu < TARGET_SECONDS else "TOO SLOW"
    print(f"\n{PACKAGE}: {cpu:.3f} CPU s against the target {TARGET_SECONDS} s: {verdict}")


if __name__ == "__main__":
    main()
