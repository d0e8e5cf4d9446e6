"""Ray's processes must be interruptible even when the run itself was started with SIGINT ignored."""

from __future__ import annotations

import signal
import subprocess
import sys

from minibehavior_abil.runner.cluster import interruptible_children

PROBE = [sys.executable, "-c", "import signal; print(signal.getsignal(signal.SIGINT) is signal.SIG_IGN)"]


def _child_ignores_sigint() -> bool:
    return subprocess.run(PROBE, capture_output=True, text=True, check=True).stdout.strip() == "True"


def test_children_started_inside_get_the_default_sigint_and_the_ignore_comes_back() -> None:
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # as in a background command of a script
    try:
        assert _child_ignores_sigint()
        with interruptible_children():
            assert not _child_ignores_sigint()
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN and _child_ignores_sigint()
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_handled_sigint_is_left_alone() -> None:
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)  # a foreground run: Ctrl-C raises
    try:
        with interruptible_children():
            assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, previous)
