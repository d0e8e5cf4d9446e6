"""Subprocesses that a test interrupts like a Ctrl-C in a terminal."""

from __future__ import annotations

import signal


def default_sigint() -> None:
    """``preexec_fn`` for such a subprocess: restore SIGINT's default action before it starts.

    A shell without job control starts background commands with SIGINT ignored (``cmd &`` in a script, or a
    CI runner that does so), and an ignored SIGINT is inherited: Python then installs no KeyboardInterrupt
    handler, and the interrupt a test sends does nothing. The run under test must see a terminal's Ctrl-C.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)
