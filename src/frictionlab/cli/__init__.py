"""The ``frictionlab`` command line. It only parses arguments and calls the API.

Each command group lives in its own module with a ``register(app)`` function. Help is
click's plain formatter (``rich_markup_mode=None``): paragraphs are re-wrapped to the
terminal, flags show no type, and ``--help`` imports no rich. Modules of the package are
imported inside the commands, so ``--help`` and ``--version`` load neither numpy nor
pydantic (``tests/cli/test_startup_imports.py``).
"""

from __future__ import annotations

import gc
import os
import sys
import threading
from typing import Annotated

import typer

from frictionlab.cli import (
    analysis,
    clean,
    codegen,
    compare,
    estimate,
    estimate_map,
    experiment,
    models,
    reproduce,
    simulate,
    sweep,
)
from frictionlab.cli import app as app_command
from frictionlab.cli._errors import EXIT_INTERRUPTED, StrictGroup, show_warnings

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
    cls=StrictGroup,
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
compare.register(app)
sweep.register(app)
models.register(app)
analysis.register(app)
reproduce.register(app)
estimate.register(app)
estimate_map.register(app)
experiment.register(app)
app_command.register(app)
clean.register(app)
codegen.register(app)


def main() -> None:
    """Entry point of the ``frictionlab`` script (and of ``python -m frictionlab``, which
    then names itself ``frictionlab`` in its help and completion script too)."""
    show_warnings()
    try:
        app(prog_name="frictionlab")
    except SystemExit as exc:
        if exc.code == EXIT_INTERRUPTED:
            _end_interrupted()
        raise
    except KeyboardInterrupt:  # one that reached past the command's own handling
        _end_interrupted()
        raise SystemExit(EXIT_INTERRUPTED) from None
    finally:
        # The interpreter's last garbage collections walk every object numba and
        # llvmlite left (0.4 s on a quiet machine, 1.5 s on a loaded one, after the
        # command has finished or a Ctrl-C has stopped it); they free nothing the
        # exiting process needs freed. Frozen objects are skipped; atexit still runs.
        gc.freeze()


_GRACE = 2.0
"""Seconds an interrupted command's leftover threads get to end before the process does."""


def _end_interrupted() -> None:
    """After a Ctrl-C: kill the process's live worker processes; if another thread is still
    running after a grace period, end the process at once (exit 130).

    A process pool's manager thread may be stuck reading a result its killed worker never
    finished, and the interpreter would wait for it at exit for ever. By now every output
    folder has been left as it was (the interrupt unwound through ``atomic_directory``).
    """
    processes = sys.modules.get("multiprocessing")
    if processes is not None:
        for child in processes.active_children():
            child.kill()
    others = [
        thread
        for thread in threading.enumerate()
        if thread is not threading.main_thread() and not thread.daemon
    ]
    for thread in others:
        thread.join(timeout=_GRACE)
    if any(thread.is_alive() for thread in others):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(EXIT_INTERRUPTED)
