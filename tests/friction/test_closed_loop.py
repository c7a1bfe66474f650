"""Each catalogue model as the plant's friction in the closed loop (issue 8, item 2):
read from a TOML scenario file, simulated by the blocks engine, checked for physics."""

import numpy as np
import pytest

import frictionlab as fl

# Table 2 levels; the stiff contact models at sigma0 = 3.5e4 N·m/rad as LuGre's.
MODELS = {
    "karnopp": "Fc = 0.285\nFs = 0.335\nFv = 0.018\ndv = 1e-3",
    "dahl": "Fc = 0.285\nsigma0 = 3.5e4\nalpha = 1.0\nFv = 0.018",
    "elasto-plastic": (
        "Fc = 0.285\nFs = 0.335\nws = 0.01\nFv = 0.018\nsigma0 = 3.5e4\nsigma1 = 0.1\nz_ba = 4e-6"
    ),
    "gms": (
        "k = [2e4, 1e4]\nalpha = [0.6, 0.4]\nsigma = [1e-3, 1e-3]\nFc = 0.285\nFs = 0.335\n"
        "ws = 0.01\nC = 20.0\nFv = 0.018"
    ),
    "tanh": "Fc = 0.285\nFbrk = 0.335\nw_brk = 0.01\nFv = 0.018",
    "asymmetric": "Fc_pos = 0.3\nFc_neg = 0.25\nFv = 0.018\nF0 = 0.0",
}


def _scenario(tmp_path, name, *, body=None, amplitude=0.01, w0=0.0, t_end=0.4):
    text = f"""
name = "catalogue-{name}"
[plant]
J = 3.8623e-4
w0 = {w0}
[friction]
model = "{name}"
{MODELS[name] if body is None else body}
[controller]
kind = "itae"
wn = 62.8
prefilter = true
[compensator]
kind = "none"
[reference]
kind = "step"
amplitude = {amplitude}
[settings]
t_end = {t_end}
dt = 1e-5
output_rate = 1000.0
"""
    path = tmp_path / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return fl.load_scenario(path)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_each_model_runs_from_a_toml_file_and_the_axis_follows_the_step(tmp_path, name):
    scenario = _scenario(tmp_path, name)
    assert scenario.friction.model == name
    r = fl.simulate(scenario)
    theta, friction = r["theta"], r["friction"]
    assert np.all(np.isfinite(theta)) and np.all(np.isfinite(friction))
    # Uncompensated, the axis is held by friction while the PID's integral builds the
    # torque up (to 0.9 of the Coulomb level at t = 0.26-0.27 s here), then breaks away
    # and goes past the step (stick-slip). Held: within 5 % of the 10 mrad step, above
    # the contact models' pre-sliding (Fc/sigma0 = 8e-6 rad) and the creep the smooth
    # and the sgn-type models show under RK4 (measured 3.3e-4 rad at most; Karnopp 0).
    hold = np.argmax(np.abs(r["u"]) >= 0.9 * scenario.friction.coulomb_level)
    assert 0 < hold < r.t.size - 1
    assert np.max(np.abs(theta[: hold + 1])) < 0.05 * 0.01
    assert 0.5 * 0.01 < theta[-1] < 5 * 0.01  # broke away, and the loop stayed stable
    # Friction never exceeds the largest level of the model plus the viscous and
    # damping parts at the largest speed (0.335 N·m, 0.018 and 0.1 N·m·s/rad).
    w_max = float(np.max(np.abs(r["w"])))
    assert np.max(np.abs(friction)) <= 0.335 + (0.018 + 0.1) * w_max + 1e-9


def test_karnopp_band_holds_the_speed_while_the_applied_torque_is_below_fs(tmp_path):
    # Entering at 0.5 mrad/s (inside dv = 1 mrad/s) with the reference at rest: the
    # controller's torque (Kd w and the growing Kp e) stays far below Fs = 0.335 N·m for
    # 20 ms, the friction balances it, and the acceleration is exactly zero: the speed
    # keeps its initial value and the position grows linearly (Karnopp's model does not
    # set the speed to zero).
    r = fl.simulate(_scenario(tmp_path, "karnopp", amplitude=0.0, w0=5e-4, t_end=0.02))
    assert np.all(np.abs(r["u"]) < 0.335)
    assert np.all(r["w"] == 5e-4)
    np.testing.assert_allclose(r["theta"], 5e-4 * r.t, rtol=1e-9, atol=1e-15)


@pytest.mark.parametrize("n", [1, 8])
def test_gms_compiles_and_runs_for_the_smallest_and_largest_element_count(tmp_path, n):
    # One compiled force function per N (frictionlab.friction.gms): each is a new loop.
    k = ", ".join(["1e4"] * n)
    alpha = ", ".join([repr(1.0 / n)] * n)  # sums to 1 within 1e-15 for n = 1, 8
    body = f"k = [{k}]\nalpha = [{alpha}]\nFc = 0.285\nFs = 0.335\nws = 0.01\nC = 20.0"
    r = fl.simulate(_scenario(tmp_path, "gms", body=body, t_end=0.05))
    assert all(f"z_{i}" in r.series for i in range(n)) and f"z_{n}" not in r.series
    assert np.all(np.isfinite(r["friction"]))
    # Still held (the PID torque is far below the Coulomb level at 50 ms): every element
    # sticks, so the friction is the springs' sum(k) z = N 1e4 theta (all z_i = theta).
    np.testing.assert_allclose(r["friction"], n * 1e4 * r["theta"], rtol=1e-9, atol=1e-15)


def test_a_reciprocal_too_large_for_float64_names_its_parameter(tmp_path):
    body = MODELS["elasto-plastic"].replace("ws = 0.01", "ws = 1e-310")
    with pytest.raises(fl.ParameterError, match=r"1/friction\.ws"):
        fl.simulate(_scenario(tmp_path, "elasto-plastic", body=body, t_end=0.01))
