"""The new compensators in the closed loop: each recovers what it estimates on a plant of
its own model, and the chatter-free form meets its criterion on the paper's LuGre loops.

Every run goes through ``frictionlab.simulate`` (the blocks engine); the references are
the plants' own parameters, an independent filter (scipy) or the paper's form measured in
the same test.
"""

import numpy as np
import pytest
from scipy import signal

import frictionlab as fl
from frictionlab.observers import (
    DisturbanceObserver,
    LuGreObserver,
    MultiParameterObserver,
    SmoothAdaptiveObserver,
)
from frictionlab.sim.metrics import hold_peak_to_peak
from frictionlab.sim.paper import PAPER_LUGRE

J = 3.8623e-4  # Table 2's inertia, kg·m²
SINE = {"kind": "sine", "amplitude": 0.2, "frequency": 1.0}  # moves both ways, up to 1.26 rad/s


def _loop(friction, compensator, t_end, dt=1e-5, reference=SINE):
    return fl.Scenario.from_dict(
        {
            "name": f"loop-{compensator.kind}",
            "plant": {"J": J},
            "friction": friction,
            "controller": {"kind": "itae", "wn": 62.8},
            "compensator": compensator.model_dump(),
            "reference": reference,
            "settings": {"t_end": t_end, "dt": dt},
        }
    )


def test_multi_parameter_recovers_coulomb_and_viscous_friction_in_the_loop():
    # Plant: Coulomb Fc = 0.285 N·m (Table 2) and viscous Fv = 0.05 N·m·s/rad. Gains by the
    # rule of docs/multi-parameter-observer.md section 4: K = 72, Gamma_coulomb = L = 1296,
    # Gamma_viscous = 1296 / mean(w²) with mean(w²) = (0.2 * 2 pi)² / 2 for the sine.
    Fc, Fv = 0.285, 0.05
    mean_w2 = (0.2 * 2 * np.pi) ** 2 / 2
    obs = MultiParameterObserver(
        terms=("coulomb", "viscous"), K=72.0, gamma=(1296.0, 1296.0 / mean_w2)
    )
    result = fl.simulate(_loop({"model": "coulomb", "Fc": Fc, "Fv": Fv}, obs, t_end=10.0))
    t, w, F_hat, F = result.t, result["w"], result["friction_hat"], result["friction"]
    # a_c_hat is theta_coulomb: Fc/J = 737.9 rad/s² (measured 0.2 % off at 10 s).
    assert result.metrics.final_a_c_hat == pytest.approx(Fc / J, rel=0.01)
    # The viscous estimate from the trace: F_hat - J a_c_hat sgn(w) = J theta_viscous w
    # exactly, so its least-squares slope over the last 2 s is the estimate (1.6 % off
    # at 10 s, 3.5 % at 8 s: the viscous direction converges slower, docs section 4).
    late = t > 8.0
    v = F_hat[late] - J * result["a_c_hat"][late] * np.sign(w[late])
    Fv_hat = np.sum(v * w[late]) / np.sum(w[late] ** 2)
    assert Fv_hat == pytest.approx(Fv, rel=0.05)
    # While moving, the compensation matches the plant's friction to 1 % of Fc (measured
    # 5e-4 N·m, 0.18 %).
    moving = late & (np.abs(w) > 0.05)
    assert np.max(np.abs(F[moving] - F_hat[moving])) < 0.01 * Fc


@pytest.mark.parametrize(
    ("terms", "friction", "true", "gain_scale"),
    [
        # Per-direction levels 0.3 / 0.2 N·m and Fv = 0.05 (the asymmetric model's
        # parameters are the observer's, one for one); each level is seen half the time,
        # so Gamma = 2 L (docs section 4).
        (
            ("coulomb_positive", "coulomb_negative", "viscous"),
            {"model": "asymmetric", "Fc_pos": 0.3, "Fc_neg": 0.2, "Fv": 0.05, "F0": 0.0},
            (0.3, 0.2, 0.05),
            (2.0, 2.0, 1.0),
        ),
        # Symmetric Fc = 0.285 with Fv = 0.05 and an offset F0 = 0.05 N·m.
        (
            ("coulomb", "viscous", "offset"),
            {"model": "asymmetric", "Fc_pos": 0.285, "Fc_neg": 0.285, "Fv": 0.05, "F0": 0.05},
            (0.285, 0.05, 0.05),
            (1.0, 1.0, 1.0),
        ),
    ],
)
def test_multi_parameter_recovers_per_direction_levels_and_an_offset_in_the_loop(
    terms, friction, true, gain_scale
):
    mean_w2 = (0.2 * 2 * np.pi) ** 2 / 2
    base = {"coulomb": 1296.0, "coulomb_positive": 1296.0, "coulomb_negative": 1296.0,
            "viscous": 1296.0 / mean_w2, "offset": 1296.0}  # fmt: skip
    gamma = tuple(base[t] * k for t, k in zip(terms, gain_scale, strict=True))
    obs = MultiParameterObserver(terms=terms, K=72.0, gamma=gamma)
    result = fl.simulate(_loop(friction, obs, t_end=10.0))
    t, w, F_hat, F = result.t, result["w"], result["friction_hat"], result["friction"]
    # F_hat = J phi(w)'theta exactly: over the last 2 s (theta nearly constant) a least-
    # squares fit of F_hat on the regressor columns gives the estimates in force units.
    late = (t > 8.0) & (np.abs(w) > 1e-3)
    columns = {
        "coulomb": np.sign(w),
        "coulomb_positive": 1.0 * (w > 0),
        "coulomb_negative": -1.0 * (w < 0),
        "viscous": w,
        "offset": np.ones_like(w),
    }
    X = np.column_stack([columns[term][late] for term in terms])
    estimates, *_ = np.linalg.lstsq(X, F_hat[late], rcond=None)
    # Measured: 0.2996, 0.1997, 0.0504 and 0.2846, 0.0504, 0.04999 at 10 s.
    assert estimates == pytest.approx(true, rel=0.03)
    # a_c_hat is the symmetric Coulomb level (the mean of the per-direction ones), in
    # rad/s²: 0.25/J and 0.285/J (measured 0.6 % off).
    mean_level = 0.5 * (true[0] + true[1]) if "coulomb_negative" in terms else true[0]
    assert result.metrics.final_a_c_hat * J == pytest.approx(mean_level, rel=0.02)
    # While moving, F_hat matches the plant's friction to 1 % of the larger level.
    assert np.max(np.abs(F[late] - F_hat[late])) < 0.01 * max(true[:2])


def test_lugre_observer_tracks_the_bristle_state_and_the_friction_of_its_own_model():
    # The paper's LuGre plant (Table 2) and loop at 62.8 rad/s, the observer with the true
    # parameters, k = 1e-3 1/s and a wrong start z_hat(0) = 5e-6 rad (about 0.6 Fc/sigma0).
    obs = LuGreObserver(friction=PAPER_LUGRE, k=1e-3, z_hat0=5e-6)
    scenario = fl.get_scenario("paper-lugre-62.8-adaptive").model_copy(
        update={"compensator": obs, "name": "lugre-observer"}
    )
    result = fl.simulate(scenario, t_end=3.0, dt=1e-5)
    t, w, z = result.t, result["w"], result["z"]
    F_hat, F = result["friction_hat"], result["friction"]
    # z_hat from the trace by inverting F_hat = sigma0 z_hat + sigma1 (w - sigma0|w| z_hat/h)
    # + Fv w (linear in z_hat).
    p = PAPER_LUGRE
    h = p.Fc + (p.Fs - p.Fc) * np.exp(-((w / p.ws) ** 2))
    z_hat = (F_hat - (p.sigma1 + p.Fv) * w) / (p.sigma0 * (1.0 - p.sigma1 * np.abs(w) / h))
    after = t >= 0.01
    # The initial error 5e-6 rad is gone to below 1e-3 of |z| (measured 3.4e-9 rad against
    # |z| <= 9.5e-6: what remains is the k e forcing of z_tilde' = -sigma0|w|/h z_tilde - k e).
    assert np.max(np.abs(z[after] - z_hat[after])) < 1e-3 * np.max(np.abs(z))
    # and F_hat tracks F to 1e-3 of Fc (measured 1.2e-4 N·m).
    assert np.max(np.abs(F[after] - F_hat[after])) < 1e-3 * p.Fc
    assert abs(z[0] - z_hat[0]) == pytest.approx(5e-6, rel=1e-9)  # it did start wrong


@pytest.mark.parametrize("order", [1, 2])
def test_dob_recovers_viscous_friction_to_the_q_filters_accuracy(order):
    # Plant friction Fv w only (Fv = 0.05 N·m·s/rad). With the nominal J equal to the
    # plant's, d_hat = Q(s)[F] exactly: checked against scipy's lsim of Q on the recorded
    # F, and against the lag bound |F - d_hat| <= tau max|F'| (tau = 1/wq or 2 zeta/wq).
    wq = 500.0
    dob = DisturbanceObserver(bandwidth=wq, order=order)
    result = fl.simulate(_loop({"model": "coulomb", "Fc": 0.0, "Fv": 0.05}, dob, t_end=2.0))
    t, F_hat, F = result.t, result["friction_hat"], result["friction"]
    settled = t > 0.5
    Q = (
        signal.lti([wq], [1.0, wq])
        if order == 1
        else signal.lti([wq * wq], [1.0, 2 * dob.zeta * wq, wq * wq])
    )
    _, F_filtered, _ = signal.lsim(Q, F, t)
    # lsim on the 1 kHz trace (linear interpolation of F): measured 2e-7 N·m, 3e-6 of |F|.
    assert np.max(np.abs(F_filtered[settled] - F_hat[settled])) < 1e-4 * np.max(np.abs(F))
    tau = 1.0 / wq if order == 1 else 2 * dob.zeta / wq
    lag_bound = tau * np.max(np.abs(np.gradient(F, t)[settled]))
    assert np.max(np.abs(F[settled] - F_hat[settled])) <= 1.05 * lag_bound
    # ... and the bound is tight (the lag is real, not an artefact): within 5 % of it.
    assert np.max(np.abs(F[settled] - F_hat[settled])) >= 0.95 * lag_bound


SMOOTH = SmoothAdaptiveObserver(K=72.0, L=1296.0, epsilon=0.01)


@pytest.mark.parametrize(("case", "dt"), [("lugre-62.8", 1e-5), ("lugre-220", 5e-6)])
def test_chatter_free_form_cuts_the_hold_peak_to_peak_of_u_tenfold_at_no_loss_of_itae(case, dt):
    # The paper's LuGre loops shortened to two holds (10 s) at the largest step its bristle
    # stiffness allows (1e-5 s at 62.8, 5e-6 s at 220; LuGre's docstring). The holds are the
    # second half of each half period (settle = 2.5 s, docs/chatter-free-compensation.md).
    paper = fl.get_scenario(f"paper-{case}-adaptive")
    smooth = paper.model_copy(update={"compensator": SMOOTH, "name": f"{case}-smooth"})
    runs = {}
    for name, scenario in (("paper", paper), ("smooth", smooth)):
        result = fl.simulate(scenario, t_end=10.0, dt=dt)
        pp = hold_peak_to_peak(result.t, result["u"], result["r"], settle=2.5)
        runs[name] = (result.metrics.itae, float(np.max(pp)))
    (itae_paper, pp_paper), (itae_smooth, pp_smooth) = runs["paper"], runs["smooth"]
    # Measured: the paper's relay chatters with 0.417 N·m (62.8) and 0.268 N·m (220) of
    # peak-to-peak in the holds; the smooth form 1.1e-3 and 8.9e-9 N·m; ITAE 0.0157 against
    # 0.0026 (62.8) and 0.00165 against 0.00037 (220).
    assert pp_paper > 0.2
    assert pp_smooth * 10.0 <= pp_paper
    assert itae_smooth <= 1.1 * itae_paper
