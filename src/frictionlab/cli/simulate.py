"""CLI commands ``scenarios`` and ``simulate``."""

from __future__ import annotations

import contextlib
import json
import math
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated

import typer

__all__ = ["register"]


from frictionlab.cli._errors import exit_code
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import message as _message


def _check_out(out: Path) -> None:
    """Refuse an ``--out`` that may not be replaced, before any simulating."""
    from frictionlab.io.atomic import check_output_folder

    try:
        check_output_folder(out)
    except (OSError, ValueError) as exc:
        raise _fail(f"--out: {exc}") from None


@contextlib.contextmanager
def _staged_out(out: Path) -> Iterator[Path]:
    """``atomic_directory(out)``; a failed write is ``error: --out: ...``, exit 2."""
    from frictionlab.io.atomic import atomic_directory

    try:
        with atomic_directory(out) as staging:
            yield staging
    except OSError as exc:
        raise _fail(f"--out: writing {out} failed, nothing was changed: {exc}") from None


def register(app: typer.Typer) -> None:
    """Add ``scenarios`` and ``simulate`` to ``app``."""

    @app.command()
    def scenarios() -> None:
        """List the built-in scenarios."""
        from frictionlab.sim.paper import SCENARIOS

        for name in SCENARIOS:
            typer.echo(f"{name:40s} {SCENARIOS.get(name).description}")

    @app.command()
    def compare(
        case: Annotated[
            str, typer.Argument(help="Paper case: coulomb-62.8, lugre-62.8 or lugre-220.")
        ] = "lugre-62.8",
        modes: Annotated[
            str, typer.Option(help="Comma-separated compensation modes.")
        ] = "none,fixed,adaptive",
        out: Annotated[Path, typer.Option(help="Output folder.")] = Path("frictionlab-compare"),
        dt: Annotated[float | None, typer.Option(help="RK4 step, s (default 1e-6).")] = None,
        t_end: Annotated[
            float | None, typer.Option("--t-end", help="Simulated time, s (default 20).")
        ] = None,
        jobs: Annotated[
            int | None, typer.Option(min=1, help="Worker processes (default: one per core).")
        ] = None,
    ) -> None:
        """Simulate one paper case in several compensation modes; write figure and metrics."""
        from frictionlab._params import ParameterError
        from frictionlab.io.atomic import write_text_atomic
        from frictionlab.plotting import plot_comparison, save_figure
        from frictionlab.sim.batch import BatchError, run_batch
        from frictionlab.sim.paper import paper_scenario

        try:
            chosen = [
                paper_scenario(case, mode.strip()).with_settings(dt=dt, t_end=t_end)
                for mode in modes.split(",")
            ]
        except (KeyError, ParameterError) as exc:
            raise _fail(_message(exc)) from None
        _check_out(out)
        try:
            results = run_batch(chosen, jobs=jobs)
        except BatchError as exc:
            raise _fail(str(exc), exit_code(exc)) from None
        for scenario, result in zip(chosen, results, strict=True):
            m = result.metrics
            typer.echo(
                f"{scenario.name:36s} ITAE {m.itae:.4e} rad·s²  IAE {m.iae:.4e} rad·s  "
                f"max|e| {m.max_abs_error:.3e} rad"
            )
        metrics = {s.name: r.metrics.as_dict() for s, r in zip(chosen, results, strict=True)}
        settings = chosen[0].settings
        fig = plot_comparison(
            results,
            [s.compensator.kind for s in chosen],
            title=f"paper case {case}: dt = {settings.dt:g} s",
        )
        with _staged_out(out) as staging:
            text = json.dumps(metrics, indent=2, allow_nan=False) + "\n"
            write_text_atomic(staging / "metrics.json", text)
            save_figure(fig, staging / "figure.png")
            save_figure(fig, staging / "figure.svg")
        typer.echo(f"wrote {out / 'metrics.json'}, {out / 'figure.png'}, {out / 'figure.svg'}")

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
        check_convergence: Annotated[
            bool,
            typer.Option(
                "--check-convergence", help="Rerun at dt/2 and report each metric's change."
            ),
        ] = False,
    ) -> None:
        """Simulate one scenario; write metrics.json, trace.csv and figure.png into OUT.

        OUT is replaced whole (a new folder, or one an earlier frictionlab run wrote);
        a folder of other files is refused. Exit status 0, 1 when the simulation fails,
        2 on bad input.
        """
        from frictionlab._params import ParameterError
        from frictionlab.io.atomic import write_text_atomic
        from frictionlab.io.results import save_result, write_metrics_json
        from frictionlab.sim.convergence import check_convergence as run_check
        from frictionlab.sim.engine import SimulationError
        from frictionlab.sim.engine import simulate as run
        from frictionlab.sim.paper import get_scenario
        from frictionlab.sim.scenario import load_scenario

        if (scenario is None) == (scenario_file is None):
            raise _fail("give exactly one of SCENARIO_FILE or --scenario NAME")
        try:
            if scenario is not None:
                chosen = get_scenario(scenario)
            else:
                if not scenario_file.is_file():
                    raise _fail(f"scenario file {scenario_file} does not exist")
                chosen = load_scenario(scenario_file)
            chosen = chosen.with_settings(dt=dt, t_end=t_end, output_rate=output_rate)
        except (KeyError, ParameterError) as exc:
            raise _fail(_message(exc)) from None
        _check_out(out)
        try:
            if check_convergence:
                report = run_check(chosen)
                result = report.coarse
            else:
                result = run(chosen)
        except (SimulationError, ValueError) as exc:
            # ParameterError is a ValueError: e.g. dt/2 off the step grid.
            raise _fail(str(exc), exit_code(exc)) from None
        metrics = result.metrics.as_dict()
        with _staged_out(out) as staging:
            write_metrics_json(metrics, staging / "metrics.json")
            save_result(result, staging / "trace.csv")
            result.plot(path=staging / "figure.png")
            if check_convergence:
                write_text_atomic(staging / "convergence.txt", report.summary() + "\n")
        settings = chosen.settings
        rate = f"trace at {settings.trace_rate:.6g} Hz"
        if not math.isclose(settings.trace_rate, settings.output_rate, rel_tol=1e-9):
            rate += (
                f" (--output-rate {settings.output_rate:g} Hz rounded to a whole number of "
                "steps per sample)"
            )
        typer.echo(f"{chosen.name}: dt = {settings.dt:g} s, t_end = {settings.t_end:g} s, {rate}")
        for key, value in metrics.items():
            typer.echo(f"  {key:28s} {'n/a' if value is None else f'{value:.8g}'}")
        written = [out / "metrics.json", out / "trace.csv", out / "figure.png"]
        if check_convergence:
            typer.echo(report.summary())
            written.append(out / "convergence.txt")
        typer.echo(f"wrote {', '.join(map(str, written))}")
        sys.stdout.flush()
