"""The ``frictionlab`` command line. It only parses arguments and calls the API.

Each command group lives in its own module with a ``register(app)`` function.
"""

from __future__ import annotations

import os
import sys

import typer

from frictionlab.cli import analysis, clean, reproduce, simulate
from frictionlab.cli._errors import StrictGroup, show_warnings

__all__ = ["app", "main"]

app = typer.Typer(
    name="frictionlab",
    help="Friction estimation and compensation for motion control.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    cls=StrictGroup,
)

simulate.register(app)
analysis.register(app)
reproduce.register(app)
clean.register(app)


def main() -> None:
    """Entry point of the ``frictionlab`` script."""
    show_warnings()
    try:
        app()
    except SystemExit as exc:
        batch = sys.modules.get("frictionlab.sim.batch")
        if batch is not None and batch.pool_left_running():
            # After a Ctrl-C, a process pool's manager thread may be stuck reading a
            # result its killed worker never finished; the interpreter would wait for it
            # at exit for ever. Everything else is cleaned up by now: end here.
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(exc.code if isinstance(exc.code, int) else 1)
        raise
