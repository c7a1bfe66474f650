"""Bad inputs give a clear error naming the parameter and its allowed range."""

import pytest

import frictionlab as fl

NAN = float("nan")


@pytest.mark.parametrize(
    ("build", "pattern"),
    [
        (lambda: fl.Plant(J=0.0), r"Plant\.J: Input should be greater than 0"),
        (lambda: fl.Plant(J=-1e-4), r"Plant\.J: Input should be greater than 0"),
        (lambda: fl.AdaptiveObserver(K=0.0, L=1296.0), r"AdaptiveObserver\.K: .*greater than 0"),
        (lambda: fl.AdaptiveObserver(K=72.0, L=-1.0), r"AdaptiveObserver\.L: .*greater than 0"),
        (lambda: fl.SimulationSettings(dt=0.0), r"SimulationSettings\.dt: .*greater than 0"),
        (lambda: fl.SimulationSettings(dt=-1e-6), r"SimulationSettings\.dt"),
        (lambda: fl.SimulationSettings(dt=2.0, t_end=1.0), r"dt \(2\.0 s\) must be <= t_end"),
        (lambda: fl.Coulomb(Fc=-0.1), r"Coulomb\.Fc: .*greater than or equal to 0"),
        (lambda: fl.StribeckViscous(Fc=0.3, Fs=0.2, ws=0.01), r"Fs .* must be >= Fc"),
        (lambda: fl.LuGre(Fc=0.3, Fs=0.2, ws=0.01, sigma0=1.0, sigma1=0.1), r"must be >= Fc"),
        (lambda: fl.Plant(J=NAN), r"Plant\.J: must be a finite number"),
        (lambda: fl.AdaptiveObserver(K=NAN, L=1.0), r"AdaptiveObserver\.K: must be a finite"),
        (lambda: fl.SquareWave(amplitude=NAN, frequency=0.1), r"amplitude: must be a finite"),
        (lambda: fl.SimulationSettings(t_end=NAN), r"t_end: must be a finite"),
        (
            lambda: fl.FriedlandPark(k=1.0, mu=0.5),
            r"FriedlandPark\.mu: .*greater than or equal to 1",
        ),
        (lambda: fl.PID(Kp=1.0, Ki=NAN, Kd=1.0), r"PID\.Ki: must be a finite"),
        (
            lambda: fl.AdaptiveObserver(K=72.0, L=1296.0, gain=3.0),
            # every field, the base Compensator's sample_time (docs/sampled-control.md) first
            r"gain: unknown parameter; allowed: sample_time, kind, K, L, w_hat0, a_c_hat0, J ",
        ),
        (lambda: fl.Plant(J="heavy"), r"Plant\.J: must be a number, not a string"),
        # Pydantic would convert these quietly; a parameter file with them is a mistake.
        (lambda: fl.Plant(J="1e-3"), r"Plant\.J: must be a number, not a string"),
        (lambda: fl.Plant(J=True), r"Plant\.J: must be a number, not a boolean"),
        (lambda: fl.PID(Kp=1.0, Ki=1.0, Kd=1.0, prefilter=1), r"prefilter: must be true or false"),
        (lambda: fl.PID(Kp=1.0, Ki=1.0, Kd=1.0, prefilter="no"), r"must be true or false"),
        (
            lambda: fl.Sampled(t=(0.0, 1.0), r=(0.0, "0.1")),
            r"Sampled\.r: must be a number, not a string",
        ),
    ],
)
def test_bad_input_is_a_clear_error(build, pattern):
    with pytest.raises(fl.ParameterError, match=pattern):
        build()


def test_every_wrongly_typed_field_is_reported_at_once():
    import numpy as np

    with pytest.raises(fl.ParameterError) as info:
        fl.PID(Kp="20", Ki=1.0, Kd=True, prefilter=0)
    assert str(info.value) == (
        "PID.Kp: must be a number, not a string (got '20'); "
        "PID.Kd: must be a number, not a boolean (got True); "
        "PID.prefilter: must be true or false, not an int (got 0)"
    )
    # A boolean numpy array is not a list of numbers either.
    with pytest.raises(fl.ParameterError, match=r"Sampled\.r: must be numbers, not bool"):
        fl.Sampled(t=np.array([0.0, 1.0]), r=np.array([True, False]))


def test_scenario_error_without_a_field_has_no_empty_location():
    data = fl.get_scenario("paper-lugre-62.8-adaptive").model_dump()
    data["controller"] = {"kind": "itae", "wn": 1e200}
    with pytest.raises(fl.ParameterError) as info:
        fl.Scenario.from_dict(data, source="x.toml")
    assert str(info.value).startswith("x.toml: controller: the gains derived")


def test_numbers_of_any_real_type_are_accepted():
    import numpy as np

    assert fl.Plant(J=1).J == 1.0
    assert fl.Plant(J=np.int64(2)).J == 2.0
    assert fl.Plant(J=np.float32(0.5)).J == 0.5
    assert fl.PID(Kp=1.0, Ki=1.0, Kd=1.0, prefilter=np.bool_(False)).prefilter is False


def test_parameter_error_is_a_value_error():
    assert issubclass(fl.ParameterError, ValueError)


def test_unknown_scenario_name_lists_the_known_ones():
    with pytest.raises(KeyError, match=r"unknown scenario 'paper-lugre'.*paper-coulomb-62\.8-none"):
        fl.get_scenario("paper-lugre")


def test_override_with_bad_dt_is_refused():
    scenario = fl.get_scenario("paper-lugre-62.8-adaptive")
    with pytest.raises(fl.ParameterError, match="dt"):
        fl.simulate(scenario, dt=-1.0)
    with pytest.raises(fl.ParameterError, match=r"must be <= t_end"):
        fl.simulate(scenario, dt=1.0, t_end=0.5)


def test_parameters_are_immutable():
    plant = fl.Plant(J=1e-3)
    with pytest.raises(Exception, match="frozen"):
        plant.J = 2e-3


def test_diverging_run_names_time_and_state():
    # Kp/J = 1e9 gives a closed-loop frequency of 3.2e4 rad/s; with dt = 1 ms RK4 is far
    # outside its stability region (|lambda dt| = 32 > 2.8) and the state overflows.
    scenario = fl.Scenario(
        plant=fl.Plant(J=1e-3),
        friction=fl.Coulomb(Fc=0.0, Fv=0.0),
        controller=fl.PID(Kp=1e6, Ki=0.0, Kd=0.0, prefilter=False),
        reference=fl.Step(amplitude=1.0),
        settings=fl.SimulationSettings(t_end=1.0, dt=1e-3),
    )
    with pytest.raises(fl.SimulationError, match=r"non-finite .* t = [0-9.]+ s .*theta="):
        fl.simulate(scenario)
