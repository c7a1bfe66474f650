"""The command line's view of a long run: an estimate before it, a progress bar during it.

The engine runs the compiled loop in chunks and calls a progress callback between them
(:func:`frictionlab.simulate`'s ``progress(steps_done, n_steps)``); :class:`RunProgress`
is that callback. It shows nothing for a run that ends within :data:`SHOW_AFTER` seconds;
after that, a rich bar on stderr (simulated time, steps per second, time left), when
stderr is a terminal.
A Ctrl-C raises between two chunks, so the run stops within one chunk's time.
"""

from __future__ import annotations

import sys
import time

import typer

__all__ = [
    "NS_PER_STEP",
    "SHOW_AFTER",
    "WARN_ABOVE",
    "RunProgress",
    "SweepProgress",
    "announce_long_run",
]

SHOW_AFTER = 2.0
"""Seconds of a run before its progress bar appears."""

NS_PER_STEP = 100.0
"""Wall time of one RK4 step of the closed loop used to estimate a run before it starts,
ns: the paper's LuGre adaptive loop measured 75–80 ns on the development machine
(``docs/performance.md``), rounded up for other blocks and a busier machine."""

WARN_ABOVE = 180.0
"""An estimated run time above this many seconds is said before the run starts."""


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def announce_long_run(n_steps: int, dt: float, *, runs: int = 1) -> float:
    """Say on stderr, before it starts, that a run will be long; return the estimate, s.

    Parameters
    ----------
    n_steps : int
        RK4 steps of one run.
    dt : float
        Its step, s (for the message).
    runs : int
        Runs of that size one after the other (``--check-convergence``: 1 + 2).

    Returns
    -------
    float
        The estimated wall time, ``runs * n_steps * NS_PER_STEP``, s.

    Examples
    --------
    >>> round(announce_long_run(10**6, 1e-6), 3)  # 1e6 steps * 100 ns, nothing said
    0.1
    """
    estimate = runs * n_steps * NS_PER_STEP * 1e-9
    if estimate > WARN_ABOVE:
        typer.echo(
            f"note: {runs * n_steps:.3g} RK4 steps of dt = {dt:g} s take about "
            f"{_duration(estimate)} at ~{NS_PER_STEP:.0f} ns per step; Ctrl-C stops the run "
            "and leaves no output (a larger --dt or a shorter --t-end is quicker)",
            err=True,
        )
    return estimate


class RunProgress:
    """A progress callback for one run: silent for :data:`SHOW_AFTER` s, then a bar.

    Parameters
    ----------
    label : str
        What is running (the scenario's name).
    t_end : float
        Simulated end time, s.
    dt : float or None
        The fixed step, s (RK4): the bar shows steps/s; None (dopri5, whose progress
        counts simulated time): it shows simulated seconds per second.
    enabled : bool or None
        Force the bar on or off; None: on when stderr is a terminal.

    Examples
    --------
    >>> with RunProgress("demo", t_end=1.0, dt=1e-6, enabled=False) as progress:
    ...     progress(500_000, 1_000_000)
    >>> progress.fraction
    0.5
    """

    def __init__(
        self, label: str, t_end: float, dt: float | None, *, enabled: bool | None = None
    ) -> None:
        self.label = label
        self.t_end = t_end
        self.dt = dt
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.fraction = 0.0
        self._start = time.perf_counter()
        self._bar = None
        self._task = None
        self._first: tuple[float, int] | None = None

    def __enter__(self) -> RunProgress:
        self._start = time.perf_counter()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __call__(self, steps_done: int, n_steps: int) -> None:
        """Note that the run has done ``steps_done`` of its ``n_steps`` RK4 steps
        (the engine's ``progress(steps_done, n_steps)``)."""
        self.fraction = min(max(steps_done / n_steps, 0.0), 1.0) if n_steps > 0 else 1.0
        if not self.enabled:
            return
        now = time.perf_counter()
        if self._first is None:  # the speed is measured from the first chunk's end on,
            self._first = (now, steps_done)  # past the loop's loading or compiling
        if self._bar is None:
            if now - self._start < SHOW_AFTER:
                return
            self._open()
        since, steps_then = self._first
        rate = ""
        if now > since and self.dt is not None:
            rate = f"{(steps_done - steps_then) / (now - since):.3g} steps/s"
        elif now > since and n_steps > 0:  # the counts are of simulated time
            simulated = (steps_done - steps_then) / n_steps * self.t_end
            rate = f"{simulated / (now - since):.3g} s/s"
        seconds = int(now - self._start)  # since the run started, not since the bar did
        elapsed = f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"
        self._bar.update(
            self._task, completed=self.fraction * self.t_end, rate=rate, elapsed=elapsed
        )

    def _open(self) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            Progress,
            TextColumn,
            TimeRemainingColumn,
        )

        # About 78 characters: one line of an 80-column terminal.
        self._bar = Progress(
            TextColumn("[bold]simulating"),
            BarColumn(bar_width=20),
            TextColumn("{task.completed:.4g}/{task.total:g} s"),
            TextColumn("{task.fields[rate]}"),
            TextColumn("[yellow]{task.fields[elapsed]}"),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=Console(file=sys.stderr),
            transient=True,
        )
        self._bar.start()
        self._task = self._bar.add_task(self.label, total=self.t_end, rate="", elapsed="")
        self._bar.update(self._task, completed=0.0)

    def close(self) -> None:
        """Remove the bar (it is transient: the finished run's summary follows it)."""
        if self._bar is not None:
            self._bar.stop()
            self._bar = None


class SweepProgress:
    """A sweep's progress callback, ``progress(runs_done, n_runs)``: a rich bar on stderr
    (runs done, runs per second, ETA) when stderr is a terminal.

    The rate is counted from the first call on, so the runs a resumed sweep found on
    disk do not inflate it.

    Examples
    --------
    >>> with SweepProgress(enabled=False) as progress:
    ...     progress(10, 40)
    >>> progress.done, progress.total
    (10, 40)
    """

    def __init__(self, *, enabled: bool | None = None) -> None:
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.done = 0
        self.total = 0
        self._first: tuple[float, int] | None = None
        self._bar = None
        self._task = None

    def __enter__(self) -> SweepProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __call__(self, runs_done: int, n_runs: int) -> None:
        """Note ``runs_done`` of ``n_runs`` runs finished."""
        self.done, self.total = runs_done, n_runs
        now = time.perf_counter()
        if self._first is None:
            self._first = (now, runs_done)
        if not self.enabled:
            return
        if self._bar is None:
            self._open(n_runs)
        since, then = self._first
        rate = f"{(runs_done - then) / (now - since):.3g} runs/s" if now > since else ""
        self._bar.update(self._task, completed=runs_done, rate=rate)

    def _open(self, total: int) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeRemainingColumn,
        )

        self._bar = Progress(
            TextColumn("[bold]sweeping"),
            BarColumn(bar_width=24),
            MofNCompleteColumn(),
            TextColumn("{task.fields[rate]}"),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=Console(file=sys.stderr),
            transient=True,
        )
        self._bar.start()
        self._task = self._bar.add_task("sweep", total=total, rate="")

    def close(self) -> None:
        """Remove the bar (the summary follows it)."""
        if self._bar is not None:
            self._bar.stop()
            self._bar = None
