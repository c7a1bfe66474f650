"""CLI commands ``scenarios`` and ``simulate`` (``compare``: :mod:`frictionlab.cli.compare`)."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated

import typer

from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import exit_code
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import message as _message
from frictionlab.cli._errors import staged_out as _staged_out
from frictionlab.cli._options import Atol, Rtol

__all__ = ["register"]


def _metric_lines(metrics: dict[str, float | None]) -> list[str]:
    """``name  value unit`` per metric, ``n/a`` where one does not apply."""
    from frictionlab.sim.series import METRIC_UNITS

    lines = []
    for key, value in metrics.items():
        shown = "n/a" if value is None else f"{value:.8g} {METRIC_UNITS[key]}"
        lines.append(f"  {key:28s} {shown}")
    return lines


def _settings_dict(settings) -> dict[str, float | str]:
    return {
        "integrator": settings.integrator,
        "dt": settings.dt,
        "rtol": settings.rtol,
        "atol": settings.atol,
        "t_end": settings.t_end,
        "output_rate": settings.output_rate,
        "trace_rate": settings.trace_rate,
    }


def _sampling_dict(scenario) -> dict[str, float] | None:
    """The sample times of a sampled loop (s), or None for a continuous one."""
    times = scenario.sampling
    if times is None:
        return None
    return {"controller_sample_time": times.controller,
            "compensator_sample_time": times.compensator}  # fmt: skip


def _print_json(payload: dict) -> None:
    """One JSON object on stdout; NaN and infinities become null (as ``design`` prints)."""
    from frictionlab.cli.analysis import _finite

    typer.echo(json.dumps(_finite(payload), allow_nan=False))


def _check_format(trace_format: str | None) -> str | None:
    """The ``--format`` given, lower case, checked before any simulating."""
    from frictionlab.io.results import FORMATS

    if trace_format is None:
        return None
    name = trace_format.lower()
    if name not in FORMATS:
        raise _fail(f"--format must be one of {', '.join(FORMATS)}; got {trace_format!r}")
    if name == "parquet":
        import importlib.util

        if importlib.util.find_spec("pyarrow") is None:
            raise _fail(
                "--format parquet needs pyarrow (pip install 'frictionlab[parquet]'); "
                "csv, nc and mat need nothing more"
            )
    return name


def _trace_format(chosen: str | None, n_values: int) -> tuple[str, str]:
    """``(format, why)``: the one given, or CSV up to ``CSV_MAX_VALUES`` and netCDF above."""
    from frictionlab.io.results import CSV_MAX_VALUES, default_format

    if chosen is not None:
        return chosen, ""
    name = default_format(n_values, 1)
    if name == "csv":
        return name, ""
    return name, (
        f"netCDF, the default for a trace of {n_values:.3g} values (above {CSV_MAX_VALUES:.0e}, "
        "CSV is slow to write and to read); --format csv to have CSV"
    )


def _refuse_unused_step_options(integrator: str, **given: float | None) -> None:
    """Refuse a step option the integrator would ignore: ``--dt`` is RK4's fixed step
    (dopri5 chooses its own), ``--rtol``/``--atol`` are dopri5's tolerances."""
    unused = ("dt",) if integrator == "dopri5" else ("rtol", "atol")
    named = [f"--{name}" for name in unused if given.get(name) is not None]
    if not named:
        return
    if integrator == "dopri5":
        raise _fail(
            "--dt is RK4's fixed step and dopri5 chooses its own steps, so it would be "
            "ignored; drop --dt (dopri5's accuracy is --rtol/--atol) or use --integrator rk4"
        )
    verb, what = ("is", "tolerance") if len(named) == 1 else ("are", "tolerances")
    raise _fail(
        f"{' and '.join(named)} {verb} dopri5's {what}, which the fixed-step rk4 integrator "
        "of this run would ignore; drop it or use --integrator dopri5"
    )


def register(app: typer.Typer) -> None:
    """Add ``scenarios`` and ``simulate`` to ``app``."""

    @app.command()
    def scenarios() -> None:
        """List the built-in scenarios."""
        from frictionlab.sim.paper import SCENARIOS

        for name in SCENARIOS:
            typer.echo(f"{name:40s} {SCENARIOS.get(name).description}")

    @app.command()
    def simulate(
        scenario_file: Annotated[
            Path | None, typer.Argument(help="TOML scenario file (or use --scenario).")
        ] = None,
        scenario: Annotated[
            str | None, typer.Option("--scenario", "-s", help="Built-in scenario name.")
        ] = None,
        out: Annotated[Path, typer.Option(help="Output folder.")] = Path("frictionlab-out"),
        dt: Annotated[float | None, typer.Option(help="RK4 step, s (default: scenario's).")] = None,
        t_end: Annotated[
            float | None, typer.Option("--t-end", help="Simulated time, s (default: scenario's).")
        ] = None,
        output_rate: Annotated[
            float | None,
            typer.Option("--output-rate", help="Trace rate, Hz (default: scenario's)."),
        ] = None,
        integrator: Annotated[
            str | None,
            typer.Option(
                metavar="rk4|dopri5",
                help="rk4: fixed step dt (the paper's); dopri5: adaptive Dormand-Prince 5(4) "
                "with every switch located (default: scenario's, else rk4).",
            ),
        ] = None,
        rtol: Rtol = None,
        atol: Atol = None,
        check_convergence: Annotated[
            bool,
            typer.Option(
                "--check-convergence",
                help="Rerun at dt/2 (dopri5: rtol and atol / 100) and report each metric's change.",
            ),
        ] = False,
        trace_format: Annotated[
            str | None,
            typer.Option(
                "--format",
                metavar="csv|nc|mat|parquet",
                # 4e6 is io.results.CSV_MAX_VALUES (not imported here: --help stays light).
                help="Format of the trace file (default: csv, or nc for a trace of more "
                "than 4e6 values).",
            ),
        ] = None,
        set_values: Annotated[
            list[str] | None,
            typer.Option(
                "--set",
                metavar="PATH=VALUE",
                help="A parameter by its scenario path, repeatable (plant.J=4e-4, "
                "compensator.K=50, controller.sample_time=1e-3).",
            ),
        ] = None,
        as_json: Annotated[
            bool, typer.Option("--json", help="Print one JSON object (metrics with units).")
        ] = False,
    ) -> None:
        """Simulate one scenario; write metrics.json, the trace and figure.png into OUT.

        OUT is replaced whole (a new folder, or one an earlier frictionlab run wrote); a
        folder of other files is refused. The trace is trace.csv, or trace.nc (netCDF)
        for a trace of more than 4e6 values, or the --format given.

        Exit status: 0 on success, 1 when the simulation fails, 2 on bad input.
        """
        from frictionlab._params import ParameterError
        from frictionlab.io.atomic import write_text_atomic
        from frictionlab.io.results import FORMATS, save_result, write_metrics_json
        from frictionlab.io.scenarios import load_scenario
        from frictionlab.plotting.simulation import plot_result
        from frictionlab.sim.convergence import check_convergence as run_check
        from frictionlab.sim.engine import SimulationError
        from frictionlab.sim.engine import simulate as run
        from frictionlab.sim.paper import get_scenario

        if (scenario is None) == (scenario_file is None):
            raise _fail("give exactly one of SCENARIO_FILE or --scenario NAME")
        try:
            overrides = {
                "dt": dt,
                "t_end": t_end,
                "output_rate": output_rate,
                "integrator": integrator.lower() if integrator is not None else None,
                "rtol": rtol,
                "atol": atol,
            }
            overrides = {k: v for k, v in overrides.items() if v is not None}
            if scenario is not None:
                chosen = get_scenario(scenario).with_settings(**overrides)
            else:
                if scenario_file.is_dir():
                    found = sorted(p.name for p in scenario_file.glob("*.toml"))
                    hint = f"; its TOML files: {', '.join(found[:8])}" if found else ""
                    raise _fail(f"scenario file {scenario_file} is a folder, not a TOML file{hint}")
                if not scenario_file.is_file():
                    raise _fail(f"scenario file {scenario_file} does not exist")
                # The overrides replace the file's settings before it is validated, so a
                # file dt that --dt replaces is not checked.
                chosen = load_scenario(scenario_file, settings=overrides)
            if set_values:
                from frictionlab.cli.compare import _parse_sets

                try:
                    chosen = chosen.with_values(_parse_sets(set_values))
                except ParameterError as exc:
                    raise ParameterError(str(exc).replace("with_values:", "--set:", 1)) from None
        except (KeyError, ParameterError) as exc:
            raise _fail(_message(exc)) from None
        _refuse_unused_step_options(chosen.settings.integrator, dt=dt, rtol=rtol, atol=atol)
        chosen_format = _check_format(trace_format)
        _check_out(out)
        from frictionlab.cli._progress import announce_long_run

        # --check-convergence adds a run at dt/2: twice the steps. (dopri5's cost follows
        # the loop, not dt: nothing to estimate beforehand; the bar shows its progress.)
        runs = 3 if check_convergence else 1
        if chosen.settings.integrator == "rk4":
            announce_long_run(chosen.settings.n_steps, chosen.settings.dt, runs=runs)
        try:
            from frictionlab.cli._progress import RunProgress

            # With --check-convergence the bar spans both runs: 3 t_end at dt's speed.
            span = chosen.settings.t_end * (3 if check_convergence else 1)
            dt = chosen.settings.dt if chosen.settings.integrator == "rk4" else None
            with RunProgress(chosen.name, span, dt) as bar:
                if check_convergence:
                    report = run_check(chosen, progress=bar)
                    result = report.coarse
                else:
                    result = run(chosen, progress=bar)
        except (SimulationError, ValueError) as exc:
            # ParameterError is a ValueError: e.g. dt/2 off the step grid (exit 2); a
            # SimulationError is a failed run (exit 1).
            raise _fail(str(exc), exit_code(exc)) from None
        metrics = result.metrics.as_dict()
        n_values = result.t.size * len(result.series)
        fmt, why = _trace_format(chosen_format, n_values)
        trace = f"trace{FORMATS[fmt]}"
        with _staged_out(out) as staging:
            write_metrics_json(metrics, staging / "metrics.json")
            save_result(result, staging / trace, format=fmt)
            plot_result(result, path=staging / "figure.png")
            if check_convergence:
                write_text_atomic(staging / "convergence.txt", report.summary() + "\n")
        settings = chosen.settings
        written = [out / "metrics.json", out / trace, out / "figure.png"]
        if check_convergence:
            written.append(out / "convergence.txt")
        if as_json:
            from frictionlab.sim.series import METRIC_UNITS

            payload = {
                "scenario": chosen.name,
                "settings": _settings_dict(settings),
                "sampling": _sampling_dict(chosen),
                "metrics": metrics,
                "metric_units": METRIC_UNITS,
                "trace_format": fmt,
                "files": [str(p) for p in written],
            }
            if check_convergence:
                payload["convergence"] = {
                    "relative_change": report.relative_change,
                    "max_position_difference": report.max_position_difference,
                    "tolerance": report.tolerance,
                    "metrics_converged": report.metrics_converged,
                }
            _print_json(payload)
            return
        rate = f"trace at {settings.trace_rate:.6g} Hz"
        if not math.isclose(settings.trace_rate, settings.output_rate, rel_tol=1e-9):
            rate += (
                f" (--output-rate {settings.output_rate:g} Hz rounded to a whole number of "
                "steps per sample)"
            )
        if settings.integrator == "dopri5":
            step = f"dopri5 rtol = {settings.rtol:g}, atol = {settings.atol:g}"
        else:
            step = f"dt = {settings.dt:g} s"
        typer.echo(f"{chosen.name}: {step}, t_end = {settings.t_end:g} s, {rate}")
        for line in _metric_lines(metrics):
            typer.echo(line)
        if check_convergence:
            typer.echo(report.summary())
        if why:
            typer.echo(f"{trace}: {why}")
        typer.echo(f"wrote {', '.join(map(str, written))}")
        sys.stdout.flush()
