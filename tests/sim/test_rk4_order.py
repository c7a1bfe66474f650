"""Fixed-step RK4 is fourth order where the right-hand side is smooth."""

import numpy as np

import frictionlab as fl


def _smooth_loop(dt):
    # Viscous friction only and a sine reference: a smooth (linear) closed loop, with the
    # pre-filter, PID integral and plant states all active.
    return fl.Scenario(
        plant=fl.Plant(J=3.8623e-4),
        friction=fl.Coulomb(Fc=0.0, Fv=0.018),
        controller=fl.ITAEPID(wn=62.8),
        reference=fl.Sine(amplitude=0.02, frequency=1.0),
        settings=fl.SimulationSettings(t_end=0.5, dt=dt, output_rate=100.0),
    )


def test_rk4_converges_with_order_four():
    reference = fl.simulate(_smooth_loop(1e-5))["theta"]
    steps = np.array([2e-3, 1e-3, 5e-4, 2.5e-4])
    errors = [np.max(np.abs(fl.simulate(_smooth_loop(dt))["theta"] - reference)) for dt in steps]
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    # Order 4 of the classical method (measured 4.1: ratios 17.7, 16.9, 16.4 per halving);
    # 0.3 allows for the pre-asymptotic largest step. The dt = 1e-5 reference is 1e-8
    # times more accurate than the smallest step tested.
    assert abs(slope - 4.0) < 0.3, (slope, errors)
    assert errors[-1] > 1e-14  # above round-off, so the slope is the method's
