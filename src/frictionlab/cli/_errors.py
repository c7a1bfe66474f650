"""How the command line reports an error: the message on stderr and the exit code.

The one place that maps frictionlab's error family (:mod:`frictionlab.errors`) to exit
codes: 1 for a simulation that failed (``SimulationError``, ``BatchError``), 2 for
every other error (bad input: a parameter out of range, an unknown name, an output
folder that may not be replaced, an unreadable log).
"""

from __future__ import annotations

import typer

from frictionlab.errors import BatchError, SimulationError

__all__ = ["EXIT_BAD_INPUT", "EXIT_FAILED_RUN", "exit_code", "fail", "message"]

EXIT_FAILED_RUN = 1
"""Exit code of a simulation that failed (the input was valid)."""
EXIT_BAD_INPUT = 2
"""Exit code of bad input; also typer's code for a bad option."""


def exit_code(exc: BaseException) -> int:
    """The exit code for ``exc``: 1 for a failed simulation, 2 for anything else."""
    return EXIT_FAILED_RUN if isinstance(exc, SimulationError | BatchError) else EXIT_BAD_INPUT


def message(exc: BaseException) -> str:
    """The text of ``exc``; a plain KeyError's own quotes around it removed, nothing else."""
    if isinstance(exc, KeyError) and len(exc.args) == 1 and isinstance(exc.args[0], str):
        return exc.args[0]
    return str(exc)


def fail(text: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``error: text`` on stderr; the :class:`typer.Exit` to raise with ``code``."""
    typer.echo(f"error: {text}", err=True)
    return typer.Exit(code=code)
