"""``Scenario.with_values``: any parameter changed by its TOML path, validated as a file is."""

import pytest

import frictionlab as fl
from frictionlab import ParameterError

BASE = "paper-lugre-62.8-adaptive"


@pytest.fixture(scope="module")
def scenario():
    return fl.get_scenario(BASE)


def test_values_are_set_at_their_paths(scenario):
    changed = scenario.with_values(
        {"plant.J": 2e-3, "compensator.K": 50.0, "settings.t_end": 5.0, "name": "swept"}
    )
    assert changed.plant.J == 2e-3
    assert changed.compensator.K == 50.0 and changed.compensator.L == scenario.compensator.L
    assert changed.settings.t_end == 5.0 and changed.settings.dt == scenario.settings.dt
    assert changed.name == "swept"
    # The original is untouched (immutable), and the rest of the copy equals it.
    assert scenario.plant.J == 3.8623e-4
    assert changed.friction == scenario.friction
    # The derived quantities follow the new values: Fc/J with J = 2e-3 (Table 2 Fc = 0.285).
    assert changed.coulomb_target == pytest.approx(0.285 / 2e-3, rel=1e-15)


def test_a_whole_table_may_be_replaced(scenario):
    changed = scenario.with_values({"friction": {"model": "coulomb", "Fc": 0.3}})
    assert isinstance(changed.friction, fl.Coulomb) and changed.friction.Fc == 0.3


@pytest.mark.parametrize(
    ("values", "message"),
    [
        # A range error names the path and the range, as a scenario file's does.
        ({"plant.J": -1.0}, "with_values: plant.J: Input should be greater than 0 (got -1.0)"),
        (
            {"compensator.K": 0.0},
            "with_values: compensator.adaptive.K: Input should be greater than 0 (got 0.0)",
        ),
        ({"settings.dt": 30.0}, "with_values: settings: dt (30.0 s) must be <= t_end"),
        ({"plant.J": "2e-3"}, "with_values: plant.J: must be a number, not a string"),
        ({"plant.J": float("nan")}, "with_values: plant.J: must be a finite number"),
        # Unknown keys: at the end of the path and in its middle, with the allowed keys.
        ({"plant.mass": 1.0}, "plant.mass: unknown parameter; allowed: J, theta0, w0"),
        ({"plnt.J": 1.0}, "with_values: plnt: unknown parameter; allowed: name, description,"),
        ({"plant.J.value": 1.0}, "with_values: plant.J is a value, not a table"),
        ({"plant..J": 1.0}, "'plant..J' is not a dotted path"),
    ],
)
def test_bad_values_are_refused_naming_the_path(scenario, values, message):
    with pytest.raises(ParameterError) as info:
        scenario.with_values(values)
    assert message in str(info.value)


def test_the_result_simulates_like_a_scenario_built_directly(scenario):
    # with_values and building the objects by hand give the same closed loop, to the bit.
    by_path = scenario.with_values({"compensator.K": 50.0, "settings.t_end": 0.05})
    by_hand = fl.Scenario(
        name=scenario.name,
        plant=scenario.plant,
        friction=scenario.friction,
        controller=scenario.controller,
        compensator=fl.AdaptiveObserver(**{**scenario.compensator.model_dump(), "K": 50.0}),
        reference=scenario.reference,
        settings=fl.SimulationSettings(**{**scenario.settings.model_dump(), "t_end": 0.05}),
    )
    a, b = fl.simulate(by_path), fl.simulate(by_hand)
    assert a.metrics == b.metrics


@pytest.mark.parametrize("values", [["plant.J", 2e-3], ("plant.J",), "plant.J=2e-3"])
def test_values_that_are_not_a_mapping_are_refused(values):
    # Issue 20: a list raised AttributeError ('list' object has no attribute 'items').
    scenario = fl.get_scenario("paper-coulomb-62.8-adaptive")
    with pytest.raises(ParameterError, match=r"with_values: values must be a mapping of dotted "
                                             r"paths to values"):  # fmt: skip
        scenario.with_values(values)
