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
        folder: Annotated[str, typer.Argument(help="An output folder (--out of a run).")],
    ) -> None:
        """Restore or remove what an interrupted run left beside FOLDER.

        A run killed between the two renames of its output swap leaves FOLDER missing and
        the previous results in .FOLDER.old.*: they are put back. Staging folders
        (.FOLDER.new.*) and other set-aside copies are removed. The next run into FOLDER
        does the same by itself. Waits while another run writes FOLDER. Exit status 0, or 2
        when FOLDER is empty, the current folder or one above it, or its parent cannot
        be written.
        """
        from frictionlab.io.atomic import clean_output

        if not folder.strip():
            raise fail(
                f"FOLDER: {folder!r} names no folder; give the --out folder of a run"
            ) from None
        if Path.cwd().is_relative_to(Path(folder).resolve()):
            raise fail(
                f"FOLDER: {folder} is the current folder or one above it, which no run "
                "writes (--out refuses it); give the --out folder of a run"
            )
        try:
            actions = clean_output(folder)
        except OSError as exc:
            raise fail(f"cannot clean {folder}: {exc}") from None
        for line in actions:
            typer.echo(line)
        if not actions:
            typer.echo(f"nothing to clean beside {folder}")
