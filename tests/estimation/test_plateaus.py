"""Plateaus of constant-velocity logs: detection, the transient cut, robust levels."""

from pathlib import Path

import numpy as np
import pytest

from frictionlab.errors import ParameterError
from frictionlab.estimation import find_plateaus
from frictionlab.estimation.plateaus import DEFAULT_SETTLE_FRACTION, robust_level
from frictionlab.io.logs import AXES, LogError, MeasuredLog

TS = 1e-3  # s, sample time of the synthetic logs
V_NOISE, U_NOISE = 2e-4, 3e-3  # rad/s, N·m: Gaussian noise on velocity and input


def log_of(t, v, u, name="run.csv"):
    return MeasuredLog(Path(name), t, TS, None, v, u, {}, 1.0, AXES["rotary"])


def staircase(levels, hold=0.4, ramp=0.05, seed=0):
    """Velocity plateaus joined by linear ramps, from rest; u = 0.3 sgn(v) + 0.02 v."""
    rng = np.random.default_rng(seed)
    pieces, last = [], 0.0
    for level in levels:
        pieces.append(np.linspace(last, level, int(ramp / TS), endpoint=False))
        pieces.append(np.full(int(hold / TS), level))
        last = level
    v_true = np.concatenate(pieces)
    t = np.arange(v_true.size) * TS
    u = 0.3 * np.sign(v_true) + 0.02 * v_true
    v = v_true + rng.normal(0.0, V_NOISE, t.size)
    return t, v, u + rng.normal(0.0, U_NOISE, t.size)


def test_one_log_with_several_plateaus_gives_each_of_them():
    levels = [0.5, 0.05, -0.02, -1.0, 2.0]
    search = find_plateaus(log_of(*staircase(levels)))
    assert [round(p.velocity, 3) for p in search.plateaus] == levels
    for p, level in zip(search.plateaus, levels, strict=True):
        assert p.force == pytest.approx(0.3 * np.sign(level) + 0.02 * level, abs=4 * U_NOISE)
        # the spread is the noise's (robust detection must not take in a ramp)
        assert p.velocity_std == pytest.approx(V_NOISE, rel=0.2)
        assert p.force_std == pytest.approx(U_NOISE, rel=0.2)


def test_the_default_cut_is_a_fifth_of_each_plateau_and_settle_overrides_it():
    t, v, u = staircase([0.5])
    (p,) = find_plateaus(log_of(t, v, u)).plateaus
    kept = p.n + p.n_outliers
    assert p.n_cut / (p.n_cut + kept) == pytest.approx(DEFAULT_SETTLE_FRACTION, abs=0.01)
    (q,) = find_plateaus(log_of(t, v, u), settle=0.2).plateaus
    assert q.t_start - (p.t_start - p.n_cut * TS) == pytest.approx(0.2, abs=2 * TS)


def test_a_corrupt_sample_does_not_move_the_plateau():
    t, v, u = staircase([0.5])
    clean = find_plateaus(log_of(t, v, u)).plateaus[0]
    k = int(np.searchsorted(t, 0.5 * (clean.t_start + clean.t_end)))
    bad_u, bad_v = u.copy(), v.copy()
    bad_u[k] = u[k] * 10.0  # a digit too many in the input
    bad_v[k + 7] = v[k + 7] / 10.0  # a dropped digit in the velocity
    (corrupt,) = find_plateaus(log_of(t, bad_v, bad_u)).plateaus
    assert corrupt.n_outliers == 2 and corrupt.n == clean.n - 2
    assert {round(o[0], 9) for o in corrupt.outliers} == {round(t[k], 9), round(t[k + 7], 9)}
    # the levels are those of the clean samples without the two set aside ...
    window = (t >= corrupt.t_start) & (t <= corrupt.t_end)
    kept = window.copy()
    kept[[k, k + 7]] = False
    assert corrupt.force == pytest.approx(u[kept].mean(), rel=1e-12)
    assert corrupt.velocity == pytest.approx(v[kept].mean(), rel=1e-12)
    # ... so they move by less than half their own standard error std/sqrt(n) ...
    se_u, se_v = clean.force_std / np.sqrt(clean.n), clean.velocity_std / np.sqrt(clean.n)
    assert abs(corrupt.force - clean.force) < 0.5 * se_u
    assert abs(corrupt.velocity - clean.velocity) < 0.5 * se_v
    # ... where the plain mean of the same samples moves by 9 u[k] / n: 50 times that
    assert abs(bad_u[window].mean() - u[window].mean()) > 50 * se_u


def test_rest_is_not_a_plateau():
    t, v, u = staircase([0.0, 0.3])
    search = find_plateaus(log_of(t, v, u))
    assert [round(p.velocity, 2) for p in search.plateaus] == [0.3]
    assert any("no sliding (at rest" in s for s in search.skipped)


def test_too_short_after_the_cut_is_reported():
    t, v, u = staircase([0.3], hold=0.05)
    search = find_plateaus(log_of(t, v, u), settle=0.04)
    assert search.plateaus == ()
    assert "fewer than 20" in search.skipped[0]


def test_stick_slip_is_not_a_plateau():
    # A stretch at 0.05 rad/s that sticks and slips (the velocity swings by its own size)
    # is no point of the sliding map. Slow (20 Hz), the running median follows it: not
    # steady. Fast (210 Hz, one file for that speed), it swamps the noise estimate: no
    # sliding.
    t, v, u = staircase([0.05, 0.5])
    slow = (t > 0.05) & (t < 0.45)
    v[slow] = 0.05 * (1 + np.sin(2 * np.pi * 20.0 * t[slow]))
    assert [round(p.velocity, 2) for p in find_plateaus(log_of(t, v, u)).plateaus] == [0.5]
    t, v, u = staircase([0.05])
    moving = t > 0.05
    v[moving] = 0.05 * (1 + np.sin(2 * np.pi * 210.0 * t[moving]))
    search = find_plateaus(log_of(t, v, u))
    assert search.plateaus == () and "no sliding" in search.skipped[0]


def test_robust_level_of_a_quantised_signal():
    # MAD 0 (most samples equal): the mean absolute deviation takes over.
    med, scale, keep = robust_level(np.array([1.0] * 20 + [1.001, 0.999, 5.0]))
    assert med == 1.0 and scale > 0 and keep.tolist() == [True] * 22 + [False]


def test_bad_input():
    t, v, u = staircase([0.3])
    with pytest.raises(LogError, match="needs the velocity and the input"):
        find_plateaus(MeasuredLog(Path("p.csv"), t, TS, v, None, u, {}, 1.0, AXES["rotary"]))
    with pytest.raises(ParameterError, match="--settle must be a finite time >= 0 s"):
        find_plateaus(log_of(t, v, u), settle=-1.0)


def test_a_quantised_position_log_gives_the_stribeck_map(tmp_path):
    # An encoder of 2^17 counts/rev at 1 kHz moves 0.048 rad/s per count and sample: the
    # slowest plateaus (0.005 rad/s) advance one count every 10 samples. Differentiated
    # at the default 20 Hz, the plateaus' means still give Table 2's map.
    from frictionlab.estimation import estimate_map

    q = 2 * np.pi / 2**17
    rng = np.random.default_rng(1)
    levels = [0.005, 0.01, 0.02, 0.05, 0.1, 0.5]
    pieces, last = [], 0.0
    for level in levels + [-x for x in levels]:
        pieces += [np.linspace(last, level, 50, endpoint=False), np.full(800, level)]
        last = level
    v_true = np.concatenate(pieces)
    t = np.arange(v_true.size) * TS
    counts = np.round(np.cumsum(v_true) * TS / q)
    u = (0.285 + 0.05 * np.exp(-((v_true / 0.01) ** 2))) * np.sign(v_true) + 0.018 * v_true
    u += rng.normal(0.0, U_NOISE, t.size)
    path = tmp_path / "encoder.csv"
    np.savetxt(path, np.column_stack([t, counts, u]), delimiter=",", header="t,counts,u",
               comments="", fmt="%.12g")  # fmt: skip
    fit = estimate_map([path], "time=t,position=counts,input=u", position_unit="counts",
                       counts_per_unit=1 / q)  # fmt: skip
    assert len(fit.points) == 12 and fit.selected == "stribeck"
    p = fit.models["stribeck"].parameters
    # 1 % for the levels: the noise on each of 12 levels of ~600 samples is
    # 3e-3/sqrt(600) = 1.2e-4 N·m (0.04 %), and the counts' rounding averages out
    for name, true in (("Fc", 0.285), ("Fs", 0.335), ("ws", 0.01)):
        assert p[name].value == pytest.approx(true, rel=0.01), name
    # the viscous slope shows only as 0.009 N·m at 0.5 rad/s: within 4 of its std
    assert abs(p["Fv"].value - 0.018) < 4 * p["Fv"].std
    assert sum(pt.n_outliers for pt in fit.points) <= 3  # the ripple is no outlier
