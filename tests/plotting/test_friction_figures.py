"""Figures of the friction catalogue (issue 8, item 2): one panel per model, the
steady-state map and the sweep drawn from the model itself, pre-sliding loops closed."""

import numpy as np
import pytest

from frictionlab import ParameterError
from frictionlab.friction import Coulomb, Dahl, GeneralizedMaxwellSlip, Karnopp, SmoothStribeck
from frictionlab.plotting import force_velocity_figure, plot_friction_models, presliding_figure

DAHL = Dahl(Fc=0.285, sigma0=3.5e4)
GMS = GeneralizedMaxwellSlip(k=(2e4, 1e4), alpha=(0.6, 0.4), Fc=0.285, Fs=0.335, ws=0.01, C=20.0)
TANH = SmoothStribeck(Fc=0.285, Fbrk=0.335, w_brk=0.01)
KARNOPP = Karnopp(Fc=0.285, Fs=0.335, dv=2e-3)


def test_force_velocity_draws_each_models_own_map_and_a_sweep_for_dynamic_ones():
    fig = force_velocity_figure({"Dahl": DAHL, "tanh": TANH}, samples=101)
    dahl_ax, tanh_ax = [ax for ax in fig.axes if ax.get_visible()]
    map_line, sweep = dahl_ax.get_lines()[:2]
    w = np.asarray(map_line.get_xdata())
    np.testing.assert_array_equal(map_line.get_ydata(), 0.285 * np.sign(w))  # Fc sgn(w)
    # The sweep ends at -w_max after a slide from +w_max: on the map's -Fc (to 1e-6).
    assert sweep.get_ydata()[-1] == pytest.approx(-0.285, rel=1e-6)
    assert len(tanh_ax.get_lines()) == 1 + 2  # the map and the two zero axes, no sweep


def test_presliding_small_loops_are_the_spring_and_large_ones_reach_stiction():
    fig = presliding_figure({"GMS": GMS}, sizes=(0.5, 4.0), samples=201)
    small, large = fig.axes[0].get_lines()
    # Amplitude 0.5 Fc/sum(k) = 4.75 µrad: every element sticks, the loop is the spring
    # line F = sum(k) x, |F| <= Fc / 2.
    x, F = np.asarray(small.get_xdata()) * 1e-6, np.asarray(small.get_ydata())
    np.testing.assert_allclose(F, 3e4 * x, rtol=1e-6, atol=1e-9)
    # Amplitude 4 Fc/sum(k): every element slides; the level is the stiction |s(0)| = Fs,
    # to 0.3 %: an element passes its limit by up to one integrator step (k w dt) before
    # its slip law pulls it back, slowly (at the rate C/|s| = 60 /s); measured 0.19 %.
    assert np.max(np.abs(large.get_ydata())) == pytest.approx(0.335, rel=3e-3)


def test_presliding_refuses_a_model_without_states():
    with pytest.raises(ParameterError, match="Karnopp"):
        presliding_figure({"Karnopp": KARNOPP})


def test_both_figures_are_saved_for_a_catalogue(tmp_path):
    paths = plot_friction_models({"Karnopp": KARNOPP, "Dahl": DAHL}, tmp_path)
    assert sorted(p.name for p in paths) == [
        "friction_force_velocity.png",
        "friction_force_velocity.svg",
        "friction_presliding.png",
        "friction_presliding.svg",
    ]
    assert all(p.stat().st_size > 0 for p in paths)


class _BandedCoulomb(Coulomb):
    """Not Karnopp: a Coulomb model that declares a stick band and a pre-sliding range."""

    def stick_band(self):
        return (2e-3, 0.335)

    def presliding_range(self):
        return 1e-5


def test_the_figures_read_the_models_declarations_not_their_types():
    # Issue 16, item 6: the shaded band and the pre-sliding refusal follow what a model
    # declares (stick_band, presliding_range), so a declared band is shaded whatever the
    # class, and Karnopp's own declaration gives its band.
    for model in (KARNOPP, _BandedCoulomb(Fc=0.285)):
        fig = force_velocity_figure({"m": model}, samples=101)
        (ax,) = [a for a in fig.axes if a.get_visible()]
        (band,) = ax.collections  # the fill_between of the band
        ys = band.get_paths()[0].vertices[:, 1]
        assert ys.max() == pytest.approx(0.335) and ys.min() == pytest.approx(-0.335)
    (ax,) = [a for a in force_velocity_figure({"m": DAHL}, samples=101).axes if a.get_visible()]
    assert not ax.collections  # Dahl declares no band
    assert KARNOPP.presliding_range() is None and GMS.presliding_range() == 0.285 / 3e4
