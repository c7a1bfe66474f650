"""CLI command ``estimate-map``: the steady-state friction map from constant-velocity runs."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import staged_out as _staged_out
from frictionlab.cli._options import (
    CountsPerUnit,
    DropDuplicates,
    PositionUnit,
    TimeUnit,
    VelocityUnit,
)

if TYPE_CHECKING:
    from frictionlab.estimation import StaticMapFit

__all__ = ["register"]


def _print_summary(fit: StaticMapFit) -> None:
    """Points, then one row per model: parameters ± std, RMS, LOO RMS, BIC."""
    axis = fit.axis
    typer.echo(
        f"{len(fit.points)} plateau(s) from {len(fit.sources)} file(s); velocity "
        f"[{axis.velocity}], {axis.force_name} [{axis.force}]"
    )
    cut = (
        "the first 20 % of each plateau (the default; --settle S for S seconds)"
        if fit.settle is None
        else f"the first {fit.settle:g} s of each plateau (--settle)"
    )
    typer.echo(f"transient cut: {cut}; levels: median/MAD, spikes set aside, mean ± std")
    for source in fit.sources:
        if source["units"]:
            units = ", ".join(f"{r} {u}" for r, u in source["units"].items())
            typer.echo(f"  {Path(source['file']).name}: units read: {units}")
    for p in fit.points:
        extra = f", {p.n_outliers} outlier(s) set aside" if p.n_outliers else ""
        typer.echo(
            f"  {Path(p.file).name} t {p.t_start:.4g}-{p.t_end:.4g} s: v = {p.velocity:.6g} "
            f"± {p.velocity_std:.2g}, u = {p.force:.6g} ± {p.force_std:.2g} (n = {p.n}{extra})"
        )
    for line in fit.skipped:
        typer.echo(f"  skipped: {line}")
    typer.echo(f"{'model':15s}{'BIC':>10s}{'RMS':>11s}{'LOO RMS':>11s}  parameters (± 1 std)")
    for name, model in fit.models.items():
        if model.steady_state_of is not None:
            continue
        params = ", ".join(
            f"{k} = {e.value:.5g} ± {'n/a' if e.std is None else f'{e.std:.2g}'} {e.unit}"
            for k, e in model.parameters.items()
        )
        cv = "n/a" if model.cv_rms is None else f"{model.cv_rms:.4g}"
        mark = "*" if name == fit.selected else " "
        typer.echo(f"{mark}{name:14s}{model.bic:>10.2f}{model.rms:>11.4g}{cv:>11s}  {params}")
        for note in model.notes:
            typer.echo(f"{'':15s}({note})")
    for name, why in fit.not_fitted.items():
        typer.echo(f"not fitted: {name} ({why})")
    twins = [f"{n} -> {m.steady_state_of}" for n, m in fit.models.items() if m.steady_state_of]
    if twins:
        typer.echo(f"steady state of the dynamic models: {', '.join(twins)}")
    sel = fit.selection
    if sel.runner_up is None:
        typer.echo(f"selected: {sel.selected} (the only model fitted)")
    else:
        typer.echo(
            f"selected: {sel.selected} by BIC; ΔBIC {sel.delta_bic:.3g} to {sel.runner_up}: "
            f"{sel.evidence}" + (" (the data hardly tell them apart)" if sel.marginal else "")
        )
    typer.echo(f"rule: {sel.rule}")


def register(app: typer.Typer) -> None:
    """Add ``estimate-map`` to ``app``."""

    @app.command("estimate-map")
    def estimate_map(
        runs: Annotated[
            list[Path],
            typer.Argument(metavar="RUN...", help="Constant-velocity logs (CSV or .mat)."),
        ],
        columns: Annotated[
            str,
            typer.Option(
                "--columns",
                help="time=NAME,velocity=NAME|position=NAME,input=NAME; a NAME may be a "
                "0-based index.",
            ),
        ],
        input_gain: Annotated[
            float, typer.Option("--input-gain", help="u = gain · input column (e.g. N·m/V).")
        ] = 1.0,
        axis: Annotated[str, typer.Option("--axis", help="rotary (rad, N·m) or linear (m, N).")] = (
            "rotary"
        ),
        models: Annotated[
            str | None,
            typer.Option(
                "--models", help="Comma-separated catalogue names (default: every static map)."
            ),
        ] = None,
        settle: Annotated[
            float | None,
            typer.Option(
                "--settle", help="Transient cut per plateau, s (default: 20 % of each plateau)."
            ),
        ] = None,
        offset: Annotated[
            bool, typer.Option("--offset", help="Fit a constant offset (a load) with each map.")
        ] = False,
        min_samples: Annotated[
            int, typer.Option("--min-samples", help="Fewest samples a plateau keeps.")
        ] = 20,
        drop_duplicates: DropDuplicates = False,
        time_unit: TimeUnit = None,
        velocity_unit: VelocityUnit = None,
        position_unit: PositionUnit = None,
        counts_per_unit: CountsPerUnit = None,
        cutoff: Annotated[
            float | None,
            typer.Option(
                "--cutoff", help="A position log's derivative cut-off, Hz (default 20 or fs/10)."
            ),
        ] = None,
        out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path(
            "frictionlab-map"
        ),
        as_json: Annotated[bool, typer.Option("--json", help="Print map.json.")] = False,
    ) -> None:
        """Fit the steady-state friction map of every static model to constant-velocity runs.

        Each RUN holds one plateau (one file per speed) or several, which are found.
        Writes into OUT (replaced whole): map.json, friction.toml (the selected model's
        [friction] table), map.png/.svg. Exit status 0, 2 on bad input.
        """
        from frictionlab.errors import FrictionLabError
        from frictionlab.estimation import estimate_map as fit_map
        from frictionlab.io.maps import map_json, write_map_files
        from frictionlab.plotting.static_map import save_static_map_figure

        chosen = None if models is None else [m.strip() for m in models.split(",") if m.strip()]
        _check_out(out)
        try:
            fit = fit_map(
                runs, columns, settle=settle, models=chosen, offset=offset,
                min_samples=min_samples, input_gain=input_gain, axis=axis,
                drop_duplicates=drop_duplicates, time_unit=time_unit,
                velocity_unit=velocity_unit, position_unit=position_unit,
                counts_per_unit=counts_per_unit, cutoff=cutoff,
            )  # fmt: skip
        except FrictionLabError as exc:
            from frictionlab.cli._errors import message

            raise _fail(message(exc)) from None
        with _staged_out(out) as staging:
            files = write_map_files(fit, staging)
            files += save_static_map_figure(fit, staging)
        if as_json:
            typer.echo(map_json(fit), nl=False)
            return
        _print_summary(fit)
        typer.echo(f"wrote {', '.join(str(out / p.name) for p in files)}")
