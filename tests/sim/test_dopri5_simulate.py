"""``settings.integrator = "dopri5"`` through the API, TOML, the CLI and the convergence check."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app
from frictionlab.errors import ParameterError

LUGRE = "paper-lugre-62.8-adaptive"


@pytest.mark.parametrize(
    ("settings", "pattern"),
    [
        ({"integrator": "rk45"}, r"settings\.integrator: Input should be 'rk4' or 'dopri5'"),
        ({"integrator": "dopri5", "rtol": 0.1}, r"settings\.rtol: .*less than or equal to 0\.01"),
        ({"integrator": "dopri5", "rtol": 1e-14}, r"settings\.rtol: .*greater than or equal"),
        ({"integrator": "dopri5", "atol": 0.0}, r"settings\.atol: .*greater than or equal"),
        ({"integrator": "dopri5", "rtol": math.nan}, r"settings\.rtol: must be a finite"),
    ],
)
def test_bad_integrator_settings_are_refused_by_name(settings, pattern):
    with pytest.raises(ParameterError, match=pattern):
        fl.get_scenario(LUGRE).with_settings(**settings)


def test_dt_grid_rules_are_rk4s_only():
    # t_end = 10500.5 steps of 1 us is no whole number: refused for RK4 (a wrong t_end
    # would be simulated), irrelevant to dopri5, whose trace ends at t_end exactly.
    base = fl.get_scenario(LUGRE)
    with pytest.raises(ParameterError, match="whole number of steps"):
        base.with_settings(t_end=0.0105005)
    s = base.with_settings(integrator="dopri5", t_end=0.0105005)
    times = s.settings.trace_times()
    assert times[0] == 0.0 and times[-1] == 0.0105005 and times.size == 12  # 0..10 ms, end
    assert s.settings.trace_rate == 1000.0


def test_toml_selects_dopri5(tmp_path):
    path = tmp_path / "axis.toml"
    path.write_text(
        'name = "axis"\n[plant]\nJ = 3.8623e-4\n[friction]\nmodel = "coulomb"\nFc = 0.285\n'
        '[controller]\nkind = "itae"\nwn = 62.8\n[settings]\nt_end = 1.0\n'
        'integrator = "dopri5"\nrtol = 1e-9\natol = 1e-12\n'
    )
    settings = fl.load_scenario(path).settings
    assert (settings.integrator, settings.rtol, settings.atol) == ("dopri5", 1e-9, 1e-12)


def test_dopri5_matches_rk4_before_the_first_switch():
    # Over [0, 0.15] s the LuGre adaptive loop has no reversal of w (the first is at
    # 0.163 s) and no reference jump: the right-hand side is smooth and RK4 at 1 us is
    # 4th-order accurate (measured: the two agree to 1.3e-14 rad). The two
    # integrators and their two metric rules (trapezoid on the step grid, Simpson on the
    # accepted steps) must then agree.
    s = fl.get_scenario(LUGRE).with_settings(t_end=0.15)
    rk4 = fl.simulate(s)
    d5 = fl.simulate(s, integrator="dopri5", rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(rk4.t, d5.t, rtol=0, atol=1e-15)  # same 1 kHz grid
    assert np.max(np.abs(rk4["theta"] - d5["theta"])) < 1e-12
    for name in ("itae", "iae", "rms_error", "max_abs_error"):
        a, b = getattr(rk4.metrics, name), getattr(d5.metrics, name)
        # The trapezoid rule's error on a 1 us grid, ~dt^2 |e''| / 12 per unit time: about
        # 1e-9 relative (measured 1.2e-9 for ITAE, 8e-10 for IAE).
        assert abs(a - b) <= 1e-8 * abs(a), name
    assert abs(rk4.metrics.final_a_c_hat - d5.metrics.final_a_c_hat) < 1e-8


def test_dwell_histogram_beside_rk4s():
    # 2 s of the LuGre adaptive loop: RK4 at 1 us counts the reversals of sgn(w) on its
    # step grid, dopri5 at its located zeros; the counts and the dwell distributions
    # agree (measured: 901 reversals each, mean dwell 2.22037e-3 s against 2.22039e-3 s).
    s = fl.get_scenario(LUGRE).with_settings(t_end=2.0)
    rk4 = fl.simulate(s).dwell
    d5 = fl.simulate(s, integrator="dopri5").dwell
    assert d5.dt == rk4.dt == 1e-6
    assert abs(d5.reversals - rk4.reversals) <= 2
    mean = lambda h: float(np.sum(h.counts * h.centres) / np.sum(h.counts))  # noqa: E731
    assert abs(mean(d5) - mean(rk4)) < 1e-4 * mean(rk4)


def test_check_convergence_tightens_the_tolerances():
    s = fl.get_scenario(LUGRE).with_settings(integrator="dopri5", t_end=0.5)
    report = fl.check_convergence(s)
    assert report.fine.scenario.settings.rtol == pytest.approx(1e-10)  # default 1e-8 / 100
    assert report.fine.scenario.settings.atol == pytest.approx(1e-13)
    assert report.metrics_converged
    # rtol 1e-8 against 1e-10 over 0.5 s (8 reversals of w): measured 3.2e-11 rad.
    assert 0 < report.max_position_difference < 1e-9
    assert "rtol = 1e-08, atol = 1e-11 against rtol = 1e-10" in report.summary()
    with pytest.raises(ParameterError, match="dt is RK4's step"):
        fl.check_convergence(s, dt=1e-6)
    with pytest.raises(ParameterError, match="at its floor"):
        fl.check_convergence(s.with_settings(rtol=1e-13))


def test_cli_integrator_options(tmp_path):
    runner = CliRunner()
    out = tmp_path / "run"
    result = runner.invoke(
        app,
        ["simulate", "-s", LUGRE, "--out", str(out), "--t-end", "0.3", "--integrator",
         "dopri5", "--rtol", "1e-9", "--atol", "1e-12", "--json"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)
    assert payload["settings"]["integrator"] == "dopri5"
    assert payload["settings"]["rtol"] == 1e-9 and payload["settings"]["atol"] == 1e-12
    metrics = json.loads((out / "metrics.json").read_text())
    assert math.isfinite(metrics["itae"]) and metrics["itae"] > 0
    bad = runner.invoke(app, ["simulate", "-s", LUGRE, "--out", str(tmp_path / "b"),
                              "--integrator", "euler"])  # fmt: skip
    assert bad.exit_code == 2 and "settings.integrator" in bad.output
    assert not (tmp_path / "b").exists()


# --- exact stick through the engine (the closed forms of tests/sim/test_exact_stick.py) ---

J = 3.8623e-4  # Table 2, kg·m²
INTEGRAL_ONLY = fl.PID(Kp=0.0, Ki=1.0, Kd=0.0, prefilter=False)


def _stick_scenario(friction, controller, reference, *, t_end, rate, w0=0.0):
    return fl.Scenario(
        name="stick",
        plant=fl.Plant(J=J, w0=w0),
        friction=friction,
        controller=controller,
        reference=reference,
        settings=fl.SimulationSettings(
            t_end=t_end, output_rate=rate, integrator="dopri5", rtol=1e-10, atol=1e-13
        ),
    )


def test_dopri5_holds_w_at_exactly_zero_below_breakaway():
    # u = Ki A t = 0.25 t reaches 0.25 N·m < Fs = 0.3 N·m at t_end = 1 s.
    stick = fl.friction.CoulombStick(Fc=0.2, Fs=0.3)
    s = _stick_scenario(stick, INTEGRAL_ONLY, fl.Step(amplitude=0.25), t_end=1.0, rate=1e3)
    r = fl.simulate(s)
    assert np.all(r["w"] == 0.0) and np.all(r["theta"] == 0.0)
    np.testing.assert_allclose(r["friction"], 0.25 * r.t, rtol=1e-12, atol=1e-15)  # F = u


def test_dopri5_breaks_away_at_the_breakaway_time():
    # u = Ki A t with Ki A = 0.9 N·m/s breaks away at t* = Fs / (Ki A) = 1/3 s; after it
    # J w' = (Ki A t - Fc) with e ~ A, so J w = (Fs - Fc)(t - t*) + Ki A (t - t*)^2 / 2 to
    # first order in the displacement (hand computation).
    A = 0.9
    t_star = 0.3 / A
    stick = fl.friction.CoulombStick(Fc=0.2, Fs=0.3)
    r = fl.simulate(
        _stick_scenario(stick, INTEGRAL_ONLY, fl.Step(amplitude=A), t_end=0.3336, rate=1e4)
    )
    before = r.t <= t_star - 1e-9
    assert np.all(r["w"][before] == 0.0)
    after = r.t > t_star + 1e-9
    assert np.all(r["w"][after] > 0.0)
    tau = r.t[after][:3] - t_star
    expected = ((0.3 - 0.2) * tau + 0.5 * A * tau**2) / J
    np.testing.assert_allclose(r["w"][after][:3], expected, rtol=1e-5)


def test_dopri5_stops_a_coasting_axis_where_friction_says():
    # No control: w0 = 2 rad/s decelerates at Fc/J and stops at t = J w0 / Fc, at
    # theta = J w0^2 / (2 Fc), and stays (hand computation).
    none = fl.PID(Kp=0.0, Ki=0.0, Kd=0.0, prefilter=False)
    w0 = 2.0
    s = _stick_scenario(fl.friction.CoulombStick(Fc=0.285), none, fl.Step(amplitude=0.0),
                        t_end=0.01, rate=1e5, w0=w0)  # fmt: skip
    r = fl.simulate(s)
    t_stop = J * w0 / 0.285
    stopped = r.t > t_stop + 1e-9
    assert np.all(r["w"][stopped] == 0.0) and np.all(r["w"][r.t < t_stop - 1e-9] > 0.0)
    assert r["theta"][-1] == pytest.approx(J * w0**2 / (2 * 0.285), rel=1e-12)
