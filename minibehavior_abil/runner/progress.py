"""What a run shows while its jobs work: rich's live bars on a terminal, plain progress lines otherwise.

Redirected to a file, rich's live display writes only its last frame, at the end, so a log of a long run says
nothing about how far it is. There a line such as ``minibehavior (smoke): [3/12 jobs] 25% elapsed 12s eta 36s``
is printed when jobs finish and, between them, every :data:`PERIOD` seconds (whenever the executor calls
:meth:`RunProgress.tick`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from types import TracebackType

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

PERIOD = 30.0
"""Seconds between two plain lines while no job finishes."""


def duration(seconds: float) -> str:
    """``42s``, ``2m10s`` or ``3h05m``: short enough for a progress line.

    >>> duration(42.4), duration(130), duration(3 * 3600 + 300)
    ('42s', '2m10s', '3h05m')
    """
    seconds = round(seconds)
    if seconds < 60:
        return f"{seconds}s"
    if seconds < 3600:
        return f"{seconds // 60}m{seconds % 60:02d}s"
    return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m"


class RunProgress:
    """The progress of one call of the executor: an overall count of jobs and each running job's stage.

    Use as a context manager. ``plain`` defaults to whether ``console`` is neither an interactive terminal nor
    Jupyter (a file, a pipe, a dumb terminal).
    """

    def __init__(
        self,
        console: Console,
        title: str,
        total: int,
        *,
        plain: bool | None = None,
        period: float = PERIOD,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.console, self.title, self.total = console, title, total
        # rich redraws its bars on an interactive terminal and in Jupyter; anywhere else they stay blank.
        live = console.is_interactive or console.is_jupyter
        self.plain = not live if plain is None else plain
        self.period, self.clock = period, clock
        self.done = 0
        self.started = self.last_line = clock()
        self._bars: dict[str, TaskID] = {}
        self._live = None if self.plain else _live_bars(console)
        self._overall = None if self._live is None else self._live.add_task(title, total=total)

    def __enter__(self) -> RunProgress:
        if self._live is not None:
            self._live.start()
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        if self._live is not None:
            self._live.stop()

    def stage(self, label: str, stage: str, fraction: float) -> None:
        """A running job reached ``stage`` (``done`` or ``failed`` hides its bar); plain mode shows no stages."""
        if self._live is None:
            return
        if label not in self._bars:
            self._bars[label] = self._live.add_task(f"  {label}", total=100)
        self._live.update(
            self._bars[label],
            completed=int(fraction * 100),
            description=f"  {label}: {stage}",
            visible=stage not in ("done", "failed"),
        )

    def advance(self, jobs: int = 1) -> None:
        """``jobs`` more jobs finished (one plain line for them)."""
        self.done += jobs
        if self._live is not None and self._overall is not None:
            self._live.advance(self._overall, jobs)
        else:
            self._line()

    def tick(self) -> None:
        """Called while waiting: in plain mode, a line when none was printed for :attr:`period` seconds."""
        if self.plain and self.clock() - self.last_line >= self.period:
            self._line()

    def line(self) -> str:
        """The plain progress line as of now."""
        elapsed = self.clock() - self.started
        share = self.done / self.total if self.total else 1.0
        eta = duration(elapsed / self.done * (self.total - self.done)) if self.done else "unknown"
        return (
            f"{self.title}: [{self.done}/{self.total} jobs] {share:.0%} elapsed {duration(elapsed)} eta {eta}"
        )

    def _line(self) -> None:
        self.last_line = self.clock()
        self.console.print(self.line(), markup=False, highlight=False, soft_wrap=True)


def _live_bars(console: Console) -> Progress:
    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("eta"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )
