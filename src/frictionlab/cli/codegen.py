"""CLI command ``codegen``: a streaming observer as dependency-free C99 for a microcontroller."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import staged_out as _staged_out
from frictionlab.cli.estimate import _parse_gamma

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    """Add ``codegen`` to ``app``."""

    @app.command()
    def codegen(
        observer: Annotated[
            str,
            typer.Option("--observer", help="adaptive, friedland-park or multi-parameter."),
        ],
        J: Annotated[float, typer.Option("--J", help="Observer inertia, kg·m² or kg.")],
        ts: Annotated[float, typer.Option("--ts", help="Sample time Ts, s.")],
        K: Annotated[
            float | None, typer.Option("--K", help="Observer gain K, 1/s (K·Ts <= 2).")
        ] = None,
        L: Annotated[
            float | None,
            typer.Option("--L", help="Adaptive observer's gain L, 1/s² (L·Ts² <= 4)."),
        ] = None,
        gamma: Annotated[
            str | None,
            typer.Option("--gamma", help="Multi-parameter gains, e.g. coulomb=1296,viscous=3000."),
        ] = None,
        terms: Annotated[
            str | None,
            typer.Option("--terms", help="Multi-parameter terms (default: those of --gamma)."),
        ] = None,
        fp_k: Annotated[float | None, typer.Option("--fp-k", help="Friedland–Park k.")] = None,
        fp_mu: Annotated[float, typer.Option("--fp-mu", help="Friedland–Park μ (>= 1).")] = 1.0,
        precision: Annotated[
            str, typer.Option("--precision", help="The C type of the reals: double or float.")
        ] = "double",
        out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path(
            "frictionlab-observer-c"
        ),
    ) -> None:
        """Write the observer as dependency-free C99 (from the Python observer's own kernel).

        Writes into OUT (replaced whole): frictionlab_observer.h/.c (state struct, init,
        reset, step), harness.c (w,u lines in; estimate and state out), README.md and the
        Arduino sketch frictionlab_compensation/. Gains beyond the discretisation's
        stability limit are refused with the limit. Exit status 0, 2 on bad input.
        """
        from frictionlab._params import ParameterError
        from frictionlab.codegen import generate_observer_c, observer_from_gains

        gains = _parse_gamma(gamma)
        chosen = tuple(t.strip() for t in (terms or "").split(",") if t.strip())
        if not chosen and gains is not None:
            chosen = tuple(gains)
        _check_out(out)
        try:
            built = observer_from_gains(
                observer, J=J, Ts=ts, K=K, L=L, gamma=gains, k=fp_k, mu=fp_mu,
                **({"terms": chosen} if chosen else {}),
            )  # fmt: skip
            generated = generate_observer_c(built, precision)
        except ParameterError as exc:
            raise _fail(str(exc)) from None
        with _staged_out(out) as staging:
            generated.write_into(staging)
        typer.echo(
            f"wrote {observer} observer ({precision}) into {out}: " + ", ".join(generated.files)
        )
