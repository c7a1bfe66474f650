"""The end-to-end loop of issue 17: experiment -> a simulated axis with known parameters
(seeded noise, encoder quantisation) -> estimate-map and estimate --fit-model -> the
parameters back, each within a tolerance justified beside it. All through the CLI.

The axis is a heavy LuGre one (J = 0.05 kg·m²): its ITAE loop at wn = 62.8 rad/s has
Kd = 1.75 J wn = 5.5 N·m·s/rad of damping, more than the steepest negative slope of its
Stribeck dip, (Fs - Fc) sqrt(2/e) / ws = 1.7 N·m·s/rad, so every plateau, in the dip
too, is stable (on the paper's light axis the loop stick-slips below 0.2 rad/s and the
plateaus there are set aside). Two experiments, as on a real axis: constant-velocity
plateaus for the steady-state map (LuGre's is the Stribeck map: Fc, Fs, ws, Fv), and
open-loop torque ramps through breakaway for the dynamic parameters (sigma0, sigma1
with the rest). The sensors: 0.1 µrad of position noise, then an encoder of 0.1 µrad a
count; 2 mrad/s of velocity noise; 1-2 mN·m of torque noise; seeded. About 30 s of
wall time on the shared 2-core machine, most of it the output-error fit.
"""

import json

import pytest
from typer.testing import CliRunner

from frictionlab.cli import app

runner = CliRunner()

# N·m, N·m, rad/s, N·m·s/rad, N·m/rad, N·m·s/rad: breakaway deflection Fc / sigma0 =
# 50 µrad, bristle mode sqrt(sigma0 / J) = 447 rad/s with damping ratio 0.045.
TRUTH = {"Fc": 0.5, "Fs": 0.7, "ws": 0.1, "Fv": 0.2, "sigma0": 1e4, "sigma1": 2.0}
J = 0.05  # kg·m²
COUNT = 1e-7  # rad: an interpolated optical encoder of 2^26 counts a turn (9.4e-8 rad)
AXIS = ["--J", str(J), "--Fc", "0.5", "--model", "lugre",
        *[f"--set=friction.{k}={v}" for k, v in TRUTH.items() if k != "Fc"],
        "--position-noise", "1e-7", "--resolution", repr(COUNT)]  # fmt: skip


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
    """LuGre settles on the Stribeck map, so stribeck is selected. Tolerances: Fc, Fs, Fv
    within 1 %, ws within 5 %. A plateau's torque level averages some 500 samples of
    2 mN·m noise (0.1 mN·m, 0.02 % of Fc) and the fit's own std is 0.04 % (Fc) to 0.2 %
    (ws): the tolerances leave room for what the noise does not show, a transient not
    quite settled after the plateau's cut and the bristles' lag behind the plateau's
    speed (+0.05 %, +0.006 %, -0.15 %, -0.2 % off measured when written)."""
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
    from frictionlab.io.scenarios import load_scenario

    table = (folders / "map" / "friction.toml").read_text(encoding="utf-8")
    scenario = folders / "axis.toml"
    scenario.write_text(f"[plant]\nJ = {J}\n{table}\n[controller]\nkind = \"itae\"\n"
                        "wn = 62.8\n", encoding="utf-8")  # fmt: skip
    loaded = load_scenario(scenario)
    assert loaded.friction.model == "stribeck"
    assert loaded.friction.Fs == pytest.approx(TRUTH["Fs"], rel=0.01)
    assert loaded.plant.J == J


@pytest.fixture(scope="module")
def output_error(folders):
    """Torque ramps to 2 Fc and back, each way, open loop: 2.5 s at 2 kHz (at 1 kHz the
    71 Hz bristle mode is too near the differentiator's 100 Hz cut-off, and sigma0 came
    out 2.5 times too stiff); the output-error fit of LuGre with the inertia known
    (138 simulations when written)."""
    _run(["experiment", "breakaway", *AXIS, "--drive", "torque", "--torque-peak", "2",
          "--ramp-time", "0.5", "--repeats", "1", "--sample-rate", "2000",
          "--input-noise", "1e-3", "--seed", "2", "--out", str(folders / "br")])  # fmt: skip
    result = _run(["estimate", str(folders / "br" / "data.csv"), "--columns",
                   "time=t,position=position,input=input", "--inertia", str(J),
                   "--fit-model", "lugre", "--observers", "none", "--out",
                   str(folders / "oe"), "--json"])  # fmt: skip
    return json.loads(result.stdout)["output_error"]["lugre"]


# Tolerances of the output-error fit, against what was measured when written: Fc, Fs,
# ws, Fv within 0.07 %, sigma0 -0.17 %, sigma1 +2 %. The fit's velocity error is 0.015 %
# of the velocity (the noise floor), so the margin is for what the noise does not show:
# the optimiser's stopping rule (ftol 1e-6), and the simulated axis made at dt = 1e-5 s
# where the fit simulates at its own step (about 1.1e-5 s). The bristle damping sigma1 is
# seen only in the ringing after each breakaway: 25 %.
OE_TOLERANCES = {"Fc": 0.02, "Fs": 0.02, "Fv": 0.02, "ws": 0.10, "sigma0": 0.10,
                 "sigma1": 0.25}  # fmt: skip


@pytest.mark.parametrize("name", list(OE_TOLERANCES))
def test_output_error_on_the_torque_ramps_finds_the_lugre_parameters(output_error, name):
    entry = output_error[name]
    assert entry["value"] == pytest.approx(TRUTH[name], rel=OE_TOLERANCES[name])
    assert entry["std"] > 0
