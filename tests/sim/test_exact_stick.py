"""Issue 8, item 2: the Coulomb model with an exact stick phase (``coulomb-stick``).

Three loops whose answers are known in closed form:

* a pure integral controller on a step ``A`` pushes the stuck axis with ``u = Ki A t``
  (``e = A`` while ``theta`` does not move), so the axis breaks away at exactly
  ``t* = Fs / (Ki A)``; below that torque ``w`` stays exactly 0;
* with no control at all, an axis launched at ``w0`` decelerates at ``Fc / J`` and stops at
  ``t_stop = J w0 / Fc``, ``theta_stop = J w0² / (2 Fc)``, and stays there.
"""

import numpy as np
import pytest

import frictionlab as fl

J = 3.8623e-4  # Table 2, kg·m²


def _scenario(friction, controller, reference, *, t_end, dt, w0=0.0):
    return fl.Scenario(
        name="stick",
        plant=fl.Plant(J=J, w0=w0),
        friction=friction,
        controller=controller,
        reference=reference,
        settings=fl.SimulationSettings(t_end=t_end, dt=dt, output_rate=1.0 / dt),
    )


INTEGRAL_ONLY = fl.PID(Kp=0.0, Ki=1.0, Kd=0.0, prefilter=False)
STICK = fl.friction.CoulombStick(Fc=0.2, Fs=0.3)


def test_velocity_is_exactly_zero_under_a_sub_breakaway_load():
    # u = Ki A t = 0.25 t reaches 0.25 N·m < Fs = 0.3 at t_end = 1 s.
    s = _scenario(STICK, INTEGRAL_ONLY, fl.Step(amplitude=0.25), t_end=1.0, dt=1e-4)
    r = fl.simulate(s)
    assert np.all(r["w"] == 0.0) and np.all(r["theta"] == 0.0)
    assert r["friction"][-1] == pytest.approx(0.25, rel=1e-12)  # F balances u


def test_breakaway_at_the_breakaway_torque_and_time():
    # u = Ki A t with Ki A = 0.9 N·m/s: t* = Fs / (Ki A) = 1/3 s, not on the 1e-4 s grid.
    dt = 1e-4
    A = 0.9
    t_star = 0.3 / A
    r = fl.simulate(_scenario(STICK, INTEGRAL_ONLY, fl.Step(amplitude=A), t_end=0.3336, dt=dt))
    before = r.t <= t_star - 1e-9
    assert np.all(r["w"][before] == 0.0)
    after = r.t > t_star + 1e-9
    assert np.all(r["w"][after] > 0.0)
    # Just after t*, J w = (Fs - Fc)(t - t*) + Ki A (t - t*)^2 / 2 to first order in the
    # tiny displacement (e stays ~A): the located breakaway time is read back from w.
    t1 = r.t[after][0]
    w1 = r["w"][after][0]
    dt_after = t1 - t_star
    expected = ((0.3 - 0.2) * dt_after + 0.5 * A * dt_after**2) / J
    assert w1 == pytest.approx(expected, rel=1e-6)


def test_a_coasting_axis_stops_where_and_when_friction_says_and_stays():
    none = fl.PID(Kp=0.0, Ki=0.0, Kd=0.0, prefilter=False)
    w0 = 2.0
    s = _scenario(
        fl.friction.CoulombStick(Fc=0.285), none, fl.Step(amplitude=0.0), t_end=0.01,
        dt=1e-5, w0=w0,
    )  # fmt: skip
    r = fl.simulate(s)
    t_stop = J * w0 / 0.285  # 2.71e-3 s, not on the 1e-5 s grid
    theta_stop = J * w0**2 / (2 * 0.285)
    moving = r.t < t_stop - 1e-5
    assert np.all(r["w"][moving] > 0.0)
    stopped = r.t > t_stop + 1e-5
    assert np.all(r["w"][stopped] == 0.0)
    # Constant deceleration is integrated exactly by RK4; the stop is located to 2^-52 dt.
    assert r["theta"][-1] == pytest.approx(theta_stop, rel=1e-12)


def test_hold_error_no_longer_depends_on_the_step():
    # The paper's uncompensated Coulomb case, with exact stick: the axis stops and holds,
    # so the hold error is where it stopped, not a chatter at the step rate. Measured:
    # final positions at 4, 2, 1, 0.5 us agree to 2e-13 relative (pure sgn: the hold RMS
    # changes 22 % between 1 and 0.5 us).
    base = fl.get_scenario("paper-coulomb-62.8-none").with_values(
        {"friction": {"model": "coulomb-stick", "Fc": 0.285}}
    )
    rms = []
    for dt in (2e-6, 1e-6):
        r = fl.simulate(base, t_end=5.0, dt=dt)
        hold = (r.t > 3.0) & (r.t < 5.0)
        assert np.all(r["w"][hold] == 0.0)
        rms.append(np.sqrt(np.mean(r["e"][hold] ** 2)))
    assert rms[0] == pytest.approx(rms[1], rel=1e-6)


def test_breakaway_must_not_be_below_coulomb():
    with pytest.raises(fl.ParameterError, match="Fs"):
        fl.Scenario.from_dict(
            {
                "plant": {"J": J},
                "friction": {"model": "coulomb-stick", "Fc": 0.3, "Fs": 0.2},
                "controller": {"kind": "itae", "wn": 62.8},
            }
        )
