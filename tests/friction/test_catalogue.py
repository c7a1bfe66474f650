"""The friction-model catalogue (issue 8, item 2): each model's torque and state
derivative against its published equations at hand-picked points, its validation, its
steady-state map. Every expected number is written out here from the paper's formula;
none calls the code under test."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frictionlab import ParameterError
from frictionlab.friction import (
    FRICTION_MODELS,
    AsymmetricCoulomb,
    Dahl,
    ElastoPlastic,
    GeneralizedMaxwellSlip,
    Karnopp,
    LuGre,
    SmoothStribeck,
    friction_response,
)
from frictionlab.observers._streaming_kernels import _regressors
from frictionlab.plant import Plant

# Table 2 of the paper (Fc, Fs, ws, Fv, sigma0, sigma1), reused for every model.
FC, FS, WS, FV, SIGMA0, SIGMA1 = 0.285, 0.335, 0.01, 0.018, 3.5e4, 0.1
H_AT_WS = FC + (FS - FC) * math.exp(-1.0)  # Stribeck curve at w = ws: 0.30339...


def test_the_catalogue_is_registered_under_its_toml_names():
    for name in ("karnopp", "dahl", "elasto-plastic", "gms", "tanh", "asymmetric"):
        assert FRICTION_MODELS.get(name).model_fields["model"].default == name


# ---- Karnopp -------------------------------------------------------------------------


def test_karnopp_outside_the_band_is_coulomb_plus_viscous():
    m = Karnopp(Fc=FC, Fs=FS, Fv=FV, dv=1e-3)
    f, ds = m.block_force(2.0, u=0.9)
    assert (f, ds) == (pytest.approx(0.285 + 0.018 * 2.0, rel=1e-15), ())  # u not read
    assert m.block_force(-2.0, u=0.0)[0] == pytest.approx(-(0.285 + 0.036), rel=1e-15)
    # |w| = dv is outside the band (|w| < dv is the band).
    assert m.block_force(1e-3, u=0.0)[0] == pytest.approx(0.285 + 0.018e-3, rel=1e-15)


@pytest.mark.parametrize(
    ("u", "expected"),
    [(0.2, 0.2), (-0.2, -0.2), (0.335, 0.335), (0.5, 0.335), (-0.5, -0.335), (0.0, 0.0)],
)
def test_karnopp_in_the_band_balances_the_applied_torque_up_to_fs(u, expected):
    m = Karnopp(Fc=FC, Fs=FS, Fv=FV, dv=1e-3)
    assert m.block_force(5e-4, u=u)[0] == expected  # clip(u, -Fs, Fs), exactly
    assert m.force(-5e-4, u=u) == expected


# ---- Dahl ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("z", "w", "dz"),
    [
        # r = 1 - sigma0 z sgn(w)/Fc = 1 - 0.14/0.285; z' = w |r|^2 sgn(r)
        (4e-6, 0.02, 0.02 * (1.0 - 0.14 / 0.285) ** 2),
        (4e-6, -0.02, -0.02 * (1.0 + 0.14 / 0.285) ** 2),
        # beyond Fc/sigma0: r = 1 - 0.35/0.285 < 0, so z' = -w r^2 pulls z back
        (1e-5, 0.02, -0.02 * (0.35 / 0.285 - 1.0) ** 2),
        (4e-6, 0.0, 0.0),
    ],
)
def test_dahl_rate_and_torque(z, w, dz):
    m = Dahl(Fc=FC, sigma0=SIGMA0, alpha=2.0, Fv=0.01)
    F, (rate,) = m.block_force(w, z)
    assert rate == pytest.approx(dz, rel=1e-13, abs=1e-18)
    assert F == pytest.approx(3.5e4 * z + 0.01 * w, rel=1e-14)  # sigma0 z + Fv w


@given(
    z=st.floats(-2e-5, 2e-5),
    w=st.floats(-1.0, 1.0),
    alpha=st.floats(0.1, 4.0),
)
def test_dahl_passivity_supply_rate(z, w, alpha):
    # The docstring's identity: F w - d/dt(sigma0 z²/2) = Fc |w| q (1 - |1-q|^a sgn(1-q))
    # + Fv w² with q = sigma0 z sgn(w)/Fc, in N·m·rad/s = W; each factor of q's sign.
    m = Dahl(Fc=FC, sigma0=SIGMA0, alpha=alpha, Fv=0.01)
    F, (rate,) = m.block_force(w, z)
    supplied = F * w - 3.5e4 * z * rate
    q = 3.5e4 * z * np.sign(w) / 0.285
    r = 1.0 - q
    expected = 0.285 * abs(w) * q * (1.0 - abs(r) ** alpha * np.sign(r)) + 0.01 * w * w
    rounding = 1e-12 * (abs(F * w) + abs(3.5e4 * z * rate))  # cancellation in F w - ...
    assert supplied == pytest.approx(expected, rel=1e-9, abs=rounding)
    assert supplied >= -rounding


# ---- elasto-plastic ------------------------------------------------------------------

EP = {"Fc": FC, "Fs": FS, "ws": WS, "Fv": FV, "sigma0": SIGMA0, "sigma1": SIGMA1}
Z_BA = 4e-6
Z_MAX = H_AT_WS / 3.5e4  # h(ws)/sigma0 = 8.668e-6 rad


@pytest.mark.parametrize(
    ("z", "w", "alpha"),
    [
        (3e-6, 0.01, 0.0),  # |z| <= z_ba: elastic
        (-3e-6, -0.01, 0.0),
        (6e-6, -0.01, 0.0),  # sgn(z) != sgn(w): unloading, elastic
        (9e-6, 0.01, 1.0),  # |z| >= z_max: plastic (LuGre)
        (0.5 * (Z_MAX + Z_BA), 0.01, 0.5),  # the sine's midpoint
        # between: 1/2 sin(pi (|z| - (z_max + z_ba)/2) / (z_max - z_ba)) + 1/2
        (
            6e-6,
            0.01,
            0.5 * math.sin(math.pi * (6e-6 - 0.5 * (Z_MAX + Z_BA)) / (Z_MAX - Z_BA)) + 0.5,
        ),
        (
            -6e-6,
            -0.01,
            0.5 * math.sin(math.pi * (6e-6 - 0.5 * (Z_MAX + Z_BA)) / (Z_MAX - Z_BA)) + 0.5,
        ),
    ],
)
def test_elasto_plastic_rate_and_torque(z, w, alpha):
    m = ElastoPlastic(**EP, z_ba=Z_BA)
    F, (dz,) = m.block_force(w, z)
    expected = w - alpha * 3.5e4 * abs(w) * z / H_AT_WS  # z' = w - alpha sigma0 |w| z / h
    assert dz == pytest.approx(expected, rel=1e-12, abs=1e-17)
    assert F == pytest.approx(3.5e4 * z + 0.1 * expected + 0.018 * w, rel=1e-12)


# ---- generalised Maxwell-slip --------------------------------------------------------

GMS = {"k": (2e4, 1e4), "alpha": (0.6, 0.4), "sigma": (0.01, 0.02), "Fc": FC, "Fs": FS,
       "ws": WS, "C": 20.0, "Fv": FV}  # fmt: skip


def test_gms_one_element_sticks_the_other_slips():
    m = GeneralizedMaxwellSlip(**GMS)
    # w = ws: |s| = H_AT_WS = 0.3034. Element 0 in stick mode: z' = w. Element 1 in slip
    # mode +1 (the published model's discrete mode, issue 16): z' = (C/k)(alpha - k z/|s|)
    # = 0.002 (0.4 - 0.13/|s|). The modes' derivatives are 0 (they change only at jumps).
    F, (d0, d1, dm0, dm1) = m.block_force(0.01, (1e-6, 1.3e-5), (0.0, 1.0))
    slip = 0.002 * (0.4 - 0.13 / H_AT_WS)
    assert (d0, d1) == (0.01, pytest.approx(slip, rel=1e-12))
    assert (dm0, dm1) == (0.0, 0.0)
    expected = (0.02 + 0.01 * 0.01) + (0.13 + 0.02 * slip) + 0.018 * 0.01
    assert F == pytest.approx(expected, rel=1e-13)


def test_gms_the_mode_not_the_load_decides_stick_or_slip():
    m = GeneralizedMaxwellSlip(**GMS)
    # Element 1 past its limit (k|z| = 0.13 >= 0.4 |s| = 0.1214) but in stick mode: z' = w,
    # whichever way it moves (the state-only rule before issue 16 made it slip at w > 0).
    _, (d0, d1, _, _) = m.block_force(0.01, (1e-6, 1.3e-5))
    assert (d0, d1) == (0.01, 0.01)
    _, (d0, d1, _, _) = m.block_force(-0.01, (1e-6, 1.3e-5))
    assert (d0, d1) == (-0.01, -0.01)
    # In slip mode -1 while w > 0 (the instant before the reversal is located): the
    # slip law with sgn(w) = mode, z' = (C/k)(-alpha - k z/|s|).
    _, (_, d1, _, _) = m.block_force(0.01, (1e-6, 1.3e-5), (0.0, -1.0))
    assert d1 == pytest.approx(0.002 * (-0.4 - 0.13 / H_AT_WS), rel=1e-12)


def test_gms_switch_and_jump_are_the_published_mode_changes():
    from frictionlab.friction.gms import _gms_jump, _gms_switch

    m = GeneralizedMaxwellSlip(**GMS)
    p, a = m.block_params(None), m.block_arrays()
    s = (1e-6, 1.3e-5, 0.0, 1.0)
    # Element 0 sticks: alpha |s| - k|z| = 0.6 H_AT_WS - 0.02; element 1 slips forward: w.
    g0, g1 = _gms_switch(p, a, s, 0.01)
    assert g0 == pytest.approx(0.6 * H_AT_WS - 0.02, rel=1e-13) and g1 == 0.01
    # Element 0's switch: stick -> slip the way w goes; element 1's: slip -> stick.
    assert _gms_jump(p, a, s, -0.01, 0) == (1e-6, 1.3e-5, -1.0, 1.0)
    assert _gms_jump(p, a, s, -1e-9, 1) == (1e-6, 1.3e-5, 0.0, 0.0)
    # At w = 0 exactly an element slips the way it is loaded.
    assert _gms_jump(p, a, (-1e-6, 1.3e-5, 0.0, 0.0), 0.0, 0) == (-1e-6, 1.3e-5, -1.0, 0.0)


def test_gms_initial_modes_and_deflections():
    # z0 within each element's share of stiction; at w0 = 0.01 element 1 (k|z0| = 0.13
    # >= 0.4 |s(w0)| = 0.1214) starts slipping forward, element 0 (0.02 < 0.182) sticks.
    m = GeneralizedMaxwellSlip(**GMS, z0=(1e-6, 1.3e-5))
    assert m.block_initial(Plant(J=1.0, w0=0.01)) == (1e-6, 1.3e-5, 0.0, 1.0)
    assert m.block_initial(Plant(J=1.0, w0=0.0)) == (1e-6, 1.3e-5, 0.0, 0.0)
    # k|z0| = 2e4 x 1.7e-5 = 0.34 > alpha Fs = 0.201: no element holds more than its share.
    with pytest.raises(ParameterError, match=r"z0\[0\].*alpha Fs"):
        GeneralizedMaxwellSlip(**GMS, z0=(1.7e-5, 0.0))


def test_gms_hysteresis_loop_repeats_after_the_first_reversal():
    # x = X sin(2 pi t), X = 4 Fc/sum(k): every element slips before each turning point
    # and all stick at it (each an m_i w switch sharing the root of w). From the first
    # turning point on the loop is periodic (Maxwell-slip's Masing rules): F over the
    # second period equals F over the first after t = 0.25 s. Measured 1.4e-8 N·m (the
    # solver's tolerance); a friction_response that jumped only the located element at a
    # shared root left two elements slipping backwards through the next half-period:
    # 0.335 N·m.
    m = GeneralizedMaxwellSlip(k=(2e4, 1e4, 4e3), alpha=(0.5, 0.3, 0.2), sigma=(1e-3, 1e-3, 0.0),
                               Fc=FC, Fs=FS, ws=WS, C=20.0, Fv=FV)  # fmt: skip
    X = 4.0 * FC / 3.4e4
    t = np.linspace(0.0, 2.0, 801)
    r = friction_response(m, t, lambda s: X * 2.0 * math.pi * math.cos(2.0 * math.pi * s))
    assert np.max(np.abs(r.F[100:401] - r.F[500:801])) < 1e-6
    assert np.max(np.abs(r.F)) == pytest.approx(FS, rel=1e-5)  # |w| << ws: the peak is Fs


def test_gms_slip_with_another_stribeck_exponent():
    m = GeneralizedMaxwellSlip(**{**GMS, "delta": 1.0})
    h = 0.285 + 0.05 * math.exp(-2.0)  # |w/ws|^1 = 2 at w = -0.02
    _, (_, d1, _, _) = m.block_force(-0.02, (0.0, -1.3e-5), (0.0, -1.0))  # slips backward
    assert d1 == pytest.approx(-0.002 * (0.4 - 0.13 / h), rel=1e-12)


def test_gms_states_follow_the_instance():
    m = GeneralizedMaxwellSlip(**{**GMS, "k": (1.0,) * 5, "alpha": (0.2,) * 5, "sigma": None})
    names = [f"z_{i}" for i in range(5)] + [f"mode_{i}" for i in range(5)]
    assert [s.name for s in m.block_states()] == names
    assert [s.unit for s in m.block_states()] == ["rad"] * 5 + ["1"] * 5
    assert m.block_initial(None) == (0.0,) * 10
    # One force function for every N: the generator unrolls it for the instance's count.
    assert m.kernel.functions["force"] == "_gms_force"
    assert len(m.block_force(1e-3, (0.0,) * 5)[1]) == 10


# ---- Simscape's smooth Stribeck ------------------------------------------------------


def test_tanh_torque_matches_the_simscape_equation():
    m = SmoothStribeck(Fc=FC, Fbrk=FS, w_brk=0.01, Fv=FV)
    w = 0.005
    x = w / (0.01 * math.sqrt(2.0))  # w / w_St, w_St = w_brk sqrt(2)
    expected = (
        math.sqrt(2.0 * math.e) * 0.05 * math.exp(-(x**2)) * x
        + 0.285 * math.tanh(w / 0.001)  # w_Coul = w_brk / 10
        + 0.018 * w
    )
    assert m.block_force(w)[0] == pytest.approx(expected, rel=1e-14)
    assert float(m.force(-w)) == pytest.approx(-expected, rel=1e-14)
    # The peak at w_brk is Fbrk (+ Fv w_brk), up to 1 - tanh(10) = 4.1e-9 of Fc.
    assert float(m.force(0.01)) == pytest.approx(0.335 + 0.018 * 0.01, abs=0.285 * 4.2e-9)


# ---- asymmetric ----------------------------------------------------------------------


def test_asymmetric_levels_per_direction_and_offset_at_rest():
    m = AsymmetricCoulomb(Fc_pos=0.3, Fc_neg=0.2, Fv=0.01, F0=0.05)
    assert m.block_force(2.0)[0] == pytest.approx(0.3 + 0.02 + 0.05, rel=1e-15)
    assert m.block_force(-2.0)[0] == pytest.approx(-0.2 - 0.02 + 0.05, rel=1e-15)
    assert m.block_force(0.0)[0] == 0.05  # the offset only
    assert m.coulomb_level == 0.25  # (0.3 + 0.2) / 2


def test_asymmetric_is_the_multi_parameter_observers_regressor():
    # F = phi(w)' (Fc_pos, Fc_neg, Fv, F0) with the observer's own regressor: its
    # estimates are this model's parameters, signs included.
    m = AsymmetricCoulomb(Fc_pos=0.3, Fc_neg=0.2, Fv=0.01, F0=-0.04)
    for w in (-1.5, -1e-9, 0.0, 1e-9, 0.7):
        _, pos, neg = _regressors.py_func(w)
        phi_theta = 0.3 * pos + 0.2 * neg + 0.01 * w - 0.04
        assert float(m.force(w)) == pytest.approx(phi_theta, rel=1e-15, abs=1e-17)


# ---- validation ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("cls", "kwargs", "field"),
    [
        (Karnopp, {"Fc": 0.3, "Fs": 0.2, "dv": 1e-3}, "Fs"),
        (Karnopp, {"Fc": 0.3, "Fs": 0.4, "dv": 0.0}, "dv"),
        (Dahl, {"Fc": 0.3, "sigma0": 1e4, "alpha": 0.0}, "alpha"),
        (Dahl, {"Fc": 0.0, "sigma0": 1e4}, "Fc"),
        (ElastoPlastic, {**EP, "z_ba": 9e-6}, "z_ba"),  # >= Fc/sigma0 = 8.14e-6
        (ElastoPlastic, {**EP, "z_ba": 4e-6, "sigma1": -1.0}, "sigma1"),
        (GeneralizedMaxwellSlip, {**GMS, "alpha": (0.6, 0.5)}, "alpha"),  # sum 1.1
        (GeneralizedMaxwellSlip, {**GMS, "sigma": (0.1,)}, "sigma"),
        (GeneralizedMaxwellSlip, {**GMS, "k": (2e4, -1.0)}, "k"),
        (
            GeneralizedMaxwellSlip,
            {**GMS, "k": (1.0,) * 9, "alpha": (1 / 9,) * 9, "sigma": None},
            "k",
        ),
        (GeneralizedMaxwellSlip, {**GMS, "z0": (0.0, 0.0, 0.0)}, "z0"),
        (SmoothStribeck, {"Fc": 0.3, "Fbrk": 0.2, "w_brk": 0.01}, "Fbrk"),
        (SmoothStribeck, {"Fc": 0.3, "Fbrk": 0.4, "w_brk": -0.01}, "w_brk"),
        (AsymmetricCoulomb, {"Fc_pos": 0.3, "Fc_neg": -0.2}, "Fc_neg"),
    ],
)
def test_bad_parameters_name_the_parameter(cls, kwargs, field):
    with pytest.raises(ParameterError, match=rf"\b{field}\b"):
        cls(**kwargs)


# ---- steady state: integrate at constant w, compare with the static map ---------------


@pytest.mark.parametrize(
    "model",
    [
        Dahl(Fc=FC, sigma0=SIGMA0, alpha=1.5, Fv=FV),
        ElastoPlastic(**EP, z_ba=Z_BA),
        GeneralizedMaxwellSlip(**GMS),
        LuGre(**EP),
    ],
    ids=["dahl", "elasto-plastic", "gms", "lugre"],
)
@pytest.mark.parametrize("w", [-0.05, 0.004, 0.01, 0.3])
def test_dynamic_models_settle_on_their_static_map(model, w):
    # A slide of 0.3 rad is thousands of contact deflections (Fc/sigma0 ~ 1e-5 rad) and
    # C t = 20 N·m/s x t >> Fs for GMS: every state has settled.
    t_end = 0.3 / abs(w) if not isinstance(model, GeneralizedMaxwellSlip) else 1.0
    r = friction_response(model, np.linspace(0.0, t_end, 51), lambda t: w)
    # The static formula written out: h(w) sgn(w) + Fv w (Dahl: h = Fc).
    h = FC if isinstance(model, Dahl) else FC + (FS - FC) * math.exp(-((w / WS) ** 2))
    assert r.F[-1] == pytest.approx(math.copysign(h, w) + FV * w, rel=1e-6)
    assert float(model.force(w)) == pytest.approx(math.copysign(h, w) + FV * w, rel=1e-14)


@pytest.mark.parametrize(
    "module", ["karnopp", "dahl", "elasto_plastic", "gms", "tanh", "asymmetric", "response"]
)
def test_the_docstring_examples_hold(module):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(f"frictionlab.friction.{module}"))
    assert result.attempted > 0 and result.failed == 0
