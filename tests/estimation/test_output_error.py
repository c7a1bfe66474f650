"""Output-error identification (issue 17, item 3): a catalogue model fitted by simulating
the axis with the log's input through the compiled engine."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab._params import ParameterError
from frictionlab.cli import app
from frictionlab.control import OpenLoop
from frictionlab.estimation import FITTABLE_MODELS, ClosedLoop, fit_output_error
from frictionlab.estimation.oe_parameters import parameter_space, with_start
from frictionlab.estimation.output_error import integration_step, parse_models
from frictionlab.io.logs import read_log
from frictionlab.sim import Sampled, Scenario, SimulationSettings
from frictionlab.sim.engine import simulate
from frictionlab.sim.paper import PAPER_LUGRE, PAPER_PLANT

runner = CliRunner()

FS = 5000.0  # Hz, the issue's sampling rate
NOISE = 1e-7  # rad, the issue's position noise (seeded below)


@pytest.fixture(scope="module")
def lugre_log(tmp_path_factory):
    """The paper's LuGre axis (Table 2: J, Fc, Fs, ws, Fv, sigma0, sigma1) driven open loop.

    The torque, 0.33 N·m at 2.5 Hz plus 0.03 N·m at 11 Hz, breaks the axis away just
    above Fs = 0.335 N·m near each peak (speeds up to 2.8 rad/s) and holds it in
    pre-sliding between: Fc, Fv from the slips, Fs and ws from the breakaways, sigma0
    from the pre-sliding. 1.6 s: the fit's first 75 % (1.2 s) is three whole periods,
    so both directions weigh alike and the offset is determined; the held-out last
    0.4 s is one more. Simulated at dt = 1 us (the paper's step), recorded at 5 kHz.
    """
    t_end = 1.6
    t = np.arange(round(t_end * FS) + 1) / FS
    u = 0.33 * np.sin(2 * np.pi * 2.5 * t) + 0.03 * np.sin(2 * np.pi * 11.0 * t)
    scenario = Scenario(
        plant=PAPER_PLANT, friction=PAPER_LUGRE, controller=OpenLoop(),
        reference=Sampled.from_arrays(t, u),
        settings=SimulationSettings(t_end=t_end, dt=1e-6, output_rate=FS),
    )  # fmt: skip
    result = simulate(scenario)
    theta = result["theta"] + NOISE * np.random.default_rng(17).standard_normal(t.size)
    path = tmp_path_factory.mktemp("oe") / "lugre.csv"
    np.savetxt(path, np.column_stack([t, theta, u]), delimiter=",", header="t,theta,u",
               comments="")  # fmt: skip
    return path


@pytest.fixture(scope="module")
def lugre_fit(lugre_log, tmp_path_factory):
    out = tmp_path_factory.mktemp("oe-out") / "estimate"
    result = runner.invoke(app, [
        "estimate", str(lugre_log), "--columns", "time=t,position=theta,input=u",
        "--inertia", str(PAPER_PLANT.J), "--fit-model", "coulomb,lugre", "--observers", "none",
        "--out", str(out), "--json",
    ])  # fmt: skip
    assert result.exit_code == 0, result.output
    return out, json.loads(result.stdout)


# The issue's tolerances: Fc and Fs 5 %, Fv 10 %, sigma0 25 %, ws 30 %.
TOLERANCES = {"Fc": 0.05, "Fs": 0.05, "Fv": 0.10, "sigma0": 0.25, "ws": 0.30}


@pytest.mark.parametrize("name", list(TOLERANCES))
def test_fit_model_lugre_recovers_table_2(lugre_fit, name):
    _, data = lugre_fit
    entry = data["output_error"]["lugre"][name]
    assert entry["value"] == pytest.approx(getattr(PAPER_LUGRE, name), rel=TOLERANCES[name])
    assert entry["std"] > 0


def test_estimates_json_holds_the_fit_and_the_held_out_error(lugre_fit):
    out, data = lugre_fit
    lugre = data["output_error"]["lugre"]
    units = {"Fc": "N·m", "Fs": "N·m", "ws": "rad/s", "Fv": "N·m·s/rad", "sigma0": "N·m/rad",
             "sigma1": "N·m·s/rad", "offset": "N·m", "inertia": "kg·m²"}  # fmt: skip
    for name, unit in units.items():
        assert set(lugre[name]) == {"value", "std", "unit"} and lugre[name]["unit"] == unit
    assert lugre["inertia"] == {"value": PAPER_PLANT.J, "std": 0.0, "unit": "kg·m²"}
    # The model is the one that made the data, so the simulation errors are the noise's:
    # 1e-7 rad through the 500 Hz differentiator is about 1e-4 rad/s, 0.01 % of the RMS
    # velocity; 1 % leaves room and still fails any wrong parameter set.
    assert lugre["fit"]["percent"] < 1.0 and lugre["validation"]["percent"] < 1.0
    assert lugre["validation"]["fraction"] == 0.25
    fit_end = lugre["settings"]["fit_windows"][-1][1]
    assert fit_end < lugre["settings"]["validation_windows"][0][0]  # held out: disjoint
    assert lugre["simulations"] > 10
    assert data["output_error_ranking"][0]["model"] == "lugre"
    assert (out / "output_error.png").is_file() and (out / "output_error.svg").is_file()
    svg = (out / "output_error.svg").read_text(encoding="utf-8")
    assert 'id="velocity-lugre"' in svg and 'id="velocity-measured"' in svg


def test_a_static_model_fits_the_lugre_axis_worse_and_ranks_below(lugre_fit):
    # Coulomb + viscous has no pre-sliding and no stiction: between the slips it
    # creeps or sticks where the LuGre axis deflects, so its error is far above the
    # noise (measured here: 16.5 % fit, 9.1 % held out), and the ranking (by the
    # held-out error) puts LuGre first although it was named second.
    out, data = lugre_fit
    coulomb = data["output_error"]["coulomb"]
    assert coulomb["fit"]["percent"] > 2.0 and coulomb["validation"]["percent"] > 2.0
    assert set(coulomb) - {"fit", "validation", "simulations", "settings"} == {
        "Fc", "Fv", "offset", "inertia"}  # fmt: skip
    assert [r["model"] for r in data["output_error_ranking"]] == ["lugre", "coulomb"]
    svg = (out / "output_error.svg").read_text(encoding="utf-8")
    assert 'id="velocity-coulomb"' in svg and 'id="error-coulomb"' in svg


@pytest.mark.parametrize(
    "kwargs",
    [{}, {"cutoff": 40.0}, {"method": "savgol"}, {"method": "savgol", "window": 31},
     {"of": "velocity"}],
)  # fmt: skip
def test_the_simulated_signal_goes_through_the_logs_own_differentiator(kwargs):
    # The simulated position is differentiated with the measured one's settings, so the
    # error compares like with like. On the log's own signal that must give back the
    # log's velocity exactly; after the -3 dB point became cutoff_hz, the Butterworth was
    # re-designed at it (90 Hz instead of 100 Hz, -3 dB at 81 Hz instead of 90 Hz).
    from frictionlab.estimation._oe_runs import like
    from frictionlab.estimation.derivatives import differentiate

    t = np.arange(3000) * 1e-3
    signal = np.sin(2 * np.pi * 1.3 * t) + 0.01 * np.sin(2 * np.pi * 70.0 * t)
    d = differentiate(signal, 1e-3, **kwargs)
    assert np.array_equal(like(signal, 1e-3, d), d.velocity)


def test_parse_models():
    assert parse_models("lugre, dahl,lugre") == ("lugre", "dahl")
    assert parse_models("all") == FITTABLE_MODELS
    with pytest.raises(ParameterError, match=r"--fit-model: unknown model\(s\) bristles"):
        parse_models("lugre,bristles")


def test_gms_is_refused_by_name():
    with pytest.raises(ParameterError, match="'gms' is not fitted by output error"):
        parameter_space("gms", inertia=1.0, coulomb=1.0, viscous=0.1, offset=None,
                        max_speed=1.0, fit_inertia=False)  # fmt: skip


def test_the_coordinates_keep_stiction_above_coulomb_and_map_back():
    space = parameter_space("lugre", inertia=1e-3, coulomb=0.3, viscous=0.02, offset=0.01,
                            max_speed=2.0, fit_inertia=True)  # fmt: skip
    lower, upper = space.bounds
    for x in (lower, upper, space.x0):
        values = space.values(x)
        assert values["Fs"] >= values["Fc"]
        space.friction(values)  # a valid model everywhere in the box
    target = {"Fc": 0.25, "Fs": 0.3, "ws": 0.02, "Fv": 0.01, "sigma0": 4e4, "sigma1": 0.2,
              "offset": -0.02, "inertia": 1.2e-3}  # fmt: skip
    moved = with_start(space, target)
    assert moved.values(moved.x0) == pytest.approx(target, rel=1e-12)


def test_the_step_resolves_the_stiffest_bristles_the_bounds_allow():
    space = parameter_space("lugre", inertia=PAPER_PLANT.J, coulomb=0.285, viscous=0.018,
                            offset=None, max_speed=2.8, fit_inertia=False)  # fmt: skip
    dt = integration_step(space, 1 / FS, 2.8, PAPER_PLANT.J)
    sigma0_max = space.values(space.bounds[1])["sigma0"]
    assert dt * sigma0_max * 2.8 / 0.285 <= 2.5  # the engine's own LuGre check
    assert round((1 / FS) / dt) * dt == pytest.approx(1 / FS, rel=1e-12)  # divides Ts


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"windows": 0}, r"--oe-windows must be an integer >= 1"),
        ({"windows": 100}, r"--oe-windows: 100 window\(s\) over"),
        ({"validation_fraction": 0.9}, r"--oe-validation must be in \[0.1, 0.5\]"),
        ({"dt": 1.0}, r"--oe-dt must be in \(0, Ts = 0.0002 s\]"),
    ],
)
def test_bad_settings_are_named(lugre_log, kwargs, message):
    log = read_log(lugre_log, "time=t,position=theta,input=u")
    with pytest.raises(ParameterError, match=message):
        fit_output_error(log, "coulomb", inertia=PAPER_PLANT.J, **kwargs)


def test_the_cli_refuses_an_unknown_model_before_reading_the_log(tmp_path):
    result = runner.invoke(app, ["estimate", str(tmp_path / "missing.csv"), "--columns",
                                 "time=t,position=q,input=u", "--fit-model", "lugre,foo",
                                 "--out", str(tmp_path / "o")])  # fmt: skip
    assert result.exit_code == 2
    assert "--fit-model: unknown model(s) foo" in result.output


@pytest.fixture(scope="module")
def emps(emps_path):
    """The EMPS record (gtau = 35.15065188 N/V, its documentation) and its IDIM-LS."""
    from frictionlab.estimation import estimate_friction

    log = read_log(emps_path, "time=t,position=qm,input=vir,reference=qg",
                   input_gain=35.15065188, axis="linear")  # fmt: skip
    return log, estimate_friction(log, observers=())


# The drive's gains, kp = 160.18 1/s and kv = 243.45 V·s/m, as DATA_EMPS.mat holds them
# (variables kp, kv; vir = kv (kp (qg - qm) - qm') in the EMPS documentation).
EMPS_KP, EMPS_KV = 160.18, 243.45


@pytest.mark.xfail(strict=True, reason=(
    "open loop misses issue 17's 5 % on EMPS (measured Fc +5.5 %, Fv -5.0 % of IDIM-LS): "
    "its velocity error is the force misfit low-passed at Fv/(2 pi M) = 0.34 Hz, so it "
    "fits the constant-velocity plateaus; the closed-loop (DIDIM) test below meets it"
))  # fmt: skip
def test_emps_open_loop_coulomb_viscous_within_5_percent_of_idim_ls(emps):
    # EMPS is logged inside a position loop: its measured force drives the simulated
    # axis open loop (one window: the viscous axis forgets its velocity errors within
    # J/Fv = 0.47 s; the log is at rest for 1 % of its samples only). J is
    # least squares' (as the observers take it); with J fitted too, OE finds J 1.3 %
    # lower and Fc 5.7 % above least squares (measured; docs/measured-data.md).
    log, ls = emps
    J = ls.least_squares.values["inertia"]
    fit = fit_output_error(log, "coulomb", derivatives=ls.derivatives, inertia=J)
    assert fit.fit_percent < 6.0 and fit.validation_percent < 6.0  # measured 4.55, 4.75
    for term, name in (("coulomb", "Fc"), ("viscous", "Fv")):
        # The issue's criterion: 5 % of IDIM-LS. Measured: Fc +5.5 %, Fv -5.0 % (it
        # fails): OE fits the constant-velocity plateaus, as least squares restricted to
        # them does (Fc +6.1 %, Fv -5.6 %); see docs/measured-data.md.
        assert fit.parameters[name].value == pytest.approx(ls.least_squares.values[term],
                                                            rel=0.05)  # fmt: skip


@pytest.mark.parametrize("start", [(1.0, 1.0), (1.1, 0.9), (0.9, 1.1)])
def test_emps_closed_loop_coulomb_viscous_within_5_percent_of_idim_ls(emps, start):
    # Issue 17's criterion, by DIDIM: the axis simulated inside the drive's own cascade
    # loop (EMPS_KP, EMPS_KV) following the log's reference qg, the simulated force
    # fitted to the measured one. J is least squares'. Measured (from least squares and
    # from Fc, Fv 10 % off it either way, the same point): Fc +0.48 %, Fv -0.77 % of
    # IDIM-LS, force error 5.36 % (fit), 5.34 % (held out). From a start 10 % off, the
    # fit must move there itself: the start alone would miss the 5 %.
    import dataclasses

    log, ls = emps
    values = ls.least_squares.values
    moved = {**values, "coulomb": start[0] * values["coulomb"],
             "viscous": start[1] * values["viscous"]}  # fmt: skip
    fit = fit_output_error(
        log, "coulomb", derivatives=ls.derivatives, inertia=values["inertia"],
        least_squares=dataclasses.replace(ls.least_squares, values=moved),
        loop=ClosedLoop(kp=EMPS_KP, kv=EMPS_KV, reference=log.reference),
    )  # fmt: skip
    for term, name in (("coulomb", "Fc"), ("viscous", "Fv")):
        assert fit.parameters[name].value == pytest.approx(values[term], rel=0.05)
    assert fit.fit_percent < 6.0 and fit.validation_percent < 6.0  # measured 5.36, 5.34


@pytest.mark.parametrize(("signal", "windows"), [("position", 1), ("velocity", 4)])
def test_a_log_from_inside_a_position_loop(synthetic_axis_log, signal, windows):
    # tests/conftest.py's axis: Coulomb + viscous under a PID at wn = 60 rad/s, 20 s at
    # 1 kHz, a 16-bit encoder, the recorded input the controller's output plus a
    # 0.05 N·m offset and 0.01 N·m of noise. Its input drives the simulated axis open
    # loop (one window, or four re-started from the measured state; from the position or
    # from a velocity log). J is fitted too. Measured: every parameter within 0.05 % of
    # the truth, velocity error 0.05-0.1 %; 1 % is the tolerance least squares meets on
    # this log (test_least_squares.py), which OE, simulating the true model, must too.
    from pathlib import Path

    from frictionlab.io.logs import AXES, MeasuredLog

    d, truth = synthetic_axis_log, synthetic_axis_log["truth"]
    position, velocity = (d["position"], None) if signal == "position" else (None, d["w"])
    log = MeasuredLog(Path("synthetic.csv"), d["t"], 1e-3, position, velocity, d["input"], {},
                      1.0, AXES["rotary"])  # fmt: skip
    fit = fit_output_error(log, "coulomb", windows=windows)
    assert len(fit.settings["fit_windows"]) == windows
    for name, term in (("Fc", "Fc"), ("Fv", "Fv"), ("inertia", "J"), ("offset", "offset")):
        assert fit.parameters[name].value == pytest.approx(truth[term], rel=0.01)
    assert fit.validation_percent < 1.0
