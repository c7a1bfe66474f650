"""Experiment designs (issue 17, item 4): plateaus, pre-sliding sine, breakaway ramps, and
the log a simulated axis gives on them."""

import math

import numpy as np
import pytest

from frictionlab.errors import ParameterError
from frictionlab.estimation.experiment_data import (
    MeasurementNoise,
    axis_scenario,
    experiment_step,
    simulate_experiment,
)
from frictionlab.estimation.experiments import (
    SETTLE_WN,
    breakaway_experiment,
    breakaway_wait,
    constant_velocity_experiment,
    presliding_experiment,
)
from frictionlab.friction.models import Coulomb, LuGre
from frictionlab.io.experiments import DATA_COLUMNS, write_experiment_files
from frictionlab.io.logs import read_log

# The paper's plant and LuGre friction (Table 2): kg·m², N·m, N·m, rad/s, N·m·s/rad,
# N·m/rad, N·m·s/rad; its ITAE loop at wn = 62.8 rad/s (section 4).
J = 3.8623e-4
LUGRE = LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1)
COULOMB_VISCOUS = Coulomb(Fc=0.285, Fv=0.018)
WN = 62.8


@pytest.fixture(scope="module")
def plateaus():
    """Three speeds a direction, 0.01-10 rad/s, 0.3 s measured: 7.6 s simulated at 1e-5 s."""
    design = constant_velocity_experiment(J, 0.285, velocity_range=(0.01, 10.0), levels=3,
                                          hold=0.3)  # fmt: skip
    return design, simulate_experiment(design, axis_scenario(J, COULOMB_VISCOUS, wn=WN))


def test_plateaus_are_at_the_speeds_asked_both_ways(plateaus):
    design, _ = plateaus
    speeds = [s.velocity for s in design.segments]
    expected = np.geomspace(0.01, 10.0, 3)
    assert speeds == pytest.approx(np.column_stack([expected, -expected]).ravel(), rel=1e-12)
    for seg in design.segments:
        inside = (design.t >= seg.start) & (design.t <= seg.end)
        assert design.velocity[inside] == pytest.approx(seg.velocity, rel=1e-12)
        # the measured window is the hold asked for, after the settle time
        assert seg.end - seg.settled == pytest.approx(0.3, abs=1e-12)
        wait = SETTLE_WN / WN + breakaway_wait(J, 0.285, WN, seg.velocity)
        assert seg.settled - seg.start == pytest.approx(wait, rel=1e-12)
    # each +v, -v pair brings the reference back to where it started
    assert design.position[-1] == pytest.approx(0.0, abs=1e-12)
    assert design.t[1] - design.t[0] == pytest.approx(1e-3)


def test_the_settle_time_is_long_enough_on_a_simulated_axis(plateaus):
    """After each settle time the simulated Coulomb + viscous axis is within 2 % of the
    plateau's speed (1.2 % measured at worst when written, at 1.4 rad/s; the 2 % is the
    band the settle rule was set by), and its mean torque is the friction F(v) (0.01 %)."""
    design, data = plateaus
    for seg in design.segments:
        window = (data.t >= seg.settled) & (data.t <= seg.end)
        assert np.abs(data.true_velocity[window] / seg.velocity - 1).max() < 0.02
        force = float(COULOMB_VISCOUS.force(seg.velocity))
        assert data.input[window].mean() == pytest.approx(force, rel=1e-3)


def test_presliding_sine_stays_below_breakaway():
    """On the paper's LuGre axis the default sine aims the torque at 0.5 Fc: it peaks
    at 0.502 Fc (measured when written), the axis moves less than Fc / sigma0
    (8.1 µrad, the bristles' breakaway deflection), so it never slides."""
    design = presliding_experiment(J, 0.285, cycles=2)
    data = simulate_experiment(design, axis_scenario(J, LUGRE, wn=WN))
    peak = np.abs(data.input).max()
    assert peak == pytest.approx(0.5 * 0.285, rel=0.05)
    assert peak < LUGRE.Fc
    assert np.abs(data.true_position).max() < LUGRE.Fc / LUGRE.sigma0
    # the reference itself is a cosine of whole periods at the designed amplitude
    amplitude = 0.5 * 0.285 * 2 * math.pi / (J * WN**3)
    assert design.parameters["amplitude"] == pytest.approx(amplitude, rel=1e-12)
    assert np.abs(design.position).max() == pytest.approx(amplitude, rel=1e-9)


def test_breakaway_ramps_reach_the_breakaway_torque():
    """Slow ramps on the LuGre axis: the torque in each ramp rises past Fc and breaks away
    below Fs · 1.02 (0.332 N·m measured when written, Fs = 0.335)."""
    design = breakaway_experiment(J, 0.285, repeats=1, ramp_time=1.5)
    assert [s.velocity for s in design.segments] == [0.01, -0.01]
    data = simulate_experiment(design, axis_scenario(J, LUGRE, wn=WN))
    for seg in design.segments:
        ramp = (data.t >= seg.start) & (data.t <= seg.end)
        peak = float(np.max(np.sign(seg.velocity) * data.input[ramp]))
        assert LUGRE.Fc < peak < 1.02 * LUGRE.Fs


@pytest.mark.parametrize(
    ("velocity_range", "words"),
    [
        ((10.0, 1.0), "0 < V_MIN < V_MAX"),
        ((0.0, 1.0), "0 < V_MIN < V_MAX"),
        ((-1.0, 1.0), "0 < V_MIN < V_MAX"),
        ((1.0, math.inf), "0 < V_MIN < V_MAX"),
        ((1e-7, 1.0), "at most 6 (V_MAX / V_MIN <= 1e6)"),
        (("a", 1.0), "two numbers"),
    ],
)
def test_bad_ranges_are_refused_with_the_limits_named(velocity_range, words):
    with pytest.raises(ParameterError, match="velocity_range") as info:
        constant_velocity_experiment(J, 0.285, velocity_range=velocity_range)
    assert words in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"levels": 1}, "levels"),
        ({"levels": 51}, "levels"),
        ({"hold": 0.0}, "hold"),
        ({"settle": -1.0}, "settle"),
        ({"wn": math.nan}, "wn"),
        ({"sample_rate": 2e6}, "sample_rate"),
        ({"axis": "spherical"}, "axis"),
    ],
)
def test_bad_design_values_name_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        constant_velocity_experiment(J, 0.285, **kwargs)


def test_presliding_and_breakaway_refuse_bad_values():
    with pytest.raises(ParameterError, match=r"torque_fraction must be in \(0, 1\)"):
        presliding_experiment(J, 0.285, torque_fraction=1.5)
    with pytest.raises(ParameterError, match="frequency must be <= 50"):
        presliding_experiment(J, 0.285, frequency=60.0)  # 20 samples a period at 1 kHz
    with pytest.raises(ParameterError, match=r"repeats must be a whole number in \[1, 100\]"):
        breakaway_experiment(J, 0.285, repeats=0)
    with pytest.raises(ParameterError, match="J must be a finite number > 0"):
        breakaway_experiment(-1.0, 0.285)


def test_files_round_trip_through_the_log_reader(plateaus, tmp_path):
    design, data = plateaus
    files = write_experiment_files(design, data, tmp_path)
    assert {p.name for p in files} == {"reference.csv", "reference.mat", "data.csv",
                                       "data.mat", "experiment.json"}  # fmt: skip
    for name in ("data.csv", "data.mat"):
        log = read_log(tmp_path / name, DATA_COLUMNS)
        assert log.sample_time == pytest.approx(1e-3, rel=1e-9)
        np.testing.assert_allclose(log.t, data.t, rtol=0, atol=1e-12)
        np.testing.assert_allclose(log.velocity, data.velocity, rtol=1e-11, atol=1e-15)
        np.testing.assert_allclose(log.input, data.input, rtol=1e-11, atol=1e-15)
        log = read_log(tmp_path / name, "time=t,position=position,input=input")
        np.testing.assert_allclose(log.position, data.position, rtol=1e-11, atol=1e-15)
    reference = read_log(tmp_path / "reference.mat", "time=t,position=position")
    np.testing.assert_array_equal(reference.position, design.position)


def test_noise_is_seeded_and_the_encoder_counts():
    short = constant_velocity_experiment(J, 0.285, velocity_range=(1.0, 2.0), levels=2, hold=0.1)
    axis = axis_scenario(J, COULOMB_VISCOUS, wn=WN)
    noise = MeasurementNoise(position=1e-6, velocity=1e-3, input=1e-3, resolution=1e-4, seed=7)
    a = simulate_experiment(short, axis, noise=noise)
    b = simulate_experiment(short, axis, noise=noise)
    c = simulate_experiment(short, axis, noise=MeasurementNoise(input=1e-3, seed=8))
    np.testing.assert_array_equal(a.input, b.input)
    assert not np.array_equal(a.input, c.input)
    counts = a.position / 1e-4
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)
    assert np.abs(a.position - a.true_position).max() < 1e-4 + 6e-6  # one count + 6 sigma


def test_a_stiff_contact_gets_a_smaller_step():
    """LuGre at 10 rad/s: the bristle mode sigma0 |w| / h(w) needs dt <= 2 Fc / (sigma0
    1.5 v) = 1.09e-6 s, so the step is 1e-6 (1000 a sample); a Coulomb axis keeps 1e-5."""
    design = constant_velocity_experiment(J, 0.285, velocity_range=(1.0, 10.0), levels=2,
                                          hold=0.1)  # fmt: skip
    assert experiment_step(design, axis_scenario(J, LUGRE)) == pytest.approx(1e-6)
    assert experiment_step(design, axis_scenario(J, COULOMB_VISCOUS)) == pytest.approx(1e-5)
    with pytest.raises(ParameterError, match="must divide the sample time"):
        simulate_experiment(design, axis_scenario(J, COULOMB_VISCOUS), dt=3e-4)


def test_torque_drive_breakaway_is_a_triangle_applied_open_loop():
    """Open loop: the torque rises to 1.5 Fc and back, each way. On a heavy Stribeck axis
    (J = 0.05 kg·m², Fs = 0.7 N·m) the axis holds (RK4's chatter of sgn only, Fs dt / J =
    1.4e-4 rad/s; 3e-5 rad/s measured) until the torque passes Fs, then slides."""
    from frictionlab.friction.models import StribeckViscous

    heavy = 0.05
    friction = StribeckViscous(Fc=0.5, Fs=0.7, ws=0.1, Fv=0.2)
    design = breakaway_experiment(heavy, 0.5, drive="torque", repeats=1, ramp_time=1.0)
    assert design.position is None and design.travel is None
    assert design.torque.max() == pytest.approx(0.75, rel=1e-9)  # 1.5 Fc
    assert design.torque.min() == pytest.approx(-0.75, rel=1e-9)
    assert [s.velocity for s in design.segments] == pytest.approx([0.75, -0.75])
    data = simulate_experiment(design, axis_scenario(heavy, friction))
    np.testing.assert_allclose(data.input, design.torque, atol=1e-12)  # no loop: u is r
    first = design.segments[0]
    before = (data.t >= first.start) & (np.abs(data.input) < 0.9 * friction.Fs)
    before &= data.t < first.start + 1.0  # the rising half
    assert np.abs(data.true_velocity[before]).max() < 1e-3
    # then it slides, well past the Stribeck velocity (0.42 rad/s measured when written)
    sliding = data.true_velocity[(data.t > first.start) & (data.t < first.end)].max()
    assert sliding > 2 * friction.ws


def test_torque_drive_presliding_deflects_the_bristles_only():
    """A torque sine of 0.5 Fc on the paper's LuGre axis, open loop: the axis moves at
    least the linear spring's 0.5 Fc / sigma0 = 4.1 µrad (5.3 µrad measured when written:
    LuGre's pre-sliding stiffness falls as z grows, sigma0 (1 - sigma0 |z| / g(w))) and
    stays below the breakaway deflection Fc / sigma0 = 8.1 µrad."""
    design = presliding_experiment(J, 0.285, drive="torque", cycles=2)
    assert np.abs(design.torque).max() == pytest.approx(0.5 * 0.285, rel=1e-6)
    with pytest.raises(ParameterError, match="amplitude applies to the position drive"):
        presliding_experiment(J, 0.285, drive="torque", amplitude=1e-3)
    data = simulate_experiment(design, axis_scenario(J, LUGRE))
    peak = np.abs(data.true_position).max()
    assert 0.5 * LUGRE.Fc / LUGRE.sigma0 < peak < LUGRE.Fc / LUGRE.sigma0


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"wn": 1e-300}, r"integral gain J wn\^3 = 0.0 is out of range"),
        ({"wn": 1e300}, r"integral gain J wn\^3 = inf is out of range"),
        ({"sample_rate": 1e-300}, r"sample_rate must be in \[1, 1e6\] Hz"),
        ({"hold": 1e9}, "at most 2e\\+07"),
    ],
)
def test_extreme_values_are_refused_not_overflowed(kwargs, words):
    """The values the command line let through before these checks: a ZeroDivisionError,
    an OverflowError, a simulation of no samples, a design of 1e13 samples."""
    with pytest.raises(ParameterError, match=words):
        constant_velocity_experiment(J, 0.285, **kwargs)


def test_a_design_longer_than_the_travel_is_refused_naming_what_fits():
    """EMPS-like linear axis (95 kg, 20 N): at 0.5 m/s the plateau needs 1.77 m with the
    default acceleration Fc/J = 0.21 m/s² (1.19 m of it accelerating and braking)."""
    with pytest.raises(
        ParameterError, match=r"travel: the plateaus need 1\.769, the axis has 0\.3"
    ):
        constant_velocity_experiment(95.0, 20.0, axis="linear", travel=0.3)
    short = constant_velocity_experiment(95.0, 20.0, axis="linear", travel=0.3,
                                         velocity_range=(0.001, 0.08))  # fmt: skip
    assert np.ptp(short.position) <= 0.3
    with pytest.raises(ParameterError, match="each ramp moves 0.002"):
        breakaway_experiment(95.0, 20.0, axis="linear", travel=0.001)
