"""LuGre's tabulated 1/h(w) reproduces the direct formula (76) to a few ulp."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import frictionlab as fl
from frictionlab.friction.tables import evaluate_table, inverse_stribeck_table, saturation_velocity
from frictionlab.sim import kernel
from frictionlab.sim.engine import loop_inputs


def _direct(Fc, Fs, v):
    return 1.0 / (Fc + (Fs - Fc) * np.exp(-v * v))


@settings(max_examples=25, deadline=None)
@given(Fc=st.floats(1e-3, 10.0), ratio=st.floats(1.0, 5.0))
def test_table_matches_direct_formula(Fc, ratio):
    Fs = Fc * ratio
    table, per_unit, n = inverse_stribeck_table(Fc, Fs)
    v = np.linspace(0.0, 1.5 * max(saturation_velocity(Fc, Fs), 1.0), 200_001)
    tabulated = evaluate_table(table, per_unit, n, Fc, v)
    # 4e-15: a few units in the last place (the direct formula itself rounds exp, +, /).
    np.testing.assert_allclose(tabulated, _direct(Fc, Fs, v), rtol=4e-15, atol=0)


def test_table_is_exact_beyond_saturation_and_for_equal_torques():
    Fc, Fs = 0.285, 0.335  # Table 2
    v_max = saturation_velocity(Fc, Fs)
    assert (Fs - Fc) * np.exp(-(v_max**2)) < 2.0**-54 * Fc
    table, per_unit, n = inverse_stribeck_table(Fc, Fc)
    assert n == 0
    assert evaluate_table(table, per_unit, n, Fc, np.array([0.0, 3.0]))[0] == 1 / Fc
    with pytest.raises(ValueError, match="Fc > 0"):
        inverse_stribeck_table(0.0, 0.3)


def test_kernel_lugre_friction_agrees_with_the_model():
    model = fl.LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1)
    # The compiled copy of LuGre's block function, as the loop runs it.
    inputs = loop_inputs(fl.get_scenario("paper-lugre-62.8-none"))
    force = kernel.compiled_loop(inputs.layout)._b_friction_models__lugre_force
    rng = np.random.default_rng(5)
    for w, z in zip(rng.normal(0, 0.03, 200), rng.normal(0, 5e-6, 200), strict=True):
        F, (dz,) = force(inputs.P[1], inputs.P[2], (z,), w, 0.0)
        assert dz == pytest.approx(model.bristle_rate(w, z), rel=1e-13, abs=1e-16)
        assert F == pytest.approx(model.dynamic_force(w, z), rel=1e-13, abs=1e-16)


def test_lugre_requires_positive_coulomb_torque():
    with pytest.raises(fl.ParameterError, match=r"LuGre\.Fc: Input should be greater than 0"):
        fl.LuGre(Fc=0.0, Fs=0.3, ws=0.01, sigma0=1e4, sigma1=0.1)
