"""Every compensator without hand-given gains (issue 16, item 5): the rules of
``frictionlab.sim.defaults``, used by ``compare``, the tuning page and the API."""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.observers.compensators import COMPENSATORS
from frictionlab.sim.comparison import comparison_scenarios
from frictionlab.sim.defaults import (
    DOB_BANDWIDTH,
    LUGRE_OBSERVER_K,
    SMOOTH_EPSILON,
    default_compensator,
    design_velocity,
    lugre_parameters,
    plant_terms,
    static_map,
)
from frictionlab.sim.paper import PAPER_LUGRE

LUGRE = fl.get_scenario("paper-lugre-62.8-none")
COULOMB = fl.get_scenario("paper-coulomb-62.8-none")


def test_every_kind_of_the_catalogue_has_a_table_on_the_lugre_plant():
    runs = comparison_scenarios(LUGRE, list(COMPENSATORS))
    assert [s.compensator.kind for s in runs] == list(COMPENSATORS)
    by_kind = {s.compensator.kind: s.compensator for s in runs}
    smooth = by_kind["adaptive-smooth"]
    # The adaptive observer's paper gains (72, 1296) and the documented layer 0.01 rad/s.
    assert (smooth.K, smooth.L, smooth.epsilon) == (72.0, 1296.0, SMOOTH_EPSILON)
    # The plant's own LuGre parameters (Table 2), k = 1e-3 1/s.
    observer = by_kind["lugre-observer"]
    assert observer.friction == PAPER_LUGRE and observer.k == LUGRE_OBSERVER_K
    assert by_kind["dob"].bandwidth == DOB_BANDWIDTH  # dt = 1e-6 s: 0.1/dt is above 5000
    # A dynamic plant: the Coulomb term alone, Gamma = L (|sgn| = 1 while moving).
    multi = by_kind["multi-parameter"]
    assert multi.terms == ("coulomb",) and multi.gamma == (1296.0,) and multi.K == 72.0


def test_adaptive_smooth_takes_the_base_adaptive_observers_gains():
    base = fl.get_scenario("paper-lugre-62.8-adaptive").with_values({"compensator.K": 50.0})
    (smooth,) = comparison_scenarios(base, ["adaptive-smooth"])
    assert (smooth.compensator.K, smooth.compensator.L) == (50.0, 1296.0)


def test_lugre_observer_on_a_plant_without_lugre_parameters_says_how_to_give_them():
    with pytest.raises(
        fl.ParameterError,
        match=r"lugre-observer: the plant's friction model "
        r"'coulomb' has no LuGre parameters.*--set lugre-observer\.friction=",
    ):
        comparison_scenarios(COULOMB, ["lugre-observer"])
    # Given whole, then one value of the nested table changed by its dotted path.
    table = {"Fc": 0.285, "Fs": 0.335, "ws": 0.01, "sigma0": 3.5e4, "sigma1": 0.1}
    (run,) = comparison_scenarios(
        COULOMB, ["lugre-observer"],
        {"lugre-observer.friction": table, "lugre-observer.friction.sigma0": 4e4},
    )  # fmt: skip
    assert run.compensator.friction.sigma0 == 4e4 and run.compensator.friction.Fs == 0.335
    # On the LuGre plant the copied model is a nested table that --set reaches.
    (run,) = comparison_scenarios(LUGRE, ["lugre-observer"], {"lugre-observer.friction.Fc": 0.3})
    assert run.compensator.friction.Fc == 0.3 and run.compensator.friction.sigma0 == 3.5e4
    with pytest.raises(fl.ParameterError, match=r"lugre-observer\.friction\.Fc: .*greater than 0"):
        comparison_scenarios(LUGRE, ["lugre-observer"], {"lugre-observer.friction.Fc": -1.0})
    with pytest.raises(fl.ParameterError, match=r"dob\.bandwidth is not a table.*whole table"):
        comparison_scenarios(LUGRE, ["dob"], {"dob.bandwidth.x": 1.0})


def test_the_friction_is_asked_through_its_declared_parameters():
    # Models with Fc, Fs, ws: the map (77) of their own values; others Coulomb at Fc.
    elasto = {"model": "elasto-plastic", "Fc": 0.2, "Fs": 0.3, "ws": 0.02, "Fv": 0.01,
              "sigma0": 1e4, "sigma1": 0.1, "z_ba": 1e-6}  # fmt: skip
    plant = LUGRE.with_values({"friction": elasto})
    assert static_map(plant.friction) == {
        "model": "stribeck", "Fc": 0.2, "Fs": 0.3, "ws": 0.02, "Fv": 0.01
    }  # fmt: skip
    # elasto-plastic declares every LuGre parameter: the observer copies them.
    assert lugre_parameters(plant.friction) == {
        "model": "lugre", "Fc": 0.2, "Fs": 0.3, "ws": 0.02, "Fv": 0.01, "sigma0": 1e4,
        "sigma1": 0.1,
    }  # fmt: skip
    dahl = LUGRE.with_values({"friction": {"model": "dahl", "Fc": 0.285, "sigma0": 3.5e4}})
    assert lugre_parameters(dahl.friction) is None
    # The terms a static plant declares: per-direction levels and viscous; Fv = 0 and
    # F0 = 0 add nothing.
    asym = fl.Scenario.from_dict({**LUGRE.model_dump(), "friction": {
        "model": "asymmetric", "Fc_pos": 0.3, "Fc_neg": 0.2, "Fv": 0.05}})  # fmt: skip
    assert plant_terms(asym.friction) == ("coulomb_positive", "coulomb_negative", "viscous")
    assert plant_terms(COULOMB.friction) == ("coulomb",)
    assert plant_terms(fl.Coulomb(Fc=0.2, Fv=0.0)) == ("coulomb",)


def test_multi_parameter_gains_follow_the_guidance_over_the_design_motion():
    from scipy import signal

    # The design motion is the loop without friction: a linear system, so scipy's lsim of
    # J s² theta = PID (behind the pre-filter (73)): theta/r = Ki / (J s³ + Kd s² + Kp s + Ki)
    # is an independent reference for the engine's run.
    base = COULOMB.with_settings(t_end=2.0, dt=1e-5)
    t, w = design_velocity(base)
    pid = base.controller.resolve(base.plant.J)
    system = signal.lti([pid.Ki, 0.0], [base.plant.J, pid.Kd, pid.Kp, pid.Ki])
    _, w_lsim, _ = signal.lsim(system, base.reference(t), t)
    assert w == pytest.approx(w_lsim, abs=1e-3 * np.abs(w_lsim).max())
    # Gamma_i = L / max(phi_i²): L for the levels, L / max(w²) for viscous.
    plant = base.with_values({"friction.Fv": 0.05})
    table = default_compensator("multi-parameter", plant)
    assert table["terms"] == ["coulomb", "viscous"]
    assert table["gamma"] == pytest.approx([1296.0, 1296.0 / np.max(w_lsim**2)], rel=1e-3)
    # Terms given: the gains follow them; gains given: not derived.
    given = default_compensator("multi-parameter", plant, {"terms": ["coulomb", "offset"]})
    assert given["gamma"] == [1296.0, 1296.0]
    assert "gamma" not in default_compensator("multi-parameter", plant, {"gamma": [1.0]})
    # A reference that never moves the axis gives the viscous gain no value: a clear error.
    still = plant.with_values({"reference.amplitude": 0.0})
    with pytest.raises(fl.ParameterError, match=r"never moves the axis.*--set multi-parameter"):
        default_compensator("multi-parameter", still)


def test_dob_bandwidth_keeps_ten_steps_per_time_constant():
    # dt = 1e-4 s: 0.1 / dt = 1000 rad/s, below the measured 5000.
    coarse = COULOMB.with_settings(t_end=0.1, dt=1e-4)
    assert default_compensator("dob", coarse)["bandwidth"] == pytest.approx(1000.0)
