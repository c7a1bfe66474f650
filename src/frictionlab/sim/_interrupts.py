"""Holding a Ctrl-C back over a step that must not be cut in half."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

__all__ = ["interrupts_held"]


@contextlib.contextmanager
def interrupts_held() -> Iterator[None]:
    """Hold a Ctrl-C back during the block; raise it (KeyboardInterrupt) as the block ends.

    For steps that must not be cut in half: the fork of a pool's workers (a worker forked
    but not yet recorded by the pool would be left running, and the interpreter would wait
    for it at exit for ever) and numba's loading or compiling of the kernel (llvmlite's
    half-built objects print "Exception ignored ..." as they are collected). A compiled
    run cannot be interrupted anyway: the interrupt is raised when it returns, as before.

    The handler only notes the signal. (A signal mask would not do: the kernel may hand a
    process's SIGINT to another thread.) Outside the main thread it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: noted.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if noted:
        if callable(previous):
            previous(signal.SIGINT, None)  # Python's default handler raises KeyboardInterrupt
        elif previous == signal.SIG_DFL:
            raise KeyboardInterrupt
