"""The generated C, built with gcc and run through harness.c, against the Python observer."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from frictionlab.codegen.float_bound import float_error_bound

CASES = [
    "adaptive", "multi-parameter", "friedland-park-mu2", "friedland-park-mu1",
    "adaptive-fast", "multi-parameter-fast", "friedland-park-fast",
]  # fmt: skip


def test_the_cases_are_the_conftest_observers(tools):
    assert CASES == list(tools.OBSERVER_GAINS)


@pytest.mark.parametrize("case", CASES)
def test_double_precision_c_equals_the_python_observer(built, tools, case):
    generated, harness = built(case, "double")
    w, u = tools.reversing_sequence()
    c, py = tools.run_harness(harness, w, u), tools.python_reference(case, w, u)
    assert c.shape == py.shape == (w.size, 1 + len(generated.state_fields))
    assert np.count_nonzero(py[:, 0]) > w.size // 2  # the estimate did move
    # The 1e-12 relative, per column against the column's own scale (a value
    # crossing zero has no relative error of its own).
    scale = np.max(np.abs(py), axis=0)
    assert np.all(np.abs(c - py) <= 1e-12 * scale)


@pytest.mark.parametrize("case", CASES)
def test_single_precision_c_stays_within_the_derived_bound(built, tools, case):
    generated, harness = built(case, "float")
    w, u = tools.reversing_sequence()
    c, py = tools.run_harness(harness, w, u), tools.python_reference(case, w, u)
    bound = float_error_bound(tools.make_observer(case), w, u)
    deviation = np.abs(c - py)
    # The C ran in float: it is not the double result (its deviation is far above the
    # double's 1e-16 relative)...
    assert np.max(deviation[:, 0]) > 1e-9 * np.max(np.abs(py[:, 0]))
    # ...and it stays inside the first-order running-error bound of docs/codegen.md,
    # on the estimate and on every state field, at every sample.
    assert np.all(deviation[:, 0] <= bound.F_hat)
    assert np.all(deviation[:, 1:] <= bound.state)
    # The bound says something: under 1 % of the estimate's scale (it is 2.4e-5 to 2.3e-4
    # of it at the paper-like gains, 2.5e-3 for the multi-parameter observer near the
    # limits; docs/codegen.md).
    assert np.max(bound.F_hat) < 1e-2 * np.max(np.abs(py[:, 0]))


@settings(
    max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    kind=st.sampled_from(["adaptive", "multi-parameter", "friedland-park"]),
    J=st.floats(1e-6, 1e3),
    Ts=st.floats(1e-5, 1e-1),
    K_frac=st.floats(0.01, 0.99),
    L_frac=st.floats(0.01, 0.99),
    mu=st.sampled_from([1.0, 1.5, 2.0, 3.0]),
    seed=st.integers(0, 2**16),
)
def test_any_gains_inside_the_limits_give_the_python_numbers(
    cc, tools, tmp_path_factory, kind, J, Ts, K_frac, L_frac, mu, seed
):
    # Gains drawn as fractions of their limits (K Ts <= 2, L Ts^2 <= 4; Friedland-Park's
    # k mu |w|^(mu-1) Ts <= 2 at the record's largest speed), any inertia and sample time;
    # at most 0.99 of a limit, since at the limit itself rounding decides (both the C and
    # the Python observer then refuse the same sample).
    from frictionlab.codegen import generate_observer_c, observer_from_gains

    rng = np.random.default_rng(seed)
    n = 300
    w = np.cumsum(rng.standard_normal(n)) * 0.05
    u = J * rng.standard_normal(n)
    K, L = 2.0 * K_frac / Ts, 4.0 * L_frac / Ts**2
    if kind == "adaptive":
        obs = observer_from_gains(kind, J=J, Ts=Ts, K=K, L=L)
    elif kind == "multi-parameter":
        # Half of the limit to the bounded terms, half to the viscous one at the record's
        # largest speed: phi'Gamma phi Ts^2 <= 4 L_frac at every sample.
        v2 = max(float(np.max(w**2)), 1e-6)
        gamma = {"coulomb": 0.3 * L, "offset": 0.2 * L, "viscous": 0.5 * L / v2}
        obs = observer_from_gains(kind, J=J, Ts=Ts, K=K, gamma=gamma)
    else:
        speed = max(float(np.max(np.abs(w))), 1e-3)
        k = 2.0 * K_frac / (mu * speed ** (mu - 1.0) * Ts)
        obs = observer_from_gains(kind, J=J, Ts=Ts, k=k, mu=mu)
    generated = generate_observer_c(obs, "double")
    harness = tools.write_and_build(cc, generated, tmp_path_factory.mktemp("any"))
    c = tools.run_harness(harness, w, u)
    py = []
    for a, b in zip(w.tolist(), u.tolist(), strict=True):
        F = obs.step(a, b)
        py.append([F, *obs._state])
    py = np.array(py)
    assert np.all(np.abs(c - py) <= 1e-12 * np.max(np.abs(py), axis=0))


@pytest.mark.parametrize("precision", ["double", "float"])
def test_initial_estimates_are_baked_in_and_covered_by_the_bound(cc, tools, tmp_path, precision):
    # a_c_hat0 = 56.4 rad/s² (the paper's Fc/J = 0.0218/3.8623e-4) and w_hat0 = 0.1 rad/s:
    # neither is a float exactly, so the float bound starts from their rounding.
    from frictionlab.codegen import generate_observer_c
    from frictionlab.observers import StreamingAdaptiveObserver

    def make():
        return StreamingAdaptiveObserver(
            J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3, a_c_hat0=0.0218 / 3.8623e-4, w_hat0=0.1
        )

    harness = tools.write_and_build(cc, generate_observer_c(make(), precision), tmp_path)
    w, u = tools.reversing_sequence(500)
    c = tools.run_harness(harness, w, u)
    obs, py = make(), []
    for a, b in zip(w.tolist(), u.tolist(), strict=True):
        py.append([obs.step(a, b), *obs._state])
    py = np.array(py)
    assert py[0, 0] == pytest.approx(0.0218 * np.sign(w[0]))  # the first estimate: F_hat0
    if precision == "double":
        assert np.all(np.abs(c - py) <= 1e-12 * np.max(np.abs(py), axis=0))
    else:
        bound = float_error_bound(make(), w, u)
        assert np.all(np.abs(c[:, 0] - py[:, 0]) <= bound.F_hat)
        assert np.all(np.abs(c[:, 1:] - py[:, 1:]) <= bound.state)
