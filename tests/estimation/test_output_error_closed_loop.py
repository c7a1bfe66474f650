"""Output error in closed loop (DIDIM, issue 17 item 3): the axis simulated inside the
log's position loop (:class:`~frictionlab.control.Cascade`) following the log's
reference, the simulated force fitted to the measured input."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab._params import ParameterError
from frictionlab.cli import app
from frictionlab.control import Cascade
from frictionlab.control.cascade import CascadeParams, cascade_control, cascade_error
from frictionlab.estimation import ClosedLoop, fit_output_error
from frictionlab.io.logs import AXES, MeasuredLog

runner = CliRunner()

TRUTH = {"J": 0.05, "Fc": 0.5, "Fv": 0.2, "offset": 0.05}  # kg·m², N·m, N·m·s/rad, N·m
KP, KV = 20.0, 3.0  # 1/s, N·m·s/rad: a velocity loop at KV/J = 60 rad/s
GAIN = 2.0  # the recorded input column is the force / GAIN (as EMPS's vir is / gtau)


def test_the_cascade_block_is_the_drives_law():
    # u = kv (kp (r - theta) - w) + ki * integral - offset, by hand: 3 (20 * 0.1 - 0.5)
    # + 4 * 0.2 - 0.05 = 5.25; the state's derivative is the velocity error 1.5.
    p = CascadeParams(20.0, 3.0, 4.0, 0.05)
    u_p, e, r_f, ds = cascade_control(p, (0.2,), 1.1, 0.0, 1.0, 0.5)
    assert u_p == pytest.approx(5.25) and e == pytest.approx(0.1) and r_f == 1.1
    assert ds == pytest.approx((1.5,))
    assert cascade_error(p, (0.2,), 1.1, 1.0) == pytest.approx(0.1)


@pytest.mark.parametrize("ki", [0.0, 30.0])
def test_the_cascade_follows_a_ramp_with_its_known_lag(ki):
    # r = V t through the engine: at steady speed V the drive's force balances
    # Fc + Fv V, so kv (kp e - V) = Fc + Fv V (P velocity controller: e = (V + (Fc +
    # Fv V)/kv)/kp = 0.035 rad) and, with an integral, the velocity error vanishes
    # (e = V/kp = 0.025 rad). 3 s: 30 time constants of the slower pole.
    V = 0.5
    scenario = fl.Scenario(
        plant=fl.Plant(J=TRUTH["J"]), friction=fl.Coulomb(Fc=TRUTH["Fc"], Fv=TRUTH["Fv"]),
        controller=Cascade(kp=KP, kv=KV, ki=ki), reference=fl.Sampled.from_arrays(
            np.array([0.0, 10.0]), np.array([0.0, 10.0 * V])),
        settings=fl.SimulationSettings(t_end=3.0, dt=1e-4),
    )  # fmt: skip
    e = fl.simulate(scenario).series["e"][-1]
    lag = V / KP if ki else (V + (TRUTH["Fc"] + TRUTH["Fv"] * V) / KV) / KP
    assert e == pytest.approx(lag, rel=1e-3)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"kp": 0.0, "kv": 1.0}, "kp"), ({"kp": 1.0, "kv": -1.0}, "kv"),
    ({"kp": 1.0, "kv": 1.0, "ki": -0.1}, "ki"), ({"kp": math.nan, "kv": 1.0}, "kp"),
])  # fmt: skip
def test_bad_gains_are_named(kwargs, message):
    with pytest.raises(Exception, match=message):
        Cascade(**kwargs)
    with pytest.raises(ParameterError, match=f"--oe-{message}"):
        ClosedLoop(reference=np.zeros(3), **kwargs)


@pytest.fixture(scope="module")
def closed_loop_log(tmp_path_factory):
    """TRUTH's Coulomb + viscous axis inside the cascade loop, 8 s at 1 kHz (simulated at
    dt = 10 us), following two sines (0.3 and 0.8 Hz): both directions, many speeds,
    reversals. The recorded input is (u + offset) / GAIN plus seeded noise, 0.005 N·m."""
    t = np.arange(8001) / 1000.0
    r = 1.5 * np.sin(2 * np.pi * 0.3 * t) + 0.5 * np.sin(2 * np.pi * 0.8 * t)
    scenario = fl.Scenario(
        plant=fl.Plant(J=TRUTH["J"]), friction=fl.Coulomb(Fc=TRUTH["Fc"], Fv=TRUTH["Fv"]),
        controller=Cascade(kp=KP, kv=KV, offset=TRUTH["offset"]),
        reference=fl.Sampled.from_arrays(t, r),
        settings=fl.SimulationSettings(t_end=8.0, dt=1e-5, output_rate=1000.0),
    )  # fmt: skip
    s = fl.simulate(scenario).series
    noise = 0.005 * np.random.default_rng(1717).standard_normal(t.size)
    column = (s["u"] + TRUTH["offset"] + noise) / GAIN
    path = tmp_path_factory.mktemp("didim") / "loop.csv"
    np.savetxt(path, np.column_stack([t, s["theta"], column, r]), delimiter=",",
               header="t,q,u,qr", comments="")  # fmt: skip
    return path, t, s["theta"], column, r


def test_a_closed_loop_fit_recovers_the_axis(closed_loop_log):
    # The loop's gains are in the recorded column's units (kv / GAIN): the fit scales
    # them by input_gain, as the input. J is fitted too. Measured: Fc +0.010 %, Fv
    # -0.003 %, J +0.014 %, offset +0.19 % of TRUTH; 1 % is least squares' tolerance on
    # the PID log (test_least_squares.py).
    _, t, theta, column, r = closed_loop_log
    log = MeasuredLog(Path("loop.csv"), t, 1e-3, theta, None, GAIN * column, {}, GAIN,
                      AXES["rotary"])  # fmt: skip
    fit = fit_output_error(log, "coulomb", loop=ClosedLoop(kp=KP, kv=KV / GAIN, reference=r))
    for name, term in (("Fc", "Fc"), ("Fv", "Fv"), ("inertia", "J"), ("offset", "offset")):
        assert fit.parameters[name].value == pytest.approx(TRUTH[term], rel=0.01)
    assert fit.settings["loop"] == {"controller": "cascade", "kp": KP, "kv": KV / GAIN,
                                    "ki": 0.0}  # fmt: skip
    assert fit.settings["error"].startswith("force")
    # The held-out force error is the input's noise: measured 0.46 % (fit 0.48 %).
    assert fit.validation_percent < 1.0


def test_the_cli_fits_in_closed_loop(closed_loop_log, tmp_path):
    path = closed_loop_log[0]
    result = runner.invoke(app, [
        "estimate", str(path), "--columns", "time=t,position=q,input=u,reference=qr",
        "--input-gain", str(GAIN), "--fit-model", "coulomb", "--oe-loop", "cascade",
        "--oe-kp", str(KP), "--oe-kv", str(KV / GAIN), "--observers", "none",
        "--out", str(tmp_path / "o"), "--json",
    ])  # fmt: skip
    assert result.exit_code == 0, result.output
    fit = json.loads(result.stdout)["output_error"]["coulomb"]
    assert fit["Fc"]["value"] == pytest.approx(TRUTH["Fc"], rel=0.01)
    assert fit["settings"]["loop"]["controller"] == "cascade"


@pytest.mark.parametrize(("args", "message"), [
    (["--oe-kp", "1"], "--oe-kp need(s) --oe-loop cascade"),
    (["--oe-loop", "pid"], "--oe-loop must be open or cascade"),
    (["--oe-loop", "cascade", "--oe-kp", "1"], "--oe-loop cascade needs --oe-kv"),
    (["--oe-loop", "cascade", "--oe-kp", "-1", "--oe-kv", "1"], "--oe-kp must be a finite"),
    (["--oe-loop", "cascade", "--oe-kp", "1", "--oe-kv", "1"], "reference=NAME"),
])  # fmt: skip
def test_the_cli_names_a_bad_loop(closed_loop_log, tmp_path, args, message):
    result = runner.invoke(app, [
        "estimate", str(closed_loop_log[0]), "--columns", "time=t,position=q,input=u",
        "--fit-model", "coulomb", "--observers", "none", "--out", str(tmp_path / "o"), *args,
    ])  # fmt: skip
    assert result.exit_code == 2
    assert message in result.output


def test_the_reference_column_is_converted_as_the_position(tmp_path):
    # reference= is a position: --position-unit (here mm) applies to it as to position=.
    from frictionlab.io.logs import read_log

    path = tmp_path / "mm.csv"
    path.write_text("t,q,u,qr\n0,1,0,2\n0.001,3,0,4\n0.002,5,0,6\n", encoding="utf-8")
    log = read_log(path, "time=t,position=q,input=u,reference=qr", position_unit="mm",
                   axis="linear", min_samples=3)  # fmt: skip
    assert log.reference == pytest.approx([0.002, 0.004, 0.006])
    assert log.position == pytest.approx([0.001, 0.003, 0.005])
    assert read_log(path, "time=t,position=q,input=u", min_samples=3).reference is None
