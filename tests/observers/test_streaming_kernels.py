"""The per-interval kernels: pure-Python twins, and the closed form against the scheme."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frictionlab.observers import _streaming_kernels as kern

finite = st.floats(-100.0, 100.0)
positive = st.floats(0.01, 1e5)


@settings(max_examples=200, deadline=None)
@given(
    w_hat=finite,
    th=st.tuples(finite, finite, finite, finite, finite),
    g=st.tuples(positive, positive, positive, positive, positive),
    K=positive,
    Ts=st.floats(1e-5, 1e-2),
    w_m=st.one_of(finite, st.just(0.0)),
    u_m=finite,
)
def test_multi_parameter_update_solves_the_implicit_midpoint_equations(
    w_hat, th, g, K, Ts, w_m, u_m
):
    inv_J = 0.4
    new_w_hat, new_th, hhs = kern.multi_parameter_update(w_hat, th, g, K, inv_J, Ts, w_m, u_m)
    # The compiled kernel and its pure-Python twin round every operation alike.
    assert (new_w_hat, new_th, hhs) == kern.multi_parameter_update.py_func(
        w_hat, th, g, K, inv_J, Ts, w_m, u_m
    )
    # Residuals of the scheme's equations (docs, section 5), evaluated independently.
    sg = float(np.sign(w_m))
    phi = np.array([sg, float(w_m > 0), -float(w_m < 0), w_m, 1.0])
    g, th, new_th = np.array(g), np.array(th), np.array(new_th)
    w_mid, th_mid = 0.5 * (w_hat + new_w_hat), 0.5 * (th + new_th)
    e_m = w_m - w_mid
    r_w = new_w_hat - w_hat - Ts * (-phi @ th_mid + K * e_m + u_m * inv_J)
    r_th = new_th - th + Ts * g * phi * e_m
    # Tolerance: 1e-12 of the size of the numbers involved — the states and inputs, and
    # the system matrix's entries Ts K, Ts gamma_i |phi_i| times the states — far above
    # the round-off of the ~30 operations (1.1e-16 each) and far below any error of the
    # formula (a wrong sign or factor leaves residuals of the size of the terms).
    states = 1.0 + abs(w_hat) + abs(new_w_hat) + abs(w_m) + np.sum(np.abs(th) + np.abs(new_th))
    size = states * (1.0 + Ts * (K + np.sum(g) * (1.0 + abs(w_m)))) + Ts * abs(u_m) * inv_J
    assert abs(r_w) <= 1e-12 * size
    assert np.all(np.abs(r_th) <= 1e-12 * size)
    assert hhs == pytest.approx((0.5 * Ts) ** 2 * float(g @ phi**2), rel=1e-14)


@settings(max_examples=200, deadline=None)
@given(
    a=finite,
    k=st.floats(0.1, 1e3),
    mu=st.sampled_from([1.0, 1.5, 2.0]),
    Ts=st.floats(1e-5, 1e-2),
    w_prev=finite,
    w=finite,
    u_m=finite,
)
def test_friedland_park_update_matches_its_twin_and_the_scheme(a, k, mu, Ts, w_prev, w, u_m):
    inv_J = 0.4
    new_a, hG = kern.friedland_park_update(a, k, mu, inv_J, Ts, w_prev, w, u_m)
    assert (new_a, hG) == kern.friedland_park_update.py_func(a, k, mu, inv_J, Ts, w_prev, w, u_m)
    # Implicit midpoint in z = a + g(w): z_k - z_{k-1} = Ts (-G z_mid + g'(w_m)(u_m/J + g sg)).
    w_m = 0.5 * (w_prev + w)
    sg = float(np.sign(w_m))
    G = k * mu * abs(w_m) ** (mu - 1) if sg != 0 else 0.0
    z0, z1 = a + k * abs(w_prev) ** mu, new_a + k * abs(w) ** mu
    residual = (
        z1 - z0 - Ts * (-G * 0.5 * (z0 + z1) + G * sg * (u_m * inv_J + k * abs(w_m) ** mu * sg))
    )
    # Tolerance as above: 1e-12 of the size of the numbers in the equation.
    g_m = k * abs(w_m) ** mu
    size = (1.0 + abs(z0) + abs(z1)) * (1.0 + Ts * G) + Ts * G * (abs(u_m) * inv_J + g_m)
    assert abs(residual) <= 1e-12 * size
    assert hG == pytest.approx(0.5 * Ts * G, rel=1e-14)
