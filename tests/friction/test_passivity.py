"""Passivity of every dynamic friction model (issue 8, item 2): started relaxed and
driven round a closed velocity cycle, the friction takes energy, never gives it,
``∫ F w dt >= 0`` (to the integrator's tolerance), for any amplitude and frequency."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frictionlab.friction import (
    Dahl,
    ElastoPlastic,
    GeneralizedMaxwellSlip,
    LuGre,
    friction_response,
)

# Table 2 of the paper for the levels and the bristle stiffness.
MODELS = {
    "dahl": Dahl(Fc=0.285, sigma0=3.5e4, alpha=1.0, Fv=0.018),
    "dahl-ductile": Dahl(Fc=0.285, sigma0=3.5e4, alpha=2.0),
    # sigma1 |w| <= 4 h(w) (the passivity condition, model docstring) up to |w| = 11 rad/s.
    "elasto-plastic": ElastoPlastic(
        Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1, z_ba=4e-6
    ),
    # LuGre: the same sufficient condition sigma1 |w| <= 4 h(w) (storage sigma0 z²/2).
    "lugre": LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1),
    "gms": GeneralizedMaxwellSlip(
        k=(2e4, 1e4, 4e3),
        alpha=(0.5, 0.3, 0.2),
        sigma=(1e-3, 1e-3, 0.0),
        Fc=0.285,
        Fs=0.335,
        ws=0.01,
        C=20.0,
        Fv=0.018,
    ),  # fmt: skip
}


def _cycle_energy(model, amplitude, frequency):
    """``∫ F w dt`` over one period of ``w = A sin(2 pi f t)`` from the relaxed state."""
    period = 1.0 / frequency
    # GMS's element modes jump at located events (friction_response restarts there), so
    # every model takes the default stiff method and tolerances.
    r = friction_response(
        model,
        np.linspace(0.0, period, 401),
        lambda t: amplitude * math.sin(2.0 * math.pi * frequency * t),
    )
    path = 2.0 * amplitude / (math.pi * frequency)  # ∫|w| dt over the period
    return r, path


def _check_cycle(name, amplitude, frequency):
    r, path = _cycle_energy(MODELS[name], amplitude, frequency)
    assert abs(r.x[-1]) <= 1e-6 * path  # the cycle is closed: back where it started
    # Tolerance: a millionth of the largest friction work Fs x path.
    assert r.energy[-1] >= -1e-6 * 0.335 * path
    assert r.energy[-1] > 0.0 or amplitude < 1e-3  # and beyond pre-sliding it dissipates


@pytest.mark.parametrize("name", ["dahl", "dahl-ductile", "elasto-plastic", "lugre"])
@settings(max_examples=15, deadline=None)
@given(
    amplitude=st.floats(min_value=1e-4, max_value=0.3),
    frequency=st.floats(min_value=2.0, max_value=20.0),
)
def test_friction_takes_energy_over_a_closed_cycle(name, amplitude, frequency):
    _check_cycle(name, amplitude, frequency)


# GMS (its element modes jumping at located events) as the others, up to 0.1 rad.
@settings(max_examples=15, deadline=None)
@given(
    amplitude=st.floats(min_value=1e-4, max_value=0.1),
    frequency=st.floats(min_value=2.0, max_value=20.0),
)
def test_gms_takes_energy_over_a_closed_cycle(amplitude, frequency):
    _check_cycle("gms", amplitude, frequency)
