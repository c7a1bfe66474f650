"""The dopri5 loop template: order, event location, exact stick, jumps, against solve_ivp.

Each test composes ``src/frictionlab/sim/loops/dopri5.py`` with hand-written
definitions of the generated names (``_dopri_harness``), the way the engine's code
generator does, and checks the integrator against closed-form solutions.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parent))  # pytest's importlib mode
from _dopri_harness import compose, solve  # noqa: E402


def _problem(nx: int, derivative: str, *, u: str = "0.0", e: str = "0.0", jump: str = "math.inf",
             level: str = "math.inf", friction: str = "0.0") -> str:  # fmt: skip
    """Definitions of the generated names for a small problem (``x``, ``t``, ``t_mid``)."""
    items = ", ".join(f"a[{i}]" for i in range(nx))
    return f"""
NX = {nx}


@njit(**_INLINE)
def rhs(x, t, t_mid, P, stuck):
    u = {u}
    F = {friction}
    dx = {derivative}
    if stuck == 1:
        F = u
        dx = (0.0, 0.0)
    return dx, 0.0, 0.0, F, 0.0, u, {e}


@njit(**_INLINE)
def as_tuple(a):
    return ({items},)


@njit(**_INLINE)
def next_jump(P, t):
    return {jump}


@njit(**_INLINE)
def stick_level(P):
    return {level}


@njit(**_INLINE)
def coulomb_estimate(x, P):
    return np.nan


@njit(**_INLINE)
def record(out, row, x, t, t_mid, P, stuck):
    dx, r, r_f, F, F_hat, u, e = rhs(x, t, t_mid, P, stuck)
    out[row, 0] = t
    out[row, 1] = x[0]
    out[row, 2] = x[1]
    out[row, 7] = F
    out[row, 9] = u
"""


# theta'' = -theta: theta = sin t, w = cos t from (0, 1) (hand solution).
OSCILLATOR = _problem(2, "(x[1], -x[0])", e="-x[0]")
# theta'' = -theta - sgn(w), from (10, 0): on each half turn theta = -s + A cos(t - k pi)
# with the amplitude about -s falling by 2, so w = 0 at t = k pi exactly and theta there
# is 10, -8, 6, -4, 2 (hand solution of the Coulomb-damped oscillator).
SIGN_W = "(1.0 if x[1] > 0 else -1.0 if x[1] < 0 else 0.0)"
RELAY = _problem(2, "(x[1], -x[0] - F)", friction=SIGN_W)
# Exact stick: J = 1, u = 1.5 sin t, Coulomb level 1, from rest.
STICK = _problem(
    2,
    "(x[1], u - F)",
    u="1.5 * math.sin(t)",
    friction=SIGN_W,
    level="1.0",
)
# The same with plain sgn(w) friction and no stick phase.
SLIDE = _problem(2, "(x[1], u - F)", u="1.5 * math.sin(t)", friction=SIGN_W)
# theta'' = r - theta - theta', r a unit step at 0.3 s (read at t_mid, as the blocks do).
STEP = _problem(
    2,
    "(x[1], (1.0 if t_mid >= 0.3 else 0.0) - x[0] - x[1])",
    jump="(0.3 if t < 0.3 else math.inf)",
)


def _slope(h, err) -> float:
    return float(np.polyfit(np.log(h), np.log(err), 1)[0])


def test_fifth_order_on_a_smooth_problem():
    # Fixed steps (tolerances so loose that no step is rejected): the 5th-order
    # solution's error at t_end falls as h^5, the 4th-order continuous extension's at
    # off-step times as h^5 too (local interpolation error O(h^5)), Simpson's IAE as h^4.
    module = compose(OSCILLATOR)
    t_end = 1.5  # w = cos t > 0 on [0, 1.5]: no sign event cuts a step
    grid = np.linspace(0.0, t_end, 8)
    h, end_err, dense_err, iae_err = [], [], [], []
    for n in (12, 24, 48, 96):
        r = solve(module, [0.0, 1.0], (0.0,), t_end, rtol=1e6, atol=1e6, h_max=t_end / n,
                  h_init=t_end / n, t_grid=grid)  # fmt: skip
        assert r["stats"]["accepted"] == n and r["stats"]["rejected"] == 0
        h.append(t_end / n)
        end_err.append(abs(r["x"][0] - math.sin(t_end)))
        dense_err.append(np.max(np.abs(r["out"][1:-1, 1] - np.sin(grid[1:-1]))))
        iae_err.append(abs(r["metrics"][1] - (1.0 - math.cos(t_end))))  # integral of sin t
    assert 4.6 < _slope(h, end_err) < 5.6  # order 5 (Dormand & Prince 1980)
    assert 4.0 < _slope(h, dense_err) < 5.8
    assert 3.6 < _slope(h, iae_err) < 4.6  # Simpson's rule is 4th order


def test_events_of_a_smooth_crossing_cost_no_accuracy():
    # w = cos t crosses zero at pi/2 + k pi; each crossing is located and restarts the
    # step, and the solution stays at the tolerance's accuracy.
    module = compose(OSCILLATOR)
    r = solve(module, [0.0, 1.0], (0.0,), 10.0, rtol=1e-11, atol=1e-13)
    times = r["events"][:, 0]
    np.testing.assert_allclose(times, math.pi / 2 + math.pi * np.arange(3), atol=1e-9)
    assert abs(r["x"][0] - math.sin(10.0)) < 1e-9


def _relay_exact(t: np.ndarray) -> np.ndarray:
    """theta(t) of RELAY from (10, 0): half turn k starts at k pi at theta_k, branch s_k."""
    k = np.floor(t / math.pi).astype(int)
    start = np.array([(10.0, -8.0, 6.0, -4.0, 2.0)[i] for i in k])
    s = np.where(k % 2 == 0, -1.0, 1.0)  # sgn(w) on the half turn
    return -s + (start + s) * np.cos(t - k * math.pi)


def test_relay_switches_located_and_order_kept():
    module = compose(RELAY)
    t_end = 4.5 * math.pi  # before the stop at 5 pi, where the relay would slide
    grid = np.linspace(0.0, t_end, 101)
    errors = {}
    for rtol in (1e-6, 1e-10):
        r = solve(module, [10.0, 0.0], (0.0,), t_end, rtol=rtol, atol=rtol * 1e-2, t_grid=grid)
        errors[rtol] = np.max(np.abs(r["out"][:, 1] - _relay_exact(grid)))
        assert r["stats"]["sign"] == 4 and r["stats"]["free"] == 0
        np.testing.assert_allclose(r["events"][:, 0], math.pi * np.arange(1, 5), atol=50 * rtol)
    # Dwell histogram: the first motion (from rest at t = 0) is no reversal; the 4
    # reversals at k pi each end a dwell of pi s, in units of the harness's 1e-6 s in bin
    # floor(8 log2(pi / 1e-6)) = 172 (hand computation).
    assert r["reversals"] == 4
    assert r["dwell"][172] == 4.0 and r["dwell"].sum() == 4.0
    # End state: theta = 1 + cos(pi/2) = 1, w = -1 (hand solution above).
    assert abs(r["x"][0] - 1.0) < 1e-8 and abs(r["x"][1] + 1.0) < 1e-8
    # High order across the switches: 4 decades of tolerance buy more than 3 decades of
    # error (a first-order crossing would give about 10^(4/5) = 6x).
    assert errors[1e-10] < errors[1e-6] * 1e-3
    assert errors[1e-10] < 1e-8


def test_chunked_run_is_the_same_run():
    module = compose(RELAY)
    grid = np.linspace(0.0, 4.0, 41)
    whole = solve(module, [10.0, 0.0], (0.0,), 4.0, rtol=1e-9, atol=1e-11, t_grid=grid)  # fmt: skip
    parts = solve(module, [10.0, 0.0], (0.0,), 4.0, rtol=1e-9, atol=1e-11, t_grid=grid,
                  chunk=0.37)  # fmt: skip
    np.testing.assert_array_equal(whole["out"], parts["out"])
    np.testing.assert_array_equal(whole["metrics"], parts["metrics"])


def _stick_slip_solution():
    """Times and the held position of the stick-slip problem (hand solution).

    Stuck at rest while ``|1.5 sin t| <= 1``: moves at ``tb = asin(2/3)``; slips with
    ``w = 1.5 (cos tb - cos t) - (t - tb)`` until ``w = 0`` at ``ts``, where ``|u| < 1``:
    held, with ``w`` exactly 0; moves again, backwards, at ``pi + asin(2/3)``.
    """
    tb = math.asin(2.0 / 3.0)
    ts = brentq(lambda t: 1.5 * (math.cos(tb) - math.cos(t)) - (t - tb), 3.0, 3.5)
    theta_s = (
        1.5 * math.cos(tb) * (ts - tb) - 1.5 * (math.sin(ts) - math.sin(tb)) - (ts - tb) ** 2 / 2
    )
    return tb, ts, math.pi + tb, theta_s


def _check_held(r, grid, tb, ts, tb2, theta_s):
    first = grid < tb
    assert np.all(r["out"][first, 2] == 0.0) and np.all(r["out"][first, 1] == 0.0)
    held = (grid > ts) & (grid < tb2)
    assert held.sum() > 40
    assert np.all(r["out"][held, 2] == 0.0)  # exactly zero, not small
    assert np.ptp(r["out"][held, 1]) == 0.0
    assert abs(r["out"][held, 1][0] - theta_s) < 1e-9
    # Held, the friction balances the applied torque: F = u = 1.5 sin t.
    np.testing.assert_allclose(r["out"][held, 7], 1.5 * np.sin(grid[held]), atol=1e-12)


def test_exact_stick_breakaway_and_stop():
    module = compose(STICK)
    tb, ts, tb2, theta_s = _stick_slip_solution()
    grid = np.linspace(0.0, 4.5, 451)
    r = solve(module, [0.0, 0.0], (0.0,), 4.5, rtol=1e-10, atol=1e-12, t_grid=grid)
    assert r["events"][:, 1].tolist() == [2.0, 3.0, 2.0, 3.0]  # stick, slip, stick, slip
    np.testing.assert_allclose(r["events"][:, 0], [0.0, tb, ts, tb2], atol=1e-9)
    assert r["events"][1, 2] == 1.0 and r["events"][3, 2] == -1.0
    _check_held(r, grid, tb, ts, tb2, theta_s)


def test_sliding_on_a_coulomb_plant_is_filippovs_stick():
    # The same plant with plain sgn(w) friction and no stick phase: at w = 0 with
    # |u| < 1 both branches drive w back (u - 1 < 0 < u + 1), so the solution slides on
    # w = 0 (Filippov) — the same motion as exact stick, with the same event times.
    module = compose(SLIDE)
    tb, ts, tb2, theta_s = _stick_slip_solution()
    grid = np.linspace(0.0, 4.5, 451)
    r = solve(module, [0.0, 0.0], (0.0,), 4.5, rtol=1e-10, atol=1e-12, t_grid=grid)
    assert r["events"][:, 1].tolist() == [6.0, 7.0, 6.0, 7.0]  # slide, leave, slide, leave
    np.testing.assert_allclose(r["events"][:, 0], [0.0, tb, ts, tb2], atol=1e-9)
    assert r["events"][1, 2] == 1.0 and r["events"][3, 2] == -1.0
    assert r["stats"]["free"] == 0 and r["stats"]["forced"] == 0
    _check_held(r, grid, tb, ts, tb2, theta_s)


def test_reference_jump_landed_on_exactly():
    module = compose(STEP)
    grid = np.linspace(0.0, 5.0, 501)
    r = solve(module, [0.0, 0.0], (0.0,), 5.0, rtol=1e-11, atol=1e-13, t_grid=grid)
    assert r["stats"]["jumps"] == 1
    tau = np.clip(grid - 0.3, 0.0, None)
    om = math.sqrt(3.0) / 2.0  # theta'' + theta' + theta = 1: unit step response
    exact = 1.0 - np.exp(-tau / 2) * (np.cos(om * tau) + np.sin(om * tau) / (2 * om))
    assert np.max(np.abs(r["out"][:, 1] - exact)) < 1e-9
    # w = theta' first crosses zero at om tau = pi.
    np.testing.assert_allclose(r["events"][0, 0], 0.3 + math.pi / om, atol=1e-9)


def test_agrees_with_solve_ivp_on_a_short_lugre_run():
    # The paper's LuGre adaptive loop over 0.3 s (8 reversals of w, sgn(w) in the
    # compensator), in the module the engine generates for it: scipy's DOP853 at rtol
    # 1e-10 on the same right-hand side, restarted at each sign change of w (a terminal
    # event) on the branch it enters, is the independent reference.
    import frictionlab as fl
    from frictionlab.sim import kernel
    from frictionlab.sim.engine import loop_inputs

    inputs = loop_inputs(fl.get_scenario("paper-lugre-62.8-adaptive"))
    module = kernel.compiled_loop(inputs.layout)
    P, x0 = inputs.P, inputs.x0
    t_end = 0.3
    grid = np.linspace(0.0, t_end, 61)
    # The trace's columns: the fixed ones, the friction state z, the observer's two states.
    assert inputs.trace_columns == 14
    r = solve(module, x0, P, t_end, rtol=1e-10, atol=1e-13, t_grid=grid,
              n_columns=inputs.trace_columns)  # fmt: skip
    assert r["stats"]["sign"] == 8

    branch = [1.0]
    i_e = len(x0)

    def f(t, x):
        state = list(x[:i_e])
        if branch[0] * state[1] <= 0.0:
            state[1] = branch[0] * 1e-300
        dx, _, _, _, _, _, e = module.rhs(tuple(state), t, t, P, 0)
        return [*dx, abs(e)]

    def crossing(t, x):
        return x[1]

    crossing.terminal = True
    t0, x = 0.0, np.append(x0, 0.0)
    segments = []
    while t0 < t_end:
        crossing.direction = -branch[0]
        sol = solve_ivp(f, (t0, t_end), x, method="DOP853", rtol=1e-10, atol=1e-13,
                        events=crossing, dense_output=True)  # fmt: skip
        segments.append(sol)
        t0, x = sol.t[-1], sol.y[:, -1]
        branch[0] = -branch[0]
    ends = np.array([sol.t[-1] for sol in segments])
    which = np.minimum(np.searchsorted(ends, grid), len(segments) - 1)
    theta = np.array([segments[i].sol(t)[0] for i, t in zip(which, grid, strict=True)])
    np.testing.assert_allclose(r["events"][:, 0], ends[:-1], atol=1e-8)
    assert np.max(np.abs(r["out"][:, 3] - theta)) < 1e-9  # rad; theta ~ 0.02 rad
    assert abs(r["metrics"][1] - x[-1]) < 1e-7 * x[-1]  # IAE (Simpson) against the ODE's
