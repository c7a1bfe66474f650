"""The closed-form 2×2 exponential and norm against scipy and numpy."""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from frictionlab.analysis._linalg2 import expm2, norm2, sup_weighted_norm

entries = st.floats(-50.0, 50.0)


@settings(max_examples=80, deadline=None)
@given(a=entries, b=entries, c=entries, d=entries, t=st.floats(0.0, 0.5))
def test_expm2_matches_scipy(a, b, c, d, t):
    A = np.array([[a, b], [c, d]])
    ref = scipy.linalg.expm(A * t)
    np.testing.assert_allclose(expm2(A, t), ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_expm2_defective_case_exact():
    # A = −36 I + N with N nilpotent: e^{At} = e^{−36t}(I + tN) exactly (K = 72, L = 1296).
    A = np.array([[-72.0, -1.0], [1296.0, 0.0]])
    N = A + 36 * np.eye(2)
    t = 0.3
    np.testing.assert_allclose(expm2(A, t), np.exp(-36 * t) * (np.eye(2) + t * N), rtol=1e-14)


def test_norm2_matches_numpy_svd():
    E = np.random.default_rng(3).standard_normal((200, 2, 2))
    np.testing.assert_allclose(norm2(E), np.linalg.norm(E, 2, axis=(1, 2)), rtol=1e-12)


def test_sup_weighted_norm_unbounded_cases():
    J = np.array([[-1.0, 1.0], [0.0, -1.0]])  # Jordan block at −1
    assert sup_weighted_norm(J, 1.0)[0] == np.inf
    assert sup_weighted_norm(J, 1.5)[0] == np.inf
    # ‖e^{Jt}‖ e^{0.5t} = e^{−0.5t}‖I + tN‖; its supremum is finite and > 1.
    M, t_star = sup_weighted_norm(J, 0.5)
    t = np.linspace(0, 40, 400_001)
    brute = (
        np.exp(-0.5 * t) * norm2(np.eye(2) + t[:, None, None] * np.array([[0, 1], [0, 0]]))
    ).max()
    assert M == pytest.approx(brute, rel=1e-8)
