"""CLI command ``reproduce`` (the paper's section 4)."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated

import typer

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    """Add ``reproduce`` to ``app``."""

    @app.command()
    def reproduce(
        out: Annotated[
            Path, typer.Option(help="Output folder (replaced whole on success).")
        ] = Path("frictionlab-reproduction"),
        dt: Annotated[
            float | None,
            typer.Option(help="RK4 step, s (default 1e-6, the paper's; 5e-6 with --quick)."),
        ] = None,
        quick: Annotated[
            bool, typer.Option("--quick", help="Coarse, faster pass (dt = 5e-6 s).")
        ] = False,
        jobs: Annotated[
            int | None, typer.Option(help="Worker processes (default: one per core).", min=1)
        ] = None,
    ) -> None:
        """Regenerate figures 2-5, the design table, the metrics and a report of section 4.

        Exit status 0 on success, 1 when a simulation fails, 2 on bad input (a step that
        is not a finite positive number, an output folder that may not be replaced).
        """
        from frictionlab.cli._errors import exit_code, fail
        from frictionlab.errors import FrictionLabError
        from frictionlab.report.reproduction import reproduce as run
        from frictionlab.sim.batch import BatchError

        if dt is not None and not (math.isfinite(dt) and dt > 0):
            raise fail(f"--dt must be a finite number > 0 s, got {dt}")
        try:
            summary = run(out, dt=dt, quick=quick, jobs=jobs)
        except BatchError as exc:
            exit_now = fail(str(exc), exit_code(exc))
            typer.echo(f"{out} was left unchanged.", err=True)
            raise exit_now from None
        except (FrictionLabError, ValueError, OSError) as exc:
            # ParameterError is a ValueError; the output folder's checks raise
            # NotADirectoryError / FileExistsError (OSError) or ValueError.
            raise fail(str(exc), exit_code(exc)) from None
        typer.echo(
            f"reproduced section 4 at dt = {summary.settings.dt:g} s in "
            f"{summary.wall_seconds:.1f} s ({summary.simulation_seconds:.1f} s simulating)"
        )
        for claim in summary.claims:
            caveat = f"  ({claim.caveat})" if claim.caveat else ""  # shown with the verdict
            typer.echo(f"  {claim.verdict:17s} {claim.key}{caveat}")
        typer.echo(f"wrote {summary.out / 'report.html'} and {summary.out / 'report.md'}")
        sys.stdout.flush()
