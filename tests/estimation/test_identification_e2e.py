"""The end-to-end loop of issue 17: experiment -> a simulated axis with known parameters
(seeded noise, encoder quantisation) -> estimate-map and the output-error fit ->
the parameters back, each within a tolerance justified beside it.

The axis is a heavy Stribeck + viscous one (J = 0.05 kg·m²): its ITAE loop at
wn = 62.8 rad/s has Kd = 1.75 J wn = 5.5 N·m·s/rad of damping, more than the steepest
negative slope of its Stribeck dip (Fs - Fc) sqrt(2/e) / ws = 0.17... 1.7 N·m·s/rad, so
every plateau, in the dip too, is stable (on the paper's light axis the loop stick-slips
below 0.2 rad/s and the plateaus there are set aside). The sensors: a 16-bit encoder
(2 pi / 65536 rad a count) after 1 µrad of position noise, 2 mrad/s of velocity noise,
2 mN·m of torque noise, seeded.
"""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab.cli import app

runner = CliRunner()

TRUTH = {"Fc": 0.5, "Fs": 0.7, "ws": 0.1, "Fv": 0.2}  # N·m, N·m, rad/s, N·m·s/rad
J = 0.05  # kg·m²
COUNT = 2 * math.pi / 2**16  # rad, a 16-bit encoder
AXIS = ["--J", str(J), "--Fc", "0.5", "--model", "stribeck",
        *[f"--set=friction.{k}={v}" for k, v in TRUTH.items() if k != "Fc"],
        "--position-noise", "1e-6", "--resolution", repr(COUNT)]  # fmt: skip


def _run(args):
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    return result


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    return tmp_path_factory.mktemp("identification")


@pytest.fixture(scope="module")
def static_map(folders):
    """Six speeds a direction, 0.02-5 rad/s, 0.5 s each: 14 s simulated at 1e-5 s."""
    _run(["experiment", "constant-velocity", *AXIS, "--range", "0.02,5", "--levels", "6",
          "--hold", "0.5", "--velocity-noise", "2e-3", "--input-noise", "2e-3", "--seed", "1",
          "--out", str(folders / "cv")])  # fmt: skip
    result = _run(["estimate-map", str(folders / "cv" / "data.csv"), "--columns",
                   "time=t,velocity=velocity,input=input", "--out", str(folders / "map"),
                   "--json"])  # fmt: skip
    return json.loads(result.stdout)


def test_estimate_map_selects_stribeck_and_finds_its_parameters(static_map):
    """Tolerances: Fc, Fs, Fv within 1 %, ws within 5 %. A plateau's torque level
    averages some 400 samples of 2 mN·m noise (0.1 mN·m, 0.02 % of Fc) and the fit's own
    std is 0.04 % (Fc) to 0.3 % (ws): the tolerances leave room for what the noise does
    not show, a transient not quite settled at the plateau's start and the creeping
    points the detector finds as the axis stops (0.002 %, 0.02 %, 0.01 %, 0.14 % off
    measured when written)."""
    assert static_map["selected"] == "stribeck"
    fitted = static_map["models"]["stribeck"]["parameters"]
    for name, rel in (("Fc", 0.01), ("Fs", 0.01), ("Fv", 0.01), ("ws", 0.05)):
        assert fitted[name]["value"] == pytest.approx(TRUTH[name], rel=rel), name
    assert static_map["selection"]["evidence"] == "very strong"
    # every plateau in both directions was found, the dip's slowest among them
    speeds = sorted(abs(p["velocity"]) for p in static_map["points"])
    assert speeds[0] < TRUTH["ws"] < speeds[-1]
    assert sum(p["velocity"] > 0 for p in static_map["points"]) >= 6
    assert sum(p["velocity"] < 0 for p in static_map["points"]) >= 6


def test_the_friction_table_simulates_the_identified_axis(static_map, folders):
    """The selected map's [friction] table is a scenario's friction, as written."""
    from frictionlab.sim.scenario import load_scenario

    table = (folders / "map" / "friction.toml").read_text(encoding="utf-8")
    scenario = folders / "axis.toml"
    scenario.write_text(f"[plant]\nJ = {J}\n{table}\n[controller]\nkind = \"itae\"\n"
                        "wn = 62.8\n", encoding="utf-8")  # fmt: skip
    loaded = load_scenario(scenario)
    assert loaded.friction.model == "stribeck"
    assert loaded.friction.Fs == pytest.approx(TRUTH["Fs"], rel=0.01)


@pytest.fixture(scope="module")
def output_error(folders):
    """Torque ramps to 2 Fc and back, each way, open loop: 4.5 s at 1 kHz."""
    from frictionlab.estimation.output_error import fit_output_error
    from frictionlab.io.logs import read_log

    _run(["experiment", "breakaway", *AXIS, "--drive", "torque", "--torque-peak", "2",
          "--ramp-time", "1", "--repeats", "1", "--input-noise", "2e-3", "--seed", "2",
          "--out", str(folders / "br")])  # fmt: skip
    log = read_log(folders / "br" / "data.csv", "time=t,position=position,input=input")
    # RK4 at 5e-5 s (20 steps a sample), one worker: 6 s of CPU when written.
    return fit_output_error(log, "stribeck", inertia=J, dt=5e-5, jobs=1)


def test_output_error_on_the_torque_ramps_finds_the_stribeck_levels(output_error):
    """Tolerances: Fc, Fs and Fv within 5 %, ws within a factor 2, simulation error
    under 1 % of the velocity. The log is the quantised position (16 bits) of a 4.5 s
    open-loop run, fitted by simulating at 5e-5 s where the axis was made at 1e-5 s:
    RK4's chatter of sgn(w) at rest differs between the two steps, which biases the
    levels by 1-2 % (1.0 %, 2.3 %, 1.8 % measured when written). The ramps cross the
    Stribeck dip in tens of milliseconds at breakaway and stop, so its width ws is the
    least determined parameter (-42 % measured); the plateaus of estimate-map are the
    experiment that finds it (within 0.2 %, above)."""
    fitted = output_error.parameters
    for name in ("Fc", "Fs", "Fv"):
        assert fitted[name].value == pytest.approx(TRUTH[name], rel=0.05), name
    assert TRUTH["ws"] / 2 < fitted["ws"].value < 2 * TRUTH["ws"]
    assert output_error.fit_percent < 1.0
    assert output_error.validation_percent < 1.0
    assert np.isfinite(output_error.simulated).any()
