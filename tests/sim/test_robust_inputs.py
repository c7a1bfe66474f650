"""Bad scenario files and values that bypass validation (issue 12, items 1, 2, 8, 9, 10)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import frictionlab as fl
from frictionlab._params import MAX_ECHO, MAX_PROBLEMS, ParameterError
from frictionlab.io.scenarios import load_scenario
from frictionlab.sim import kernel
from frictionlab.sim.engine import ReferenceResolutionWarning, checked_scenario, loop_inputs
from frictionlab.sim.scenario import MAX_NAME_LENGTH, MIN_STEPS_PER_PERIOD

TOML = """name = "robust"
[plant]
J = 3.8623e-4
[friction]
model = "coulomb"
Fc = 0.285
[controller]
kind = "itae"
wn = 62.8
[compensator]
kind = "adaptive"
K = 72.0
L = 1296.0
[reference]
kind = "square"
amplitude = 0.02
frequency = 100.0
[settings]
t_end = 0.004
dt = 1e-5
"""


@pytest.fixture
def small():
    """The paper's Coulomb loop with the adaptive observer, 2 ms at 10 us."""
    return fl.paper_scenario("coulomb-62.8", "adaptive").with_settings(t_end=2e-3, dt=1e-5)


# ----------------------------------------------------------------- item 1: file encodings
@pytest.mark.parametrize(
    "data",
    [TOML.encode("utf-16"), b"\xff\xfe" + TOML.encode(), bytes(range(256))],
    ids=["utf-16", "ff-fe-bom", "binary"],
)
def test_a_file_that_is_not_utf8_is_a_parameter_error(tmp_path, data):
    path = tmp_path / "bad.toml"
    path.write_bytes(data)
    with pytest.raises(ParameterError, match="not UTF-8 text"):
        load_scenario(path)


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + TOML.encode())  # what Windows editors write
    assert load_scenario(path).name == "robust"


@pytest.mark.parametrize(
    "nesting", ["x = " + "[" * 3000 + "]" * 3000, "y = " + "{a=" * 3000 + "1" + "}" * 3000]
)
def test_deeply_nested_toml_is_a_short_parameter_error(tmp_path, nesting):
    path = tmp_path / "deep.toml"
    path.write_text(TOML + nesting + "\n")
    with pytest.raises(ParameterError, match="nested too deeply") as info:
        load_scenario(path)
    assert len(str(info.value)) < 300  # one line, not a 190 kB traceback


# ------------------------------------------------------ item 2: what is drawn and echoed
def test_a_long_name_is_refused_and_the_message_stays_short():
    with pytest.raises(ParameterError, match=f"at most {MAX_NAME_LENGTH} characters") as info:
        fl.Scenario(
            name="n" * 100_000,
            plant=fl.Plant(J=1e-3),
            friction=fl.Coulomb(Fc=0.1),
            controller=fl.ITAEPID(wn=62.8),
        )
    assert "100000 characters" in str(info.value)
    assert len(str(info.value)) < 2 * MAX_ECHO + 100


def test_an_echoed_value_is_bounded_whatever_its_length():
    with pytest.raises(ParameterError) as info:
        fl.Plant(J="x" * 100_000)
    assert len(str(info.value)) < 2 * MAX_ECHO + 100  # owner, reason and a bounded repr


def test_many_problems_are_counted_not_all_listed():
    with pytest.raises(ParameterError, match=r"and 990 more problems") as info:
        fl.Sampled(t=("a",) * 1000, r=(0.0,) * 1000)  # 1000 strings, MAX_PROBLEMS shown
    assert str(info.value).count("must be a number") == MAX_PROBLEMS


# ------------------------------------------------- item 9: the kernel's door re-validates
def _bypass(scenario, field, **update):
    obj = getattr(scenario, field)
    return scenario.model_copy(update={field: obj.model_copy(update=update)})


@pytest.mark.parametrize(
    ("field", "update", "path"),
    [
        ("plant", {"J": -2e-3}, "plant.J"),
        ("plant", {"J": 0.0}, "plant.J"),
        ("compensator", {"K": -1.0}, "compensator.adaptive.K"),
        ("friction", {"Fv": -0.1}, "friction.coulomb.Fv"),
        ("settings", {"dt": 0.0}, "settings.dt"),
    ],
)
def test_values_that_bypassed_validation_are_refused_at_the_door(small, field, update, path):
    bad = _bypass(small, field, **update)
    for door in (fl.simulate, loop_inputs):
        with pytest.raises(ParameterError, match=path.replace(".", r"\.")):
            door(bad)


def test_lugre_ws_zero_and_a_missing_plant_are_refused_not_tracebacks():
    lugre = fl.paper_scenario("lugre-62.8", "adaptive").with_settings(t_end=1e-3, dt=1e-5)
    with pytest.raises(ParameterError, match=r"friction\.lugre\.ws"):
        fl.simulate(_bypass(lugre, "friction", ws=0.0))
    with pytest.raises(ParameterError, match=r"plant"):
        fl.simulate(lugre.model_copy(update={"plant": None}))
    with pytest.raises(ParameterError, match="needs a frictionlab Scenario, not dict"):
        fl.simulate(lugre.model_dump())


def test_an_empty_sampled_reference_does_not_reach_the_kernel(small):
    empty = fl.Sampled(t=(0.0, 1.0), r=(0.0, 0.0)).model_copy(update={"t": (), "r": ()})
    with pytest.raises(ParameterError, match=r"reference\.sampled\.t"):
        fl.simulate(small.model_copy(update={"reference": empty}))


@pytest.mark.parametrize("gain", ["Kd", "Ki"])
def test_a_prefiltered_pid_without_its_gain_is_refused(small, gain):
    pid = fl.PID(Kp=20.0, Ki=300.0, Kd=0.5).model_copy(update={gain: 0.0})
    with pytest.raises(ParameterError, match="pre-filter"):
        fl.simulate(small.model_copy(update={"controller": pid}))


def test_the_checked_copy_equals_a_valid_scenario(small):
    assert checked_scenario(small) == small  # a valid scenario passes the door unchanged


# -------------------------------------- item 10: no RuntimeWarning before the one error
@pytest.mark.parametrize(
    ("build", "match"),
    [
        (
            lambda: fl.Scenario(
                plant=fl.Plant(J=1e308), friction=fl.Coulomb(Fc=0.3), controller=fl.ITAEPID(wn=62.8)
            ),
            "overflow",
        ),  # fmt: skip
        (
            lambda: fl.simulate(
                fl.Scenario(
                    plant=fl.Plant(J=3.8623e-4),
                    friction=fl.LuGre(Fc=1e-320, Fs=0.335, ws=0.01, sigma0=3.5e4, sigma1=0.1),
                    controller=fl.ITAEPID(wn=62.8),
                    settings=fl.SimulationSettings(t_end=1e-3, dt=1e-5),
                )
            ),
            r"1/friction\.Fc",
        ),  # fmt: skip
    ],
    ids=["J=1e308", "LuGre Fc=1e-320"],
)
def test_overflow_is_one_error_without_warnings(build, match):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any RuntimeWarning fails the test
        with pytest.raises(ParameterError, match=match):
            build()


# ---------------------------------------------------------- item 8: reference resolution
DT = 1e-5
F_MAX = 1.0 / (MIN_STEPS_PER_PERIOD * DT)  # 1e4 Hz: the fastest wave dt = 10 us resolves


@pytest.mark.parametrize("kind", [fl.SquareWave, fl.Sine])
def test_a_reference_the_step_does_not_resolve_is_refused(small, kind):
    at_limit = small.model_copy(update={"reference": kind(amplitude=0.02, frequency=F_MAX)})
    checked_scenario(at_limit)  # exactly MIN_STEPS_PER_PERIOD steps: accepted
    for frequency in (F_MAX * 1.01, 1e6, 1.7e308):
        fast = small.model_copy(update={"reference": kind(amplitude=0.02, frequency=frequency)})
        with pytest.raises(ParameterError, match=r"reference\.frequency.*at most 10000 Hz"):
            fl.simulate(fast)


def test_a_coarser_dt_that_stops_resolving_the_reference_is_refused(small):
    fast = small.model_copy(update={"reference": fl.Sine(amplitude=0.02, frequency=F_MAX)})
    with pytest.raises(ParameterError, match=r"reference\.frequency"):
        fl.simulate(fast, dt=2 * DT)


def test_a_trace_slower_than_the_reference_warns(small):
    ref = fl.SquareWave(amplitude=0.02, frequency=800.0)  # trace at 1 kHz < 2 x 800 Hz
    with pytest.warns(ReferenceResolutionWarning, match="above 1600 Hz"):
        fl.simulate(small.model_copy(update={"reference": ref}))


def _compiled_reference(ref):
    """The compiled copy of ``ref``'s value function, as the loop of a scenario runs it."""
    scenario = fl.get_scenario("paper-coulomb-62.8-none").with_settings(dt=1e-9, t_end=1e-6)
    inputs = loop_inputs(scenario.model_copy(update={"reference": ref}))
    name = ref.kernel.functions["value"]
    return getattr(kernel.compiled_loop(inputs.layout), f"_b_sim_reference__{name}")


@pytest.mark.parametrize("dt", [1e-9, 1e-6, 1e-3])
@pytest.mark.parametrize("kind", [fl.SquareWave, fl.Sine])
def test_kernel_and_python_reference_agree_up_to_the_fastest_resolved_wave(dt, kind):
    """At every allowed frequency up to 1/(10 dt), on times that include the jumps."""
    n_steps = 10_000
    times = np.concatenate([np.arange(n_steps) * dt, (np.arange(n_steps) + 0.5) * dt])
    for frequency in np.geomspace(0.01 / (n_steps * dt), 1.0 / (MIN_STEPS_PER_PERIOD * dt), 9):
        ref = kind(amplitude=0.02, frequency=float(frequency), offset=0.001)
        value = _compiled_reference(ref)
        p, a = ref.block_params(), (np.zeros(1),)
        compiled = np.array([value(p, a, t, t)[0] for t in times])
        python = ref(times)
        if kind is fl.SquareWave:
            np.testing.assert_array_equal(compiled, python)  # same formula: bit for bit
        else:
            # One rounding of the argument apart (fused multiply-add in the kernel):
            # |d sin| <= |d arg| ~ 2 pi f t eps, at most 2 pi 1e3 x 2.2e-16 here.
            np.testing.assert_allclose(compiled, python, rtol=0, atol=0.02 * 2e-12)
