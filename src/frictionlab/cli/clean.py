"""CLI command ``clean``: restore or remove what an interrupted run left beside a folder."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from frictionlab.cli._errors import fail

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    """Add ``clean`` to ``app``."""

    @app.command()
    def clean(
        folder: Annotated[Path, typer.Argument(help="An output folder (--out of a run).")],
    ) -> None:
        """Restore or remove what an interrupted run left beside FOLDER.

        A run killed between the two renames of its output swap leaves FOLDER missing and
        the previous results in .FOLDER.old.*: they are put back. Staging folders
        (.FOLDER.new.*) and other set-aside copies are removed. The next run into FOLDER
        does the same by itself. Waits while another run writes FOLDER. Exit status 0, or 2
        when FOLDER's parent cannot be written.
        """
        from frictionlab.io.atomic import clean_output

        try:
            actions = clean_output(folder)
        except OSError as exc:
            raise fail(f"cannot clean {folder}: {exc}") from None
        for line in actions:
            typer.echo(line)
        if not actions:
            typer.echo(f"nothing to clean beside {folder}")
