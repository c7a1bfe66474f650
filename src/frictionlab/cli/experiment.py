"""CLI command ``experiment``: the reference trajectories to identify an axis, and what a
simulated axis logs on them."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import exit_code
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import message as _message
from frictionlab.cli._errors import staged_out as _staged_out

__all__ = ["register"]

# Options that belong to one kind of experiment (option name -> kind).
_KIND_OPTIONS = {
    "--range": "constant-velocity",
    "--levels": "constant-velocity",
    "--hold": "constant-velocity",
    "--acceleration": "constant-velocity",
    "--travel": "constant-velocity",
    "--amplitude": "pre-sliding",
    "--torque-fraction": "pre-sliding",
    "--frequency": "pre-sliding",
    "--cycles": "pre-sliding",
    "--rate": "breakaway",
    "--torque-peak": "breakaway",
    "--ramp-time": "breakaway",
    "--repeats": "breakaway",
}


def _parse_range(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    parts = [p.strip() for p in text.replace(":", ",").split(",")]
    try:
        low, high = (float(p) for p in parts)
    except ValueError:
        raise _fail(f"--range: {text!r} is not V_MIN,V_MAX (two numbers, e.g. 0.01,10)") from None
    return low, high


def _design(kind: str, common: dict[str, Any], specific: dict[str, Any]):
    from frictionlab.estimation.experiments import (
        breakaway_experiment,
        constant_velocity_experiment,
        presliding_experiment,
    )

    for option, value in specific.items():
        if option == "--travel" and kind == "breakaway":
            continue  # it applies to the position ramps too
        if value is not None and _KIND_OPTIONS[option] != kind:
            which = (
                "constant-velocity and breakaway experiments"
                if option == "--travel"
                else (f"{_KIND_OPTIONS[option]} experiment")
            )
            raise _fail(f"{option} applies to the {which}, not {kind}")
    given = {k.lstrip("-").replace("-", "_"): v for k, v in specific.items() if v is not None}
    drive = common.pop("drive")
    if kind == "constant-velocity":
        if drive != "position":
            raise _fail("--drive torque: a constant-velocity experiment needs the position "
                        "loop (--drive position)")  # fmt: skip
        if "range" in given:
            given["velocity_range"] = given.pop("range")
        return constant_velocity_experiment(**common, **given)
    if kind == "pre-sliding":
        return presliding_experiment(**common, **given, drive=drive)
    return breakaway_experiment(**common, **given, drive=drive)


def _print_summary(design, data, files: list[Path]) -> None:
    length = "rad" if design.axis == "rotary" else "m"
    force = "N·m" if design.axis == "rotary" else "N"
    travel = design.travel
    where = "" if travel is None else f"; travel {travel[0]:.4g} to {travel[1]:.4g} {length}"
    typer.echo(
        f"{design.kind} experiment ({design.drive} drive): {len(design.segments)} segment(s), "
        f"{design.duration:.4g} s, {design.t.size} samples at {design.sample_rate:g} Hz{where}"
    )
    unit = f"{length}/s" if design.drive == "position" else force
    for seg in design.segments:
        typer.echo(
            f"  {seg.kind:8s} {seg.velocity:+11.4g} {unit:5s}  from {seg.start:8.3f} s, "
            f"measured {seg.settled:8.3f} to {seg.end:8.3f} s"
        )
    if data is not None:
        summary = data.summary()
        typer.echo(
            f"simulated axis: {data.scenario.friction.model} friction, dt = {summary['dt']:g} s, "
            f"peak |input| {summary['peak_input']:.4g} {force} (Coulomb level "
            f"{summary['coulomb_level']:.4g} {force})"
        )
        from frictionlab.io.experiments import DATA_COLUMNS, POSITION_COLUMNS

        typer.echo(
            f"read data.csv with --columns {DATA_COLUMNS} (estimate-map), or "
            f"{POSITION_COLUMNS} (estimate --fit-model)"
        )
    typer.echo(f"wrote {', '.join(map(str, files))}")


def register(app: typer.Typer) -> None:
    """Add ``experiment`` to ``app``."""

    @app.command()
    def experiment(
        kind: Annotated[
            str,
            typer.Argument(
                metavar="constant-velocity|pre-sliding|breakaway",
                help="The experiment to design.",
            ),
        ],
        J: Annotated[
            float | None,
            typer.Option(
                "--J", help="Inertia kg·m² (mass kg), > 0; required unless --scenario gives it."
            ),
        ] = None,
        Fc: Annotated[
            float | None,
            typer.Option(
                "--Fc",
                help="Rough Coulomb friction N·m (N), > 0; sets the default acceleration "
                "(Fc/J), the pre-sliding torque and the simulated model's Fc. Required "
                "unless --scenario gives it.",
            ),
        ] = None,
        axis: Annotated[str, typer.Option("--axis", help="rotary (rad, N·m) or linear (m, N).")] = (
            "rotary"
        ),
        drive: Annotated[
            str,
            typer.Option(
                "--drive",
                metavar="position|torque",
                help="pre-sliding and breakaway: through the axis's position loop, or the "
                "torque applied open loop (reference.csv then holds t, torque).",
            ),
        ] = "position",
        wn: Annotated[
            float,
            typer.Option(
                "--wn",
                help="Bandwidth of the axis's position loop, rad/s: the default settle time "
                "10/wn and the simulated ITAE PID (72).",
            ),
        ] = 62.8,
        sample_rate: Annotated[
            float, typer.Option("--sample-rate", help="Logging rate, Hz (<= 1e6).")
        ] = 1000.0,
        settle: Annotated[
            float | None,
            typer.Option(
                "--settle",
                help="Settle time before each measured window, s. Default 10/wn, plus for a "
                "plateau 2 sqrt(2 Fc / (J wn^3 |v|)) (the build-up of the Coulomb torque "
                "from rest).",
            ),
        ] = None,
        velocity_range: Annotated[
            str | None,
            typer.Option(
                "--range",
                metavar="V_MIN,V_MAX",
                help="constant-velocity: plateau speeds, rad/s (m/s), 0 < V_MIN < V_MAX, at "
                "most 6 decades. Default 0.01,10 (rotary), 0.001,0.5 (linear).",
            ),
        ] = None,
        levels: Annotated[
            int | None,
            typer.Option(
                "--levels",
                help="constant-velocity: log-spaced speeds per direction, 2-50 (default 8).",
            ),
        ] = None,
        hold: Annotated[
            float | None,
            typer.Option(
                "--hold", help="constant-velocity: measured time per plateau, s (default 1)."
            ),
        ] = None,
        acceleration: Annotated[
            float | None,
            typer.Option(
                "--acceleration",
                help="constant-velocity: rad/s² (m/s²) between plateaus (default Fc/J).",
            ),
        ] = None,
        travel: Annotated[
            float | None,
            typer.Option(
                "--travel",
                help="constant-velocity and breakaway: the axis's usable travel, rad (m); a "
                "design that needs more is refused (default: unlimited).",
            ),
        ] = None,
        amplitude: Annotated[
            float | None,
            typer.Option(
                "--amplitude",
                help="pre-sliding: the reference sine's amplitude, rad (m); default "
                "torque-fraction * Fc * 2 pi f / (J wn^3), which keeps the torque below "
                "breakaway whatever sigma0 is.",
            ),
        ] = None,
        torque_fraction: Annotated[
            float | None,
            typer.Option(
                "--torque-fraction",
                help="pre-sliding: torque amplitude aimed at, fraction of Fc in (0, 1) "
                "(default 0.5).",
            ),
        ] = None,
        frequency: Annotated[
            float | None,
            typer.Option("--frequency", help="pre-sliding: Hz (default 1)."),
        ] = None,
        cycles: Annotated[
            int | None, typer.Option("--cycles", help="pre-sliding: periods (default 5).")
        ] = None,
        rate: Annotated[
            float | None,
            typer.Option(
                "--rate",
                help="breakaway: position ramp speed, rad/s (m/s); default 0.01 (0.001).",
            ),
        ] = None,
        torque_peak: Annotated[
            float | None,
            typer.Option(
                "--torque-peak",
                help="breakaway, --drive torque: peak torque, times Fc, in (1, 10] (default 1.5).",
            ),
        ] = None,
        ramp_time: Annotated[
            float | None,
            typer.Option("--ramp-time", help="breakaway: duration of each ramp, s (default 2)."),
        ] = None,
        repeats: Annotated[
            int | None,
            typer.Option("--repeats", help="breakaway: forward-and-back pairs (default 2)."),
        ] = None,
        model: Annotated[
            str,
            typer.Option(
                "--model",
                help="The simulated axis's friction model (frictionlab models); its Fc is "
                "--Fc, other parameters by --set friction.NAME=VALUE.",
            ),
        ] = "coulomb",
        scenario_file: Annotated[
            Path | None,
            typer.Option(
                "--scenario",
                help="TOML scenario whose plant, friction and controller are the simulated "
                "axis (its reference and settings are replaced).",
            ),
        ] = None,
        set_values: Annotated[
            list[str] | None,
            typer.Option(
                "--set",
                metavar="PATH=VALUE",
                help="A parameter of the simulated axis, repeatable: friction.Fs=0.335, "
                "friction.ws=0.01, plant.J=4e-4.",
            ),
        ] = None,
        position_noise: Annotated[
            float, typer.Option("--position-noise", help="Position noise std, rad (m).")
        ] = 0.0,
        velocity_noise: Annotated[
            float, typer.Option("--velocity-noise", help="Velocity noise std, rad/s (m/s).")
        ] = 0.0,
        input_noise: Annotated[
            float, typer.Option("--input-noise", help="Torque (force) noise std, N·m (N).")
        ] = 0.0,
        resolution: Annotated[
            float,
            typer.Option("--resolution", help="Encoder count, rad (m); 0: no quantisation."),
        ] = 0.0,
        seed: Annotated[int, typer.Option("--seed", help="Seed of the noise.")] = 0,
        dt: Annotated[
            float | None,
            typer.Option(
                "--dt",
                help="RK4 step of the simulation, s (default 1e-5, smaller for a stiff "
                "contact model; it must divide the sample time).",
            ),
        ] = None,
        reference_only: Annotated[
            bool,
            typer.Option("--reference-only", help="Write the reference and design; no simulation."),
        ] = False,
        out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path(
            "frictionlab-experiment"
        ),
        as_json: Annotated[bool, typer.Option("--json", help="Print experiment.json.")] = False,
    ) -> None:
        """Design an identification experiment and simulate an axis running it.

        constant-velocity: log-spaced plateaus in both directions, slowest first (+v, -v
        in turn, each from rest at the acceleration Fc/J, settled, held --hold seconds).
        pre-sliding: a position cosine at rest whose torque stays at --torque-fraction of
        Fc (sigma0). breakaway: slow position ramps forward and back from rest (the
        breakaway torque). --drive torque applies a torque sine (pre-sliding) or torque
        ramps to --torque-peak times Fc and back (breakaway) open loop instead: the log
        for estimate --fit-model. OUT gets reference.csv/.mat (t, position, velocity: what to give
        the drive), data.csv/.mat (t, reference, position, velocity, input: what the
        simulated axis logs, read by estimate and estimate-map with --columns
        time=t,velocity=velocity,input=input), experiment.json (the design, its segments
        and settle times, the simulated axis) and experiment.png/.svg. Exit status 0,
        1 when the simulation fails, 2 on bad input.
        """
        from frictionlab._params import ParameterError
        from frictionlab.cli.compare import _parse_sets
        from frictionlab.errors import SimulationError
        from frictionlab.estimation.experiment_data import (
            MeasurementNoise,
            axis_scenario,
            simulate_experiment,
        )
        from frictionlab.estimation.experiments import EXPERIMENTS

        if kind not in EXPERIMENTS:
            raise _fail(f"unknown experiment {kind!r}; choose one of {', '.join(EXPERIMENTS)}")
        values = _parse_sets(set_values or [])
        try:
            noise = MeasurementNoise(
                position=position_noise, velocity=velocity_noise, input=input_noise,
                resolution=resolution, seed=seed,
            )  # fmt: skip
            base = None
            if scenario_file is not None:
                from frictionlab.io.scenarios import load_scenario

                base = load_scenario(scenario_file)
                J = base.plant.J if J is None else J
                Fc = base.friction.coulomb_level if Fc is None else Fc
            if J is None or Fc is None:
                missing = " and ".join(n for n, v in (("--J", J), ("--Fc", Fc)) if v is None)
                raise _fail(f"{missing}: required (or give --scenario FILE)")
            specific = {
                "--range": _parse_range(velocity_range), "--levels": levels, "--hold": hold,
                "--acceleration": acceleration, "--travel": travel, "--amplitude": amplitude,
                "--torque-fraction": torque_fraction, "--frequency": frequency,
                "--cycles": cycles, "--rate": rate, "--torque-peak": torque_peak,
                "--ramp-time": ramp_time, "--repeats": repeats,
            }  # fmt: skip
            common = {"J": J, "Fc": Fc, "wn": wn, "sample_rate": sample_rate,
                      "settle": settle, "axis": axis, "drive": drive}  # fmt: skip
            design = _design(kind, common, specific)
            axis_model = None
            if not reference_only:
                if base is not None:
                    axis_model = base.with_values(values) if values else base
                else:
                    axis_model = axis_scenario(J, _friction_table(model, Fc), wn=wn,
                                               values=values)  # fmt: skip
        except (KeyError, ParameterError) as exc:
            raise _fail(_message(exc)) from None
        _check_out(out)
        data = None
        if axis_model is not None:
            try:
                data = simulate_experiment(design, axis_model, noise=noise, dt=dt)
            except (ParameterError, SimulationError) as exc:
                raise _fail(_message(exc), exit_code(exc)) from None
        from frictionlab.io.experiments import write_experiment_files
        from frictionlab.plotting import save_formats
        from frictionlab.plotting.experiments import plot_experiment

        fig = plot_experiment(design, data)
        with _staged_out(out) as staging:
            files = write_experiment_files(design, data, staging)
            files += save_formats(fig, staging / "experiment", ("png", "svg"))
        written = [out / p.name for p in files]
        if as_json:
            typer.echo((out / "experiment.json").read_text(encoding="utf-8"), nl=False)
            return
        _print_summary(design, data, written)


def _friction_table(model: str, Fc: float) -> dict[str, Any]:
    """``{"model": model, "Fc": Fc}``, without ``Fc`` for a model that has none."""
    from frictionlab.friction.models import FRICTION_MODELS

    table: dict[str, Any] = {"model": model}
    if "Fc" in FRICTION_MODELS.get(model).model_fields:
        table["Fc"] = Fc
    return table
