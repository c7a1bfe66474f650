"""The compiled C observer loaded through ctypes, compensating friction in an offline loop.

The loop (plain Python, the same for both observers): a Coulomb plant ``J w' = u - Fc
sgn(w)`` (Table 2's J and Fc) integrated exactly between samples (``u`` held: the
velocity moves linearly and the Coulomb force changes only where ``w`` crosses 0),
a PI velocity controller at Ts tracking a 1 Hz sine of 0.5 rad/s, and the friction
estimate added to its output. The observer gets the input held over the interval that
just ended (as the generated Arduino sketch does). In double precision the loop with
the C observer must give the loop with the Python observer, sample for sample.
"""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

CASES = ["adaptive", "multi-parameter", "friedland-park-mu2", "friedland-park-mu1"]
FC = 0.0218  # N m, Table 2


def _plant_step(J: float, w: float, u: float, Ts: float) -> float:
    """The exact velocity after Ts under constant u (sticking at w = 0 when |u| <= Fc)."""
    s = np.sign(w)
    if s == 0.0:
        if abs(u) <= FC:
            return 0.0
        s = np.sign(u)
    a = (u - FC * s) / J
    w_new = w + a * Ts
    if np.sign(w_new) != s and w_new != 0.0:  # crossed zero: stop there, then restart
        t0 = -w / a
        return _plant_step(J, 0.0, u, Ts - t0)
    return w_new


def _closed_loop(step, J: float, Ts: float, n: int = 1500) -> tuple[np.ndarray, np.ndarray]:
    # A velocity loop of bandwidth kp/J = 129 rad/s (kp Ts / J = 0.13, well inside the
    # sampled loop's limit of 2) and a slow integral; chosen by hand, not tuned.
    kp, ki = 0.05, 1.0
    w, integral, u_held = 0.0, 0.0, 0.0
    ws, Fs = np.empty(n), np.empty(n)
    for k in range(n):
        F_hat = step(w, u_held)
        e = 0.5 * np.sin(2 * np.pi * 1.0 * k * Ts) - w
        integral += e * Ts
        u_held = kp * e + ki * integral + F_hat
        ws[k], Fs[k] = w, F_hat
        w = _plant_step(J, w, u_held, Ts)
    return ws, Fs


def _load(cc, tools, generated, folder):
    library = ctypes.CDLL(str(tools.write_and_build(cc, generated, folder, shared=True)))
    real = ctypes.c_double if generated.precision == "double" else ctypes.c_float

    class State(ctypes.Structure):
        _fields_ = [(name, real) for name in generated.state_fields]

    library.frictionlab_observer_step.restype = real
    library.frictionlab_observer_step.argtypes = [ctypes.POINTER(State), real, real]
    library.frictionlab_observer_init.argtypes = [ctypes.POINTER(State)]
    library.frictionlab_observer_reset.argtypes = [ctypes.POINTER(State)]
    state = State()
    library.frictionlab_observer_init(ctypes.byref(state))
    return library, state


@pytest.mark.parametrize("case", CASES)
def test_the_loop_with_the_c_observer_is_the_loop_with_the_python_one(cc, tools, tmp_path, case):
    from frictionlab.codegen import generate_observer_c

    obs = tools.make_observer(case)
    generated = generate_observer_c(obs, "double")
    library, state = _load(cc, tools, generated, tmp_path)

    def c_step(w, u):
        return library.frictionlab_observer_step(ctypes.byref(state), w, u)

    J, Ts = obs.kernel_arguments()["J"], obs.kernel_arguments()["Ts"]
    w_py, F_py = _closed_loop(obs.step, J, Ts)
    w_c, F_c = _closed_loop(c_step, J, Ts)
    assert np.count_nonzero(np.diff(np.sign(w_py))) >= 2  # the loop reverses
    assert np.max(np.abs(F_py)) > 0.5 * FC  # and compensates a real part of the friction
    np.testing.assert_allclose(w_c, w_py, rtol=0, atol=1e-12 * np.max(np.abs(w_py)))
    np.testing.assert_allclose(F_c, F_py, rtol=0, atol=1e-12 * np.max(np.abs(F_py)))
    # The same metric: integral absolute velocity error (the "same metrics").
    t = Ts * np.arange(w_py.size)
    iae = [np.sum(np.abs(0.5 * np.sin(2 * np.pi * t) - x)) * Ts for x in (w_py, w_c)]
    assert iae[1] == pytest.approx(iae[0], rel=1e-12)
    # reset() returns the C state to init's: the next loop is the same loop again.
    library.frictionlab_observer_reset(ctypes.byref(state))
    np.testing.assert_array_equal(_closed_loop(c_step, J, Ts)[1], F_c)


@pytest.mark.parametrize("case", CASES)
def test_the_float_library_through_ctypes_stays_within_the_derived_bound(cc, tools, tmp_path, case):
    # The same record the harness test runs, now sample by sample through ctypes.
    from frictionlab.codegen import generate_observer_c
    from frictionlab.codegen.float_bound import float_error_bound

    obs = tools.make_observer(case)
    library, state = _load(cc, tools, generate_observer_c(obs, "float"), tmp_path)
    w, u = tools.reversing_sequence()
    F_c = np.array([
        library.frictionlab_observer_step(ctypes.byref(state), a, b)
        for a, b in zip(w.tolist(), u.tolist(), strict=True)
    ])  # fmt: skip
    F_py = tools.python_reference(case, w, u)[:, 0]
    bound = float_error_bound(tools.make_observer(case), w, u).F_hat
    assert np.all(np.abs(F_c - F_py) <= bound)
    assert np.max(np.abs(F_c - F_py)) > 0.0  # it ran in float
