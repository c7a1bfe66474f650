"""The ``frictionlab`` command line. It only parses arguments and calls the API.

Each command group lives in its own module with a ``register(app)`` function. Help is
click's plain formatter (``rich_markup_mode=None``): paragraphs are re-wrapped to the
terminal, flags show no type, and ``--help`` imports no rich. Modules of the package are
imported inside the commands, so ``--help`` and ``--version`` load neither numpy nor
pydantic (``tests/cli/test_startup_imports.py``).
"""

from __future__ import annotations

from typing import Annotated

import typer

from frictionlab.cli import analysis, estimate, reproduce, simulate
from frictionlab.cli import app as app_command

__all__ = ["app", "main"]

app = typer.Typer(
    name="frictionlab",
    help="Friction estimation and compensation for motion control.",
    no_args_is_help=True,
    # --install-completion / --show-completion for bash, zsh, fish and PowerShell.
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"max_content_width": 100},
)


def _print_version(value: bool) -> None:
    if value:
        from frictionlab import __version__

        typer.echo(f"frictionlab {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_print_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Friction estimation and compensation for motion control."""


simulate.register(app)
analysis.register(app)
reproduce.register(app)
estimate.register(app)
app_command.register(app)


def main() -> None:
    """Entry point of the ``frictionlab`` script (and of ``python -m frictionlab``, which
    then names itself ``frictionlab`` in its help and completion script too)."""
    app(prog_name="frictionlab")
