"""LuGre's 1/h(w), tabulated (the single loop) and computed (the batch kernel), reproduces
the direct formula (76) to a few ulp."""

import math
from decimal import Decimal, localcontext
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import frictionlab as fl
from frictionlab._block import batch_form
from frictionlab.friction import tables
from frictionlab.friction.models import LuGreParams, lugre_force, lugre_force_batch
from frictionlab.friction.tables import (
    evaluate_table,
    exp_neg,
    inverse_stribeck,
    inverse_stribeck_table,
    saturation_velocity,
)
from frictionlab.sim import kernel
from frictionlab.sim._blocksource import Bundle, RoleSpec
from frictionlab.sim._codegen import bundle_source, source_module
from frictionlab.sim.engine import loop_inputs


def _direct(Fc, Fs, v):
    return 1.0 / (Fc + (Fs - Fc) * np.exp(-v * v))


@settings(max_examples=25, deadline=None)
@given(Fc=st.floats(1e-3, 10.0), ratio=st.floats(1.0, 5.0))
def test_table_and_computed_form_match_the_direct_formula(Fc, ratio):
    Fs = Fc * ratio
    table, per_unit, n = inverse_stribeck_table(Fc, Fs)
    v = np.linspace(0.0, 1.5 * max(saturation_velocity(Fc, Fs), 1.0), 200_001)
    tabulated = evaluate_table(table, per_unit, n, Fc, v)
    # 4e-15: a few units in the last place (the direct formula itself rounds exp, +, /).
    np.testing.assert_allclose(tabulated, _direct(Fc, Fs, v), rtol=4e-15, atol=0)
    # The batch kernel's form (every 10th point: plain Python), to the same 4e-15; so the
    # two forms agree to twice that, which the batch kernel's metrics rest on
    # (tests/sim/test_many.py). Beyond the table both are 1/Fc exactly.
    some = v[::10]
    computed = np.array([inverse_stribeck(float(x), Fc, Fs - Fc) for x in some])
    np.testing.assert_allclose(computed, _direct(Fc, Fs, some), rtol=4e-15, atol=0)
    np.testing.assert_allclose(computed, tabulated[::10], rtol=8e-15, atol=0)
    beyond = some >= n / per_unit if n else np.ones_like(some, dtype=bool)
    assert (computed[beyond] == 1.0 / Fc).all()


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


def _chebyshev_exp(degree: int) -> list[Fraction]:
    """Monomial coefficients of the polynomial interpolating ``exp`` at the ``degree + 1``
    Chebyshev nodes of ``[-ln 2 / 2, ln 2 / 2]``, exactly (nodes rounded to 2^-30, ``exp``
    to 50 digits, Newton's divided differences in rationals)."""
    a = math.log(2.0) / 2.0
    m = degree + 1
    nodes = [Fraction(round(a * math.cos((2 * i + 1) * math.pi / (2 * m)) * 2**30), 2**30)
             for i in range(m)]  # fmt: skip
    with localcontext() as context:
        context.prec = 50
        values = [Fraction((Decimal(x.numerator) / Decimal(x.denominator)).exp()) for x in nodes]
    dd = values[:]
    for j in range(1, m):
        for i in range(m - 1, j - 1, -1):
            dd[i] = (dd[i] - dd[i - 1]) / (nodes[i] - nodes[i - j])
    poly = [Fraction(0)] * m
    for i in range(m - 1, -1, -1):  # poly = poly * (x - nodes[i]) + dd[i]
        poly = [(poly[k - 1] if k else Fraction(0)) - poly[k] * nodes[i] for k in range(m)]
        poly[0] += dd[i]
    return poly


def test_exp_neg_coefficients_are_the_chebyshev_interpolant_of_degree_11():
    exact = _chebyshev_exp(11)
    assert [float(c) for c in exact[:2]] == [1.0, 1.0]  # exp_neg writes them as 1.0
    assert [float(c) for c in exact[2:]] == [getattr(tables, f"C{k}") for k in range(2, 12)]


def test_exp_neg_is_numpys_exp_to_two_ulp_and_clamps_beyond_700():
    y = np.concatenate([np.linspace(0.0, 45.0, 100_001), np.linspace(45.0, 700.0, 20_001)])
    got = np.array([exp_neg(float(v)) for v in y])
    ref = np.exp(-y)
    # Measured: at most 2 ulp of numpy's exp (4.3e-16 relative) over this grid; numpy's
    # own exp is within 1 ulp of the exact value, hence 3.
    assert (np.abs(got - ref) <= 3 * np.spacing(ref)).all()
    assert exp_neg(0.0) == 1.0
    assert exp_neg(701.0) == exp_neg(1e300) == exp_neg(math.inf) == exp_neg(700.0)
    with np.errstate(all="ignore"):  # the plain-Python twin casts NaN to an integer
        assert math.isnan(exp_neg(math.nan))


def test_lugre_force_declares_its_computed_batch_form_and_the_two_agree():
    assert batch_form(lugre_force) is lugre_force_batch
    model = fl.LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1)
    p = model.block_params(fl.Plant(J=2e-4))
    arrays = model.block_arrays()
    bundle = Bundle()
    name = bundle.add(lugre_force_batch, "friction block", RoleSpec(LuGreParams._fields, ("z",)))
    # Compiled as the batch kernel compiles it (fastmath "contract").
    force = getattr(source_module(bundle_source(bundle)), name)
    # rel 1e-13: as the table form's test above. Measured on these 200 draws: z' within
    # 9.6e-15 of the model and 6.0e-14 of the table form (w - sigma0|w|z/h cancels near
    # steady sliding, which magnifies 1/h's few ulp), F within 3.4e-16 of both.
    rng = np.random.default_rng(5)
    for w, z in zip(rng.normal(0, 0.03, 200), rng.normal(0, 5e-6, 200), strict=True):
        F, (dz,) = force(tuple(p), arrays, (z,), w, 0.0)
        assert dz == pytest.approx(model.bristle_rate(w, z), rel=1e-13, abs=1e-16)
        assert F == pytest.approx(model.dynamic_force(w, z), rel=1e-13, abs=1e-16)
        # and the table's form, which the single loop runs, to the same
        F_table, (dz_table,) = lugre_force(p, arrays, (z,), w, 0.0)
        assert (F, dz) == (pytest.approx(F_table, rel=1e-13, abs=1e-16),
                           pytest.approx(dz_table, rel=1e-13, abs=1e-16))  # fmt: skip
