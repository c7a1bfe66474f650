"""The tuning page's form without a browser: values -> scenario, errors, exports."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
import tomli_w

import frictionlab as fl
from frictionlab.app.form import (
    DEFAULTS,
    INTERACTIVE_DT,
    check_form,
    scenario_table,
    scenario_toml,
    trace_csv,
)


def _form(**changes: object) -> dict[str, object]:
    values = dict(DEFAULTS)
    values.update(changes)
    return values


def test_the_defaults_are_the_papers_lugre_case():
    scenario = check_form(DEFAULTS).scenario
    paper = fl.get_scenario("paper-lugre-62.8-adaptive")  # section 4, Table 2
    for part in ("plant", "friction", "controller", "compensator", "reference"):
        assert getattr(scenario, part) == getattr(paper, part), part
    assert scenario.settings.dt == INTERACTIVE_DT == 1e-5
    assert scenario.settings.t_end == 20.0


@pytest.mark.parametrize(
    ("case", "mode"),
    [("lugre-62.8", "fixed"), ("lugre-62.8", "friedland-park"), ("coulomb-62.8", "fixed")],
)
def test_the_compensation_modes_are_the_papers(case, mode):
    # The paper's Coulomb plant has Fv = 0 (Coulomb(Fc=0.285)), so the form's Fv is set so.
    changes = {"compensator": mode}
    if case.startswith("coulomb"):
        changes.update(friction_model="coulomb", Fv=0.0)
    scenario = check_form(_form(**changes)).scenario
    paper = fl.paper_scenario(case, mode)
    assert scenario.compensator == paper.compensator
    assert scenario.friction == paper.friction


def test_gains_from_damping_and_natural_frequency_follow_62_63():
    # (62)-(63): L = wn^2, K = 2 zeta wn; zeta = 0.5, wn = 40 -> K = 40, L = 1600.
    scenario = check_form(_form(gains_by="ζ, ωn", zeta=0.5, observer_wn=40.0)).scenario
    assert scenario.compensator == fl.AdaptiveObserver(K=40.0, L=1600.0)


@pytest.mark.parametrize(
    ("control", "value", "key"),
    [
        ("K", -72.0, "compensator.adaptive.K"),
        ("L", 0.0, "compensator.adaptive.L"),
        ("J", 0.0, "plant.J"),
        ("Fc", -0.1, "friction.lugre.Fc"),
        ("sigma0", 0.0, "friction.lugre.sigma0"),
        ("pid_wn", -1.0, "controller.itae.wn"),
        ("amplitude", -0.02, "reference.square.amplitude"),
        ("dt", 0.0, "settings.dt"),
        ("K", None, "compensator.adaptive.K"),  # an emptied box
    ],
)
def test_a_bad_value_gets_the_scenario_files_message_at_its_control(tmp_path, control, value, key):
    check = check_form(_form(**{control: value}))
    assert check.scenario is None
    assert list(check.errors) == [control]
    assert check.errors[control].startswith(f"{key}: ")
    if value is None:
        return  # TOML has no null; a file cannot hold this value
    path = tmp_path / "bad.toml"
    path.write_text(tomli_w.dumps(scenario_table(_form(**{control: value}))), encoding="utf-8")
    with pytest.raises(fl.ParameterError) as from_file:
        fl.load_scenario(path)
    assert str(from_file.value) == f"{path}: {check.errors[control]}"


def test_errors_of_a_whole_table_land_on_a_control():
    # Fs < Fc is an error of the friction table (the model validator), shown at Fs.
    assert "Fs" in check_form(_form(Fs=0.1)).errors
    # t_end that is no whole number of steps: an error of [settings], shown at t_end.
    assert "whole number of steps" in check_form(_form(t_end=1.000003)).errors["t_end"]
    # Two wrong controls: two messages, each at its control.
    assert set(check_form(_form(K=-1.0, J=-1.0)).errors) == {"K", "J"}
    # zeta outside the design's range: the design's message, at zeta.
    errors = check_form(_form(gains_by="ζ, ωn", zeta=0.0)).errors
    assert errors["zeta"].startswith("compensator: zeta must be a finite number in")


def test_a_run_too_long_for_the_page_is_refused_before_simulating():
    # 20 s at 1 us is 2e7 steps, the most (MAX_PAGE_STEPS); 21 s is 2.1e7 steps.
    assert check_form(_form(dt=1e-6)).scenario is not None
    check = check_form(_form(dt=1e-6, t_end=21.0))
    assert check.scenario is None
    assert check.errors["t_end"].startswith("settings: t_end / dt = 2.1e+07 RK4 steps")


def test_the_exported_toml_is_the_simulated_scenario(tmp_path):
    check = check_form(_form(K=50.0, friction_model="stribeck", compensator="adaptive"))
    text = scenario_toml(check.table)
    assert tomllib.loads(text) == check.table
    path = tmp_path / "exported.toml"
    path.write_text(text, encoding="utf-8")
    assert fl.load_scenario(path) == check.scenario


def test_the_csv_export_is_simulates_trace_csv(tmp_path):
    scenario = check_form(_form(t_end=0.5)).scenario
    result = fl.simulate(scenario)
    written = fl.io.save_result(result, tmp_path / "trace.csv").read_bytes()
    assert trace_csv(result) == written
    header, first = written.decode().splitlines()[:2]
    assert header.split(",") == list(result.series)
    np.testing.assert_allclose([float(x) for x in first.split(",")][0], 0.0)


def test_the_form_lists_the_whole_catalogue_from_the_registries():
    from frictionlab.app.form import COMPENSATOR_FIELDS, FRICTION_FIELDS
    from frictionlab.friction import FRICTION_MODELS
    from frictionlab.observers import COMPENSATORS

    assert list(FRICTION_FIELDS) == list(FRICTION_MODELS)
    assert list(COMPENSATOR_FIELDS) == list(COMPENSATORS)
    # More than the paper's three models and four compensators (issue 20, item 7).
    assert {"dahl", "gms", "karnopp"} <= set(FRICTION_FIELDS)
    assert {"adaptive-smooth", "dob", "lugre-observer", "multi-parameter"} <= set(
        COMPENSATOR_FIELDS
    )


def test_every_model_with_every_compensator_validates_from_the_starting_values():
    from frictionlab.app.form import COMPENSATOR_FIELDS, FRICTION_FIELDS

    for model in FRICTION_FIELDS:
        for kind in COMPENSATOR_FIELDS:
            check = check_form(_form(friction_model=model, compensator=kind))
            assert check.scenario is not None, (model, kind, check.errors)
            assert check.scenario.friction.model == model
            assert check.scenario.compensator.kind == kind
            assert tomllib.loads(scenario_toml(check.table)) == check.table


def test_the_catalogue_controls_reach_the_scenario():
    # Dahl's alpha, Karnopp's dv: the controls named by the parameter.
    assert check_form(_form(friction_model="dahl", alpha=2.0)).scenario.friction.alpha == 2.0
    assert check_form(_form(friction_model="karnopp", dv=5e-4)).scenario.friction.dv == 5e-4
    # A list typed as text: GMS's stiffnesses, the multi-parameter observer's terms.
    gms = check_form(_form(friction_model="gms", gms_k="3e4, 1e4")).scenario.friction
    assert gms.k == (3e4, 1e4)
    mp = check_form(
        _form(
            compensator="multi-parameter",
            multi_parameter_terms="coulomb, viscous",
            multi_parameter_gamma="1296, 5184",
        )  # fmt: skip
    ).scenario.compensator
    assert (mp.terms, mp.gamma) == (("coulomb", "viscous"), (1296.0, 5184.0))
    # A choice keeps its type: the exported TOML says order = 1, not 1.0.
    check = check_form(_form(compensator="dob", dob_order=1))
    assert (
        check.table["compensator"]["order"] == 1
        and type(check.table["compensator"]["order"]) is int
    )
    # The LuGre observer's model of the plant is the friction controls' LuGre.
    observer = check_form(_form(compensator="lugre-observer")).scenario.compensator
    assert observer.friction == fl.get_scenario("paper-lugre-62.8-adaptive").friction


@pytest.mark.parametrize(
    ("changes", "control"),
    [
        ({"friction_model": "gms", "gms_k": "2e4, -1"}, "gms_k"),  # an item of the list
        ({"friction_model": "karnopp", "dv": 0.0}, "dv"),
        (
            {"compensator": "adaptive-smooth", "adaptive_smooth_epsilon": -1.0},
            "adaptive_smooth_epsilon",
        ),  # fmt: skip
        ({"compensator": "lugre-observer", "sigma0": -1.0}, "sigma0"),  # plant and model
    ],
)
def test_a_bad_catalogue_value_lands_at_its_control(changes, control):
    check = check_form(_form(**changes))
    assert check.scenario is None
    assert control in check.errors, check.errors


def test_each_block_shows_its_own_parameters():
    from frictionlab.app.form import (
        COMPENSATOR_FIELDS,
        FRICTION_CONTROLS,
        FRICTION_FIELDS,
        shown_controls,
    )

    for model, fields in FRICTION_FIELDS.items():
        shown = shown_controls(_form(friction_model=model))
        assert {c for c in FRICTION_CONTROLS if shown[c]} == set(fields.values()), model
    shown = shown_controls(_form(compensator="adaptive-smooth"))
    assert all(shown[c] for c in ("K", "L", "gains_by", "adaptive_smooth_epsilon"))
    assert not shown["dob_bandwidth"] and not shown["fp_k"] and not shown["fixed_Fc"]
    shown = shown_controls(_form(compensator="dob"))
    assert all(shown[c] for c in COMPENSATOR_FIELDS["dob"].values())
    assert not any(shown[c] for c in ("K", "L", "gains_by", "zeta"))
    # The observer's gains from ζ and ωn (62)-(63) for any compensator with K and L.
    shown = shown_controls(_form(compensator="adaptive-smooth", gains_by="ζ, ωn"))
    assert shown["zeta"] and shown["observer_wn"] and not shown["K"] and not shown["L"]
    # multi-parameter has K but no L: K itself, no design from ζ, ωn.
    shown = shown_controls(_form(compensator="multi-parameter", gains_by="ζ, ωn"))
    assert shown["K"] and not shown["gains_by"] and not shown["zeta"]


def test_the_integrator_and_its_tolerances_reach_the_scenario():
    from frictionlab.app.form import shown_controls

    check = check_form(_form(integrator="dopri5", rtol=1e-6, atol=1e-10, t_end=1.0))
    settings = check.scenario.settings
    assert (settings.integrator, settings.rtol, settings.atol) == ("dopri5", 1e-6, 1e-10)
    shown = shown_controls(_form(integrator="dopri5"))
    assert shown["rtol"] and shown["atol"] and not shown["dt"]
    shown = shown_controls(DEFAULTS)
    assert shown["dt"] and not shown["rtol"] and not shown["atol"]
    # A tolerance out of range lands at its control, with the settings' message.
    check = check_form(_form(integrator="dopri5", rtol=1.0))
    assert check.scenario is None and "rtol" in check.errors, check.errors


def test_the_compensators_start_from_the_shared_defaults():
    from frictionlab.app.form import COMPENSATOR_FIELDS
    from frictionlab.sim.defaults import default_compensator

    start = fl.get_scenario("paper-lugre-62.8-none").with_settings(dt=INTERACTIVE_DT)
    for kind in ("adaptive-smooth", "dob", "multi-parameter"):
        compensator = check_form(_form(compensator=kind)).scenario.compensator
        table = default_compensator(kind, start)
        for name in COMPENSATOR_FIELDS[kind]:
            if name in table:
                value = getattr(compensator, name)
                value = list(value) if isinstance(value, tuple) else value
                assert value == table[name], (kind, name)


def test_the_lugre_observer_copies_the_plants_lugre_parameters_or_shows_its_own():
    from frictionlab.app.form import shown_controls

    # An elasto-plastic plant declares every LuGre parameter: the observer copies them.
    check = check_form(_form(friction_model="elasto-plastic", compensator="lugre-observer",
                             Fc=0.2, sigma0=2e4))  # fmt: skip
    observer = check.scenario.compensator.friction
    assert (observer.Fc, observer.sigma0) == (0.2, 2e4)
    # A Coulomb plant has none: the observer's model is the LuGre controls, shown.
    values = _form(friction_model="coulomb", compensator="lugre-observer")
    shown = shown_controls(values)
    assert all(shown[c] for c in ("Fs", "ws", "sigma0", "sigma1"))
    assert check_form(values).scenario.compensator.friction.sigma0 == 3.5e4
