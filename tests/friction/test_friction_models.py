"""Friction models: formulas, validation, and the physics (hypothesis)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frictionlab import FRICTION_MODELS, Coulomb, LuGre, ParameterError, StribeckViscous

TABLE_2 = {"Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018, "sigma0": 3.5e4, "sigma1": 0.1}


def test_registry_lists_models_and_refuses_duplicates():
    assert FRICTION_MODELS.names()[:3] == ["coulomb", "stribeck", "lugre"]
    assert "coulomb-stick" in FRICTION_MODELS
    assert {"karnopp", "dahl", "elasto-plastic", "gms", "tanh", "asymmetric"} <= set(
        FRICTION_MODELS.names()
    )
    with pytest.raises(ValueError, match="already registered"):
        FRICTION_MODELS.add("lugre", LuGre)
    with pytest.raises(KeyError, match="known: asymmetric, coulomb"):  # sorted names
        FRICTION_MODELS.get("no-such-model")


def test_coulomb_force_and_sign_at_zero():
    model = Coulomb(Fc=0.285, Fv=0.01)
    np.testing.assert_allclose(model.force([-2.0, 0.0, 3.0]), [-0.305, 0.0, 0.315])


def test_static_map_77():
    model = StribeckViscous(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018)
    w = 0.01
    expected = (0.285 + 0.05 * math.exp(-1.0)) + 0.018 * w  # (77) at w = ws
    assert model.force(w) == pytest.approx(expected, rel=1e-15)
    assert model.force(-w) == pytest.approx(-expected, rel=1e-15)


def test_lugre_steady_state_is_the_static_map():
    model = LuGre(**TABLE_2)
    for w in (-0.5, -0.01, 0.003, 0.2):
        z_ss = float(model.stribeck_curve(w)) * np.sign(w) / model.sigma0  # z' = 0 in (74)
        assert model.bristle_rate(w, z_ss) == pytest.approx(0.0, abs=1e-15)
        assert model.dynamic_force(w, z_ss) == pytest.approx(float(model.force(w)), rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"Fc": -0.1}, "Fc"),
        ({"Fc": float("nan")}, "Fc"),
        ({"Fs": 0.2}, "Fs"),  # Fs < Fc
        ({"ws": 0.0}, "ws"),
        ({"sigma0": -1.0}, "sigma0"),
        ({"Fv": float("inf")}, "Fv"),
    ],
)
def test_bad_parameters_name_the_field(kwargs, field):
    with pytest.raises(ParameterError, match=field):
        LuGre(**{**TABLE_2, **kwargs})


def test_unknown_parameter_is_an_error():
    with pytest.raises(ParameterError, match="Fcc: unknown parameter"):
        Coulomb(Fcc=0.3)


def test_block_friction_matches_model_formulas():
    static = {k: v for k, v in TABLE_2.items() if not k.startswith("sigma")}
    models = [Coulomb(Fc=0.285, Fv=0.018), StribeckViscous(**static), LuGre(**TABLE_2)]
    rng = np.random.default_rng(3)
    for model in models:
        for w, z in zip(rng.normal(0, 0.05, 50), rng.normal(0, 5e-6, 50), strict=True):
            if isinstance(model, LuGre):
                F, (dz,) = model.dynamics(w, (z,))
                assert F == pytest.approx(model.dynamic_force(w, z), rel=1e-12, abs=1e-15)
                assert dz == pytest.approx(model.bristle_rate(w, z), rel=1e-12, abs=1e-15)
            else:
                F, ds = model.dynamics(w)
                assert F == pytest.approx(float(model.force(w)), rel=1e-12)
                assert ds == ()


@given(
    w=st.floats(-100, 100),
    Fc=st.floats(0, 10),
    extra=st.floats(0, 10),
    ws=st.floats(1e-4, 10),
    Fv=st.floats(0, 1),
)
def test_static_friction_dissipates_energy(w, Fc, extra, ws, Fv):
    model = StribeckViscous(Fc=Fc, Fs=Fc + extra, ws=ws, Fv=Fv)
    assert float(model.force(w)) * w >= 0.0  # power F·w taken from the motion


@settings(max_examples=15, deadline=None)
@given(
    amplitude=st.floats(1e-4, 0.05),
    wn=st.floats(20.0, 400.0),
    z0_fraction=st.floats(-1, 1),
)
def test_lugre_bristle_state_stays_bounded_in_closed_loop(amplitude, wn, z0_fraction):
    # Canudas de Wit et al. (1995): |z(0)| <= Fs/sigma0 implies |z(t)| <= Fs/sigma0.
    import frictionlab as fl

    bound = TABLE_2["Fs"] / TABLE_2["sigma0"]
    scenario = fl.Scenario(
        plant=fl.Plant(J=3.8623e-4),
        friction=LuGre(**TABLE_2, z0=z0_fraction * bound),
        controller=fl.ITAEPID(wn=wn),
        compensator=fl.AdaptiveObserver(K=72.0, L=1296.0),
        reference=fl.SquareWave(amplitude=amplitude, frequency=20.0),
        settings=fl.SimulationSettings(t_end=0.06, dt=1e-6, output_rate=1e5),
    )
    z = fl.simulate(scenario)["z"]
    # 1e-9 relative: RK4's local error near the bound at dt = 1 us.
    assert np.max(np.abs(z)) <= bound * (1 + 1e-9)


def test_lugre_run_beyond_rk4_stability_is_refused():
    # At 0.5 rad and 20 Hz the axis reaches ~20 rad/s: sigma0|w|/h = 2.5e6 1/s, so
    # dt = 1e-6 s puts the bristle mode at the edge of RK4's stability (2.785).
    import frictionlab as fl

    scenario = fl.Scenario(
        plant=fl.Plant(J=3.8623e-4),
        friction=LuGre(**TABLE_2),
        controller=fl.ITAEPID(wn=85.0),
        reference=fl.SquareWave(amplitude=0.5, frequency=20.0),
        settings=fl.SimulationSettings(t_end=0.06, dt=1e-6),
    )
    with pytest.raises(fl.SimulationError, match=r"Use dt <= "):
        fl.simulate(scenario)
    fl.simulate(scenario, dt=2.5e-7)  # the suggested step passes
