"""The ``frictionlab`` command line. It only parses arguments and calls the API.

Each command group lives in its own module with a ``register(app)`` function.
"""

from __future__ import annotations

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
    app()
