"""Without friction the loop is linear: compare with (71)·(73) from python-control."""

import numpy as np

import control
import frictionlab as fl

J = 3.8623e-4  # Table 2


def _frictionless(wn, reference, t_end, dt):
    return fl.Scenario(
        plant=fl.Plant(J=J),
        friction=fl.Coulomb(Fc=0.0),
        controller=fl.ITAEPID(wn=wn),
        reference=reference,
        settings=fl.SimulationSettings(t_end=t_end, dt=dt, output_rate=1000.0),
    )


def _closed_loop(wn):
    Kp, Ki, Kd = fl.itae_pid_gains(J, wn)
    s = control.tf("s")
    T = (Kd / J * s**2 + Kp / J * s + Ki / J) / (s**3 + Kd / J * s**2 + Kp / J * s + Ki / J)  # (71)
    H = Ki / (Kd * s**2 + Kp * s + Ki)  # (73)
    return control.minreal(T * H, verbose=False)


def test_square_wave_response_matches_python_control():
    wn = 62.8
    result = fl.simulate(_frictionless(wn, fl.PAPER_REFERENCE, t_end=7.0, dt=1e-6))
    t = result.t
    # Square wave = 0.02 step at t = 0, then -0.04 at t = 5 s: superpose step responses.
    G = _closed_loop(wn)
    _, s0 = control.step_response(G, T=t)
    after = t >= 5.0
    s5 = np.zeros_like(t)
    _, s5[after] = control.step_response(G, T=t[after] - 5.0)
    expected = 0.02 * s0 - 0.04 * s5
    np.testing.assert_allclose(result["theta"], expected, rtol=0, atol=1e-6)


def test_sine_response_matches_python_control_at_220():
    wn = 220.0
    reference = fl.Sine(amplitude=0.01, frequency=2.0)
    result = fl.simulate(_frictionless(wn, reference, t_end=2.0, dt=1e-6))
    t = result.t
    # T·H is proper and starts at rest: the forced response to the sampled sine, computed
    # on a fine grid so python-control's linear interpolation of the input is exact to 1e-9.
    fine = np.linspace(0.0, 2.0, 200_001)
    response = control.forced_response(_closed_loop(wn), T=fine, U=reference(fine))
    expected = np.interp(t, fine, response.outputs)
    np.testing.assert_allclose(result["theta"], expected, rtol=0, atol=1e-6)
