"""CLI command ``compare``: one base scenario, several compensators, one table, one figure."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import exit_code
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import message as _message
from frictionlab.cli._errors import staged_out as _staged_out
from frictionlab.cli._options import Atol, Rtol

__all__ = ["register"]


def _parse_sets(items: list[str]) -> dict[str, Any]:
    """``["adaptive.K=50", "fixed.friction.Fc=0.3"]`` -> ``{"adaptive.K": 50.0, ...}``.

    A value is read as a TOML value (``50``, ``1e-3``, ``true``, ``"text"``,
    ``{model = "coulomb", Fc = 0.3}``); a bare word that is not one is taken as text.
    """
    import tomllib

    values: dict[str, Any] = {}
    for item in items:
        path, eq, text = item.partition("=")
        path = path.strip()
        if not eq or not path or not text.strip():
            raise _fail(f"--set: {item!r} is not PATH=VALUE (e.g. --set adaptive.K=50)")
        if path in values:
            raise _fail(f"--set: {path} given twice; give it once")
        try:
            value = tomllib.loads(f"v = {text.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = text.strip()
        values[path] = value
    return values


def _base_scenario(base: str, overrides: dict[str, float]):
    """The scenario ``base`` names: a TOML file, a built-in scenario or a paper case."""
    from frictionlab.io.scenarios import load_scenario
    from frictionlab.sim.paper import PAPER_CASES, SCENARIOS, get_scenario, paper_scenario

    path = Path(base)
    if path.is_file():
        return load_scenario(path, settings=overrides)
    if path.is_dir():
        raise _fail(f"base scenario {base} is a folder, not a TOML file")
    if base in SCENARIOS:
        return get_scenario(base).with_settings(**overrides)
    if base in PAPER_CASES:
        return paper_scenario(base, "none").with_settings(**overrides)
    if base.endswith(".toml"):
        raise _fail(f"scenario file {base} does not exist")
    raise _fail(
        f"unknown base scenario {base!r}: give a TOML file, a built-in scenario "
        f"(frictionlab scenarios) or a paper case ({', '.join(PAPER_CASES)})"
    )


def register(app: typer.Typer) -> None:
    """Add ``compare`` to ``app``."""

    @app.command()
    def compare(
        base: Annotated[
            str,
            typer.Argument(
                help="Base scenario: a TOML file, a built-in scenario name, or a paper case "
                "(coulomb-62.8, lugre-62.8, lugre-220)."
            ),
        ] = "lugre-62.8",
        compensators: Annotated[
            str,
            typer.Option(help="Comma-separated compensator kinds (frictionlab models lists them)."),
        ] = "none,fixed,adaptive",
        set_values: Annotated[
            list[str] | None,
            typer.Option(
                "--set",
                metavar="PATH=VALUE",
                help="A parameter, repeatable: KIND.NAME for a compared compensator "
                "(adaptive.K=50, fixed.friction.Fc=0.3) or a path into the base (plant.J=4e-4).",
            ),
        ] = None,
        out: Annotated[Path, typer.Option(help="Output folder.")] = Path("frictionlab-compare"),
        dt: Annotated[float | None, typer.Option(help="RK4 step, s (default: the base's).")] = None,
        t_end: Annotated[
            float | None, typer.Option("--t-end", help="Simulated time, s (default: the base's).")
        ] = None,
        integrator: Annotated[
            str | None,
            typer.Option(
                metavar="rk4|dopri5",
                help="rk4: fixed step dt (the paper's); dopri5: adaptive Dormand-Prince 5(4) "
                "with every switch located (default: the base's, else rk4).",
            ),
        ] = None,
        rtol: Rtol = None,
        atol: Atol = None,
        jobs: Annotated[
            int | None, typer.Option(min=1, help="Worker processes (default: one per core).")
        ] = None,
        as_json: Annotated[
            bool, typer.Option("--json", help="Print one JSON object (metrics with units).")
        ] = False,
    ) -> None:
        """Simulate one base scenario with each compensator; write one table and one figure.

        Each compensator keeps the base scenario's parameters when the base uses that
        kind, else defaults from the paper's design or the plant (adaptive K = 72,
        L = 1296; Friedland-Park k = 36, mu = 1; fixed: the paper's 5 % misidentified
        map on its plants, else the plant's own static map; adaptive-smooth: K, L and
        epsilon = 0.01 rad/s; multi-parameter: the plant's terms, Gamma = L / max phi²;
        lugre-observer: the plant's LuGre parameters, k = 1e-3; dob: bandwidth
        min(5000, 0.1/dt) rad/s; docs/command-line.md), else its class's defaults;
        --set changes any of them, nested tables by their path
        (lugre-observer.friction.sigma0=4e4). OUT gets
        metrics.csv and metrics.md (one row per compensator), metrics.json and
        figure.png/.svg (position, error and control torque of every run overlaid).
        """
        from frictionlab._params import ParameterError
        from frictionlab.io.atomic import write_text_atomic
        from frictionlab.plotting import plot_comparison, save_formats
        from frictionlab.sim.batch import BatchError, run_batch
        from frictionlab.sim.comparison import (
            comparison_name,
            comparison_scenarios,
            metrics_table,
        )
        from frictionlab.sim.series import METRIC_UNITS

        kinds = [k.strip() for k in compensators.split(",")]
        values = _parse_sets(set_values or [])
        given = {
            "dt": dt,
            "t_end": t_end,
            "integrator": integrator.lower() if integrator is not None else None,
            "rtol": rtol,
            "atol": atol,
        }
        overrides = {k: v for k, v in given.items() if v is not None}
        try:
            chosen = comparison_scenarios(_base_scenario(base, overrides), kinds, values)
        except (KeyError, ParameterError) as exc:
            raise _fail(_message(exc)) from None
        from frictionlab.cli.simulate import _refuse_unused_step_options

        _refuse_unused_step_options(chosen[0].settings.integrator, dt=dt, rtol=rtol, atol=atol)
        _check_out(out)
        settings = chosen[0].settings
        import math
        import os

        from frictionlab.cli._progress import announce_long_run

        workers = min(jobs or os.cpu_count() or 1, len(chosen))
        longest = max(s.settings.n_steps for s in chosen)
        if settings.integrator == "rk4":  # dopri5's cost follows the loop, not dt
            announce_long_run(longest, settings.dt, runs=math.ceil(len(chosen) / workers))
        try:
            results = run_batch(chosen, jobs=jobs)
        except (BatchError, ValueError) as exc:
            raise _fail(str(exc), exit_code(exc)) from None
        metrics = {s.name: r.metrics.as_dict() for s, r in zip(chosen, results, strict=True)}
        stem = comparison_name(chosen[0])
        csv_text, md_text = metrics_table(kinds, list(metrics.values()), METRIC_UNITS)
        step = (
            f"dopri5 rtol = {settings.rtol:g}, atol = {settings.atol:g}"
            if settings.integrator == "dopri5"
            else f"dt = {settings.dt:g} s"
        )
        fig = plot_comparison(results, title=f"{stem}: {step}", show_control=True)
        with _staged_out(out) as staging:
            text = json.dumps(metrics, indent=2, allow_nan=False) + "\n"
            write_text_atomic(staging / "metrics.json", text)
            write_text_atomic(staging / "metrics.csv", csv_text)
            write_text_atomic(staging / "metrics.md", md_text)
            save_formats(fig, staging / "figure", ("png", "svg"))
        names = ("metrics.csv", "metrics.md", "metrics.json", "figure.png", "figure.svg")
        written = [out / name for name in names]
        if as_json:
            from frictionlab.cli.simulate import _print_json, _settings_dict

            _print_json(
                {
                    "base": stem,
                    "compensators": kinds,
                    "settings": _settings_dict(settings),
                    "runs": metrics,
                    "metric_units": METRIC_UNITS,
                    "files": [str(p) for p in written],
                }
            )
            return
        for scenario, result in zip(chosen, results, strict=True):
            m = result.metrics
            typer.echo(
                f"{scenario.name:36s} ITAE {m.itae:.4e} {METRIC_UNITS['itae']}  "
                f"IAE {m.iae:.4e} {METRIC_UNITS['iae']}  "
                f"max|e| {m.max_abs_error:.3e} {METRIC_UNITS['max_abs_error']}"
            )
        typer.echo(f"wrote {', '.join(map(str, written))}")
