"""Where the output-error fit starts (issue 17, item 3: "from the static map and the
least-squares estimates"): ``fit_output_error(start=...)`` and ``estimate --oe-start
map.json``. On a static Stribeck axis the default start (least squares, a Stribeck
velocity of 2 % of the largest speed) ends in a local minimum; the map's start does not.
"""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab._params import ParameterError
from frictionlab.cli import app
from frictionlab.control import OpenLoop
from frictionlab.estimation import fit_output_error
from frictionlab.estimation.oe_parameters import parameter_space, start_at
from frictionlab.estimation.oe_start import MapStart, read_map_start, resolve_start
from frictionlab.estimation.plateaus import Plateau
from frictionlab.estimation.static_map import fit_static_map
from frictionlab.friction.models import FRICTION_MODELS
from frictionlab.io.logs import read_log
from frictionlab.io.maps import write_map_files
from frictionlab.sim import Sampled, Scenario, SimulationSettings
from frictionlab.sim.engine import simulate
from frictionlab.sim.paper import PAPER_PLANT

runner = CliRunner()

# The heavy axis of test_identification_e2e.py, static: N·m, N·m, rad/s, N·m·s/rad.
TRUTH = {"Fc": 0.5, "Fs": 0.7, "ws": 0.1, "Fv": 0.2}
J = 0.05  # kg·m²
FS = 1000.0  # Hz
COLUMNS = "time=t,position=theta,input=u"


@pytest.fixture(scope="module")
def stribeck_log(tmp_path_factory):
    """The static Stribeck axis driven open loop: 1 N·m at 1 Hz plus 0.1 N·m at 4.3 Hz,
    2 s (speeds up to 1.26 rad/s, sticking near each reversal), simulated at 1e-5 s,
    recorded at 1 kHz with 0.1 µrad of seeded position noise."""
    t_end = 2.0
    t = np.arange(round(t_end * FS) + 1) / FS
    u = np.sin(2 * np.pi * t) + 0.1 * np.sin(2 * np.pi * 4.3 * t)
    scenario = Scenario(
        plant=PAPER_PLANT.model_copy(update={"J": J}),
        friction=FRICTION_MODELS.get("stribeck")(**TRUTH), controller=OpenLoop(),
        reference=Sampled.from_arrays(t, u),
        settings=SimulationSettings(t_end=t_end, dt=1e-5, output_rate=FS),
    )  # fmt: skip
    theta = simulate(scenario)["theta"] + 1e-7 * np.random.default_rng(17).standard_normal(t.size)
    path = tmp_path_factory.mktemp("oe-start") / "stribeck.csv"
    np.savetxt(path, np.column_stack([t, theta, u]), delimiter=",", header="t,theta,u",
               comments="")  # fmt: skip
    return path


@pytest.fixture(scope="module")
def static_map(stribeck_log):
    """The map estimate-map would fit: seven speeds a direction, 0.02-2 rad/s, each
    plateau's torque the Stribeck map plus 0.1 mN·m of seeded noise (what 500 samples
    of 2 mN·m average to). Fitted for stribeck and lugre (its steady-state twin)."""
    rng = np.random.default_rng(3)
    speeds = np.array([0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0])
    points = []
    for v in np.concatenate([speeds, -speeds]):
        dip = (TRUTH["Fs"] - TRUTH["Fc"]) * math.exp(-((v / TRUTH["ws"]) ** 2))
        F = np.sign(v) * (TRUTH["Fc"] + dip)
        F += TRUTH["Fv"] * v + 1e-4 * rng.standard_normal()
        points.append(Plateau(file=stribeck_log, t_start=0.0, t_end=1.0, velocity=float(v),
                              velocity_std=1e-3, force=float(F), force_std=2e-3, n=500,
                              n_cut=100, outliers=(), n_outliers=0))  # fmt: skip
    return fit_static_map(points, models=["stribeck", "lugre"])


def _errors(fit):
    return {k: fit.parameters[k].value / TRUTH[k] - 1 for k in TRUTH}


# Measured when written (relative errors): default start Fc +13.9 %, Fs -2.9 %, ws -56.8 %,
# Fv -35.9 % (the colleague's report: Fc 7-12 % high, ws 60-75 % low); from the map Fc
# +0.04 %, Fs +0.06 %, ws -0.7 %, Fv -0.08 %, a velocity error of 0.016 % (the noise floor).
# The map itself is within 0.03 % (Fc) and 0.15 % (ws). Tolerances as the end-to-end
# test's map (Fc 1 %, ws 5 %); the default start is asserted beyond 5 % and 30 %, the
# issue's own output-error tolerances (Fc 5 %, ws 30 %), which it misses.
def test_the_map_start_finds_fc_and_ws_where_the_default_does_not(stribeck_log, static_map):
    log = read_log(stribeck_log, COLUMNS)
    default = _errors(fit_output_error(log, "stribeck", inertia=J, jobs=2))
    assert abs(default["Fc"]) > 0.05 and abs(default["ws"]) > 0.30, default
    fit = fit_output_error(log, "stribeck", inertia=J, jobs=2, start=static_map)
    mapped = _errors(fit)
    assert abs(mapped["Fc"]) < 0.01 and abs(mapped["ws"]) < 0.05, mapped
    assert fit.settings["start_from"].startswith("the 'stribeck' map")
    assert fit.settings["start"]["ws"] == pytest.approx(static_map.models["stribeck"]
                                                        .parameters["ws"].value)  # fmt: skip


def test_lugre_on_the_static_axis_starts_from_the_stribeck_map(stribeck_log, static_map):
    """LuGre's steady sliding is the Stribeck map, so its Fc, Fs, ws, Fv start there.
    Measured when written: Fc +0.02 %, Fs +0.07 %, ws +3.7 %, Fv -0.05 % (145
    simulations). A static axis has no bristles: sigma0 ends at 1.09e5 N·m/rad, near its
    upper bound (twice its start), and ws, which trades against the bristles' lag, gets
    10 %. From the default start this fit
    stops with a SimulationError (the RK4 step is chosen for the least-squares Fc, 14 %
    above the true one, and the fitted Fc is lower): not asserted, a separate matter."""
    log = read_log(stribeck_log, COLUMNS)
    fit = fit_output_error(log, "lugre", inertia=J, jobs=2, start=static_map)
    errors = _errors(fit)
    assert abs(errors["Fc"]) < 0.01 and abs(errors["ws"]) < 0.10, errors
    assert "its steady sliding, the 'stribeck' fit" in fit.settings["start_from"]


def test_estimate_oe_start_reads_map_json(stribeck_log, static_map, tmp_path):
    write_map_files(static_map, tmp_path / "map")
    out = tmp_path / "est"
    result = runner.invoke(app, [
        "estimate", str(stribeck_log), "--columns", COLUMNS, "--inertia", str(J),
        "--fit-model", "stribeck", "--observers", "none", "--jobs", "2",
        "--oe-start", str(tmp_path / "map" / "map.json"), "--out", str(out),
    ])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "start of stribeck: the 'stribeck' map of " in result.output
    data = json.loads((out / "estimates.json").read_text(encoding="utf-8"))
    fit = data["output_error"]["stribeck"]
    # the same fit as the API's above: Fc +0.04 %, ws -0.7 % when written
    assert fit["Fc"]["value"] == pytest.approx(TRUTH["Fc"], rel=0.01)
    assert fit["ws"]["value"] == pytest.approx(TRUTH["ws"], rel=0.05)
    assert "offset from least squares" in fit["settings"]["start_from"]


def test_lugre_starts_from_its_steady_state_twin(static_map, tmp_path):
    """map.json names the twin: lugre's entry is stribeck's fit; without it, stribeck's."""
    write_map_files(static_map, tmp_path)
    start = read_map_start(tmp_path / "map.json")
    fitted = ("Fc", "Fs", "ws", "Fv", "sigma0", "sigma1")
    values, line = resolve_start(start, "lugre", fitted)
    stribeck = static_map.models["stribeck"].parameters
    assert values == pytest.approx({k: stribeck[k].value for k in TRUTH})
    assert "sigma0, sigma1 from least squares" in line
    only_stribeck = MapStart({"stribeck": start.models["stribeck"]}, "m.json")
    values, line = resolve_start(only_stribeck, "lugre", fitted)
    assert set(values) == set(TRUTH) and line.startswith("the 'stribeck' map of m.json")
    values, line = resolve_start(only_stribeck, "dahl", ("Fc", "sigma0", "Fv"))
    assert values == {} and "no 'dahl' map" in line


def _space():
    return parameter_space("stribeck", inertia=J, coulomb=0.55, viscous=0.15, offset=0.0,
                           max_speed=1.2, fit_inertia=False)  # fmt: skip


def test_a_start_is_clipped_into_the_bounds():
    space = _space()
    moved = start_at(space, {"ws": 1e3, "Fc": 0.5})
    assert moved.bounds[0] == pytest.approx(space.bounds[0])
    assert moved.bounds[1] == pytest.approx(space.bounds[1])
    start = moved.values(moved.x0)
    assert start["Fc"] == pytest.approx(0.5)
    # ws's upper bound: 20 times the default start, 2 % of the largest speed
    assert start["ws"] == pytest.approx(20 * 0.02 * 1.2)
    assert start["Fv"] == pytest.approx(space.values(space.x0)["Fv"])


@pytest.mark.parametrize(("start", "words"), [
    ({"sigma0": 1e4}, "'sigma0' is not fitted by 'stribeck'"),
    ({"Fc": float("nan")}, "Fc must be a finite number > 0"),
    ({"ws": -0.1}, "ws must be a finite number > 0"),
    ({"offset": float("inf")}, "offset must be a finite number"),
    ({"Fv": "0.2"}, "Fv must be a finite number"),
])  # fmt: skip
def test_bad_start_values_are_refused(start, words):
    with pytest.raises(ParameterError, match=words):
        start_at(_space(), start)


def test_fit_output_error_refuses_a_bad_start_before_simulating(stribeck_log):
    log = read_log(stribeck_log, COLUMNS)
    with pytest.raises(ParameterError, match="'z_ba' is not fitted by 'stribeck'"):
        fit_output_error(log, "stribeck", inertia=J, start={"z_ba": 1e-5})
    with pytest.raises(ParameterError, match="start must be a mapping"):
        fit_output_error(log, "stribeck", inertia=J, start=[0.5])


def test_estimate_oe_start_refuses_a_bad_file(stribeck_log, tmp_path):
    bad = tmp_path / "map.json"
    bad.write_text('{"points": []}', encoding="utf-8")
    args = ["estimate", str(stribeck_log), "--columns", COLUMNS, "--observers", "none",
            "--out", str(tmp_path / "o")]  # fmt: skip
    result = runner.invoke(app, [*args, "--fit-model", "stribeck", "--oe-start", str(bad)])
    assert result.exit_code != 0
    assert "has no \"models\"" in result.output
    result = runner.invoke(app, [*args, "--oe-start", str(bad)])
    assert result.exit_code != 0 and "--oe-start needs --fit-model" in result.output
