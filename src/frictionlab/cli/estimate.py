"""CLI command ``estimate``: friction from a measured log (least squares and observers)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import exit_code as _exit_code
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import staged_out as _staged_out
from frictionlab.cli._options import (
    CountsPerUnit,
    DropDuplicates,
    PositionUnit,
    TimeUnit,
    VelocityUnit,
)
from frictionlab.errors import bounded_repr

if TYPE_CHECKING:
    from frictionlab.estimation import FrictionEstimate

__all__ = ["register"]


def _parse_gamma(text: str | None) -> dict[str, float] | None:
    if text is None:
        return None
    out = {}
    for item in (s.strip() for s in text.split(",") if s.strip()):
        term, sep, value = item.partition("=")
        try:
            out[term.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise _fail(f"--gamma: {item!r} is not TERM=NUMBER (e.g. coulomb=25,viscous=3000)")
    return out


def _print_summary(result: FrictionEstimate) -> None:
    """The estimates as a table, one row per method, with the force errors."""
    axis = result.log.axis
    log = result.log
    typer.echo(
        f"{log.path.name}: {log.n_samples} samples, Ts = {log.sample_time:.6g} s, "
        f"{axis.kind} axis; {result.derivatives.method} derivatives, -3 dB at "
        f"{result.derivatives.cutoff:.4g} Hz"
    )
    if log.units:
        typer.echo("  units read: " + ", ".join(f"{r} {u}" for r, u in log.units.items()))
    for repair in log.repairs:
        typer.echo(f"  repair: {repair}")
    from frictionlab.estimation import FRICTION_TERMS

    terms = ("inertia", *FRICTION_TERMS)
    estimates = result.estimates
    shown = [t for t in terms if any(t in e for e in estimates.values())]
    typer.echo(
        f"{'method':18s}"
        + "".join(f"{t + ' [' + axis.unit(t) + ']':>26s}" for t in shown)
        + f"{'force error':>13s}"
    )
    for method, values in estimates.items():
        cells = []
        for t in shown:
            e = values.get(t)
            if e is None:
                cells.append(f"{'–':>26s}")
            else:
                std = "n/a" if e.std is None else f"{e.std:.3g}"
                cells.append(f"{f'{e.value:.6g} ± {std}':>26s}")
        typer.echo(f"{method:18s}" + "".join(cells) + f"{100 * result.errors[method]:>12.2f}%")
    ls = result.least_squares
    typer.echo(
        f"least squares: condition number {ls.condition_number:.4g}, {ls.samples} rows "
        f"(decimation {ls.decimation}); observers' J = {result.inertia:.6g} {axis.inertia}"
    )
    typer.echo(
        "(least squares: ± 1 std; observers: mean ± std over the last "
        f"{100 * result.settings['observers']['tail_fraction']:.0f} % of the log)"
    )


def _print_output_error(result: FrictionEstimate) -> None:
    """The output-error fits, best first: parameters, fit and held-out errors."""
    if not result.output_error:
        return
    axis = result.log.axis
    first = next(iter(result.output_error.values()))
    fraction = first.settings["validation_fraction"]
    closed = first.settings.get("loop") is not None
    signal, unit = ("force", axis.force) if closed else ("velocity", axis.velocity)
    how = "inside the log's cascade loop (DIDIM)" if closed else "open loop"
    typer.echo(
        f"output error ({signal}, {how}, RK4 through the engine; fit on the first "
        f"{100 * (1 - fraction):.0f} %, validated on the last {100 * fraction:.0f} %), "
        "best first:"
    )
    typer.echo(f"{'rank':>4s}  {'model':15s}{'fit':>9s}{'validation':>12s}{'sims':>6s}  parameters")
    for rank, (model, fit) in enumerate(result.output_error.items(), start=1):
        params = ", ".join(
            f"{name} = {e.value:.5g}" + ("" if not e.std else f" ± {e.std:.2g}")
            for name, e in fit.parameters.items()
            if name != "inertia" or not fit.settings["inertia_fixed"]
        )
        typer.echo(
            f"{rank:>4d}  {model:15s}{fit.fit_percent:>8.2f}%{fit.validation_percent:>11.2f}%"
            f"{fit.simulations:>6d}  {params}"
        )
    typer.echo(
        f"(errors: RMS {signal} error as % of the RMS {signal}, {unit}; ± 1 std "
        "from the Jacobian)"
    )
    for model, fit in result.output_error.items():
        typer.echo(f"start of {model}: {fit.settings['start_from']}")


def register(app: typer.Typer) -> None:
    """Add ``estimate`` to ``app``."""

    @app.command()
    def estimate(
        log_file: Annotated[Path, typer.Argument(metavar="LOG", help="CSV (header row) or .mat.")],
        columns: Annotated[
            str,
            typer.Option(
                "--columns",
                help="time=NAME,position=NAME|velocity=NAME,input=NAME (the log's names).",
            ),
        ],
        input_gain: Annotated[
            float, typer.Option("--input-gain", help="u = gain · input column (e.g. N/V).")
        ] = 1.0,
        inertia: Annotated[
            float | None,
            typer.Option("--inertia", help="Known J (kg·m² or kg); default: identified."),
        ] = None,
        observers: Annotated[
            str,
            typer.Option(
                "--observers",
                help="Comma-separated: adaptive,multi-parameter,friedland-park, or none.",
            ),
        ] = "adaptive,multi-parameter,friedland-park",
        axis: Annotated[str, typer.Option("--axis", help="rotary (rad, N·m) or linear (m, N).")] = (
            "rotary"
        ),
        terms: Annotated[
            str,
            typer.Option(
                "--terms",
                help="Friction terms: coulomb (or coulomb_positive,coulomb_negative), viscous, "
                "offset.",
            ),
        ] = "coulomb,viscous,offset",
        differentiation: Annotated[
            str, typer.Option("--differentiation", help="butterworth or savgol.")
        ] = "butterworth",
        cutoff: Annotated[
            float | None,
            typer.Option(
                "--cutoff",
                help="Butterworth design cut-off, Hz (default fs/10); savgol: the -3 dB point "
                "the window is chosen for.",
            ),
        ] = None,
        window: Annotated[
            int | None, typer.Option("--window", help="Savitzky–Golay window (odd), samples.")
        ] = None,
        polyorder: Annotated[int, typer.Option("--polyorder", help="Savitzky–Golay degree.")] = 3,
        decimation: Annotated[
            int | None,
            typer.Option("--decimation", help="Least-squares decimation (default fs/cut-off)."),
        ] = None,
        deadband: Annotated[
            float, typer.Option("--deadband", help="Least squares ignores |q'| <= this.")
        ] = 0.0,
        settling_time: Annotated[
            float | None,
            typer.Option(
                "--settling-time", help="Observers' settling time, s (default 5 % of the log)."
            ),
        ] = None,
        K: Annotated[float | None, typer.Option("--K", help="Observer gain K, 1/s.")] = None,
        L: Annotated[float | None, typer.Option("--L", help="Adaptation gain L, 1/s².")] = None,
        gamma: Annotated[
            str | None,
            typer.Option("--gamma", help="Multi-parameter gains, e.g. coulomb=25,viscous=3000."),
        ] = None,
        fp_k: Annotated[float | None, typer.Option("--fp-k", help="Friedland–Park k.")] = None,
        fp_mu: Annotated[float, typer.Option("--fp-mu", help="Friedland–Park μ (>= 1).")] = 1.0,
        fit_model: Annotated[
            str | None,
            typer.Option(
                "--fit-model",
                help="Fit catalogue model(s) by output error: lugre,dahl,elasto-plastic,"
                "stribeck,coulomb,tanh,karnopp,coulomb-stick,asymmetric, or all.",
            ),
        ] = None,
        oe_windows: Annotated[
            int,
            typer.Option(
                "--oe-windows",
                help="Output error: windows, each simulated from the measured state (>= 1).",
            ),
        ] = 1,
        oe_validation: Annotated[
            float,
            typer.Option("--oe-validation", help="Output error: held-out end of the log, 0.1-0.5."),
        ] = 0.25,
        oe_dt: Annotated[
            float | None,
            typer.Option("--oe-dt", help="Output error: RK4 step, s (default from the model)."),
        ] = None,
        oe_loop: Annotated[
            str,
            typer.Option(
                "--oe-loop",
                help="Output error: open (the input drives the axis, velocity fitted) or "
                "cascade (the axis inside the log's position loop, DIDIM: needs "
                "--oe-kp, --oe-kv and a reference= column; the force is fitted).",
            ),
        ] = "open",
        oe_kp: Annotated[
            float | None,
            typer.Option("--oe-kp", help="--oe-loop cascade: position gain, 1/s (> 0)."),
        ] = None,
        oe_kv: Annotated[
            float | None,
            typer.Option(
                "--oe-kv",
                help="--oe-loop cascade: velocity gain, input column's units per velocity "
                "(> 0; --input-gain scales it as the input).",
            ),
        ] = None,
        oe_ki: Annotated[
            float,
            typer.Option(
                "--oe-ki",
                help="--oe-loop cascade: velocity integral gain, input column's units per "
                "position (>= 0; 0, the default, is a P velocity controller).",
            ),
        ] = 0.0,
        oe_start: Annotated[
            Path | None,
            typer.Option(
                "--oe-start",
                help="Output error: start each model from this map.json (estimate-map): "
                "its entry, or its steady-state twin's (lugre: stribeck); least squares "
                "for what the map lacks.",
            ),
        ] = None,
        jobs: Annotated[
            int | None,
            typer.Option("--jobs", help="Output error: worker processes (default: the cores)."),
        ] = None,
        drop_duplicates: DropDuplicates = False,
        time_unit: TimeUnit = None,
        velocity_unit: VelocityUnit = None,
        position_unit: PositionUnit = None,
        counts_per_unit: CountsPerUnit = None,
        time_tolerance: Annotated[
            float,
            typer.Option("--time-tolerance", help="Allowed time-step deviation, fraction of Ts."),
        ] = 0.01,
        out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path(
            "frictionlab-estimate"
        ),
        as_json: Annotated[bool, typer.Option("--json", help="Print estimates.json.")] = False,
    ) -> None:
        """Estimate friction from a measured log: least squares, observers, output error.

        Writes into OUT (replaced whole): estimates.json, estimates_over_time.csv and .nc,
        estimates_over_time.png/.svg and friction_vs_velocity.png/.svg, and with
        --fit-model output_error.png/.svg. Exit status 0, 2 on bad input, 1 when an
        output-error simulation fails.
        """
        from frictionlab._params import ParameterError
        from frictionlab.errors import SimulationError
        from frictionlab.estimation import ExcitationWarning, estimate_friction
        from frictionlab.estimation.output_error import parse_models
        from frictionlab.io.estimates import write_estimate_files
        from frictionlab.io.logs import LogError, read_log
        from frictionlab.plotting.estimates import save_estimate_figures

        chosen = [] if observers.strip() == "none" else [
            o.strip() for o in observers.split(",") if o.strip()
        ]  # fmt: skip
        if not chosen and observers.strip() != "none":
            raise _fail(
                f"--observers: {bounded_repr(observers)} names no observer; give some of "
                "adaptive,multi-parameter,friedland-park, or none"
            )
        gains = _parse_gamma(gamma)
        try:
            models = parse_models(fit_model) if fit_model is not None else ()
        except ParameterError as exc:
            raise _fail(str(exc)) from None
        if jobs is not None and jobs < 1:
            raise _fail(f"--jobs must be >= 1; got {jobs}")
        _check_loop_options(oe_loop, oe_kp, oe_kv, oe_ki, fit_model)
        if oe_start is not None and fit_model is None:
            raise _fail("--oe-start needs --fit-model (it is an output-error setting)")
        _check_out(out)
        try:
            log = read_log(
                log_file, columns, input_gain=input_gain, axis=axis,
                drop_duplicates=drop_duplicates, time_tolerance=time_tolerance,
                time_unit=time_unit, velocity_unit=velocity_unit, position_unit=position_unit,
                counts_per_unit=counts_per_unit,
            )  # fmt: skip
            start = None
            if oe_start is not None:
                from frictionlab.estimation.oe_start import read_map_start

                start = read_map_start(oe_start)
            loop = None
            if oe_loop == "cascade":
                from frictionlab.estimation import ClosedLoop

                if log.reference is None:
                    raise ParameterError(
                        "--oe-loop cascade needs the loop's reference: --columns ...,"
                        "reference=NAME"
                    )
                loop = ClosedLoop(kp=oe_kp, kv=oe_kv, ki=oe_ki, reference=log.reference)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", ExcitationWarning)
                result = estimate_friction(
                    log, inertia=inertia, terms=tuple(t.strip() for t in terms.split(",")),
                    observers=tuple(chosen), method=differentiation, cutoff=cutoff,
                    window=window, polyorder=polyorder, decimation=decimation,
                    deadband=deadband, settling_time=settling_time, K=K, L=L, gamma=gains,
                    fp_k=fp_k, fp_mu=fp_mu, fit_models=models, oe_windows=oe_windows,
                    oe_validation=oe_validation, oe_dt=oe_dt, jobs=jobs,
                    oe_loop=loop, oe_start=start,
                )  # fmt: skip
        except (LogError, ParameterError) as exc:
            raise _fail(str(exc)) from None
        except SimulationError as exc:
            raise _fail(str(exc), _exit_code(exc)) from None
        for w in caught:
            if issubclass(w.category, ExcitationWarning):
                typer.echo(f"warning: {w.message}", err=True)
            else:  # not ours to word: pass it on as it came
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        with _staged_out(out) as staging:
            files = write_estimate_files(result, staging)
            files += save_estimate_figures(result, staging)
        if as_json:
            typer.echo((out / "estimates.json").read_text(encoding="utf-8"), nl=False)
            return
        _print_summary(result)
        _print_output_error(result)
        typer.echo(f"wrote {', '.join(str(out / p.name) for p in files)}")


def _check_loop_options(oe_loop, kp, kv, ki, fit_model) -> None:
    """``--oe-loop`` and its gains, before the log is read."""
    if oe_loop not in ("open", "cascade"):
        raise _fail(f"--oe-loop must be open or cascade; got {bounded_repr(oe_loop)}")
    gains = {"--oe-kp": kp, "--oe-kv": kv, "--oe-ki": ki or None}
    if oe_loop == "open":
        given = [name for name, value in gains.items() if value is not None]
        if given:
            raise _fail(f"{', '.join(given)} need(s) --oe-loop cascade")
        return
    if fit_model is None:
        raise _fail("--oe-loop cascade needs --fit-model (it is an output-error setting)")
    checks = (("--oe-kp", kp, "> 0"), ("--oe-kv", kv, "> 0"), ("--oe-ki", ki, ">= 0"))
    for name, value, low in checks:
        if value is None:
            raise _fail(f"--oe-loop cascade needs {name} (the drive's gain)")
        if not (math.isfinite(value) and (value > 0 if low == "> 0" else value >= 0)):
            raise _fail(f"{name} must be a finite number {low}; got {value!r}")
