"""The claims beyond the paper (frictionlab.report.beyond): every verdict branch.

The fakes hold just what each claim reads; every number is made up for the branch under
test, and the comment by each says which side of its threshold
(:data:`frictionlab.report.beyond.BEYOND_THRESHOLDS`) it is on.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from frictionlab.errors import ParameterError
from frictionlab.report import beyond, drift_claim
from frictionlab.report.context import DRIFT_CASES, ClaimContext
from frictionlab.report.drift import HoldDrift
from frictionlab.report.framework import NOT_SUPPORTED, PARTLY, SUPPORTED
from frictionlab.report.traces import hold_peak_to_peak

TARGET = 737.9  # Fc/J of Table 2, rad/s² (0.285 / 3.8623e-4)


def decide(key, rep, drifts=None, thresholds=None):
    """The claim ``key`` of :data:`beyond.BEYOND_CLAIMS` decided on ``rep`` and ``drifts``."""
    (spec,) = [s for s in beyond.BEYOND_CLAIMS if s.key == key]
    return spec.evaluate(ClaimContext(rep, drifts=dict(drifts or {})), thresholds)


class Run:
    """A run: trace series by name, metrics, the scenario's name, step and compensator."""

    def __init__(self, series=None, t_end=15.0, dt=1e-6, kind="adaptive", **metrics):
        self._series = series or {}
        self.t = self._series.get("t")
        self.coulomb_target = TARGET
        self.metrics = SimpleNamespace(**{"itae": 1.0, "rms_error": 1e-3, "final_a_c_hat": 300.0,
                                          **metrics})  # fmt: skip
        self.scenario = SimpleNamespace(
            name="fake",
            settings=SimpleNamespace(t_end=t_end, dt=dt),
            compensator=SimpleNamespace(kind=kind),
        )

    def __getitem__(self, name):
        return self._series[name]


def long_hold(final):
    """The long-hold run, ending with â_c = ``final``."""
    return Run({"a_c_hat": np.array([700.0, final])})


def drift(fall_measured=390.0, fall_predicted=393.0, rate=0.16, dwell_rate=0.03):
    """One case's HoldDrift with four identical holds."""
    n = 4
    return HoldDrift(
        windows=[(0.3 + 5 * k, 5.0 + 5 * k) for k in range(n)],
        a_start=[736.0] * n,
        a_end=[736.0 - fall_measured] * n,
        fall_measured=[fall_measured] * n,
        fall_predicted=[fall_predicted] * n,
        rate_measured=[rate] * n,
        rate_predicted=[rate] * n,
        dwell_rate=[dwell_rate] * n,
        # 0.625 ms, the median dwell time of the paper's LuGre holds (any > 0 will do).
        dwells=np.full(100, dwell_rate_to_dwell(dwell_rate)),
        K=72.0,
        L=1296.0,
    )


def dwell_rate_to_dwell(rate):
    """The dwell time whose periodic rate of (13) is ``rate``: rate ≈ K L τ²/12 (short τ)."""
    return float(np.sqrt(rate * 12 / (72.0 * 1296.0)))


def rep(**extra):
    return SimpleNamespace(results={}, refined={}, extra=extra)


def falling(rate, t_end=3.0):
    """A run whose â_c falls linearly at ``rate`` rad/s³ from 736 rad/s², 1 kHz, 0…t_end."""
    t = np.arange(int(round(t_end * 1000)) + 1) * 1e-3
    return Run({"t": t, "a_c_hat": 736.0 - rate * t}, t_end=t_end)


def drift_rep(final=0.7, ratio_k=1.0, ratio_l=0.5):
    """The runs of the drift claim: the long hold ending at ``final``, the paper's first
    hold falling at 91 rad/s³ (the measured rate over [1, 3] s), the gain runs at
    ``ratio_k`` and ``ratio_l`` times that rate."""
    r = rep(
        **{
            "long-hold": long_hold(final),
            "gain-2K": falling(91.0 * ratio_k),
            "gain-half-L": falling(91.0 * ratio_l),
        }
    )
    r.results[("lugre-62.8", "adaptive")] = falling(91.0, t_end=20.0)
    return r


# --- lugre-estimate-drift ----------------------------------------------------------


@pytest.mark.parametrize(
    ("final", "predicted", "dwell_rate", "ratio_k", "verdict"),
    [
        (0.7, 393.0, 0.03, 1.0, SUPPORTED),  # 0.09 % ≤ 1 %; 0.8 % ≤ 5 %; 0.03 ≤ 0.5·0.16; ×1
        (20.0, 393.0, 0.03, 1.0, PARTLY),  # 2.7 % of Fc/J > 1 %: the target is not 0
        (0.7, 450.0, 0.03, 1.0, PARTLY),  # L·TV 15 % off the fall > 5 %
        (0.7, 393.0, 0.1, 1.0, PARTLY),  # (13) decays at 0.1 > 0.08: could be its convergence
        (0.7, 393.0, 0.03, 2.0, PARTLY),  # doubling K doubles the fall, as (13)'s decay would
        (20.0, 450.0, 0.03, 1.0, NOT_SUPPORTED),  # two of four fail
    ],
)
def test_drift_verdicts(final, predicted, dwell_rate, ratio_k, verdict):
    drifts = {c: drift(fall_predicted=predicted, dwell_rate=dwell_rate) for c in DRIFT_CASES}
    claim = decide("lugre-estimate-drift", drift_rep(final, ratio_k=ratio_k), drifts)
    assert claim.verdict == verdict
    assert claim.figure == "Figure 4"
    # The theory rate is recomputed from the dwell times, not copied from dwell_rate (the
    # dwell times come from K L τ²/12, the short-τ limit, which is 0.2–1 % off here).
    assert claim.numbers["dwell_decay_rate_lugre-62.8"] == pytest.approx(dwell_rate, rel=2e-2)
    assert claim.numbers["fall_rate_paper"] == pytest.approx(91.0)
    assert claim.numbers["fall_rate_ratio_2K"] == pytest.approx(ratio_k)


@pytest.mark.parametrize(
    ("ratio_l", "verdict"),
    [(0.53, SUPPORTED), (0.56, PARTLY), (0.44, PARTLY)],  # 0.5 ± 10 %: 0.45…0.55
)
def test_drift_fall_must_halve_with_l(ratio_l, verdict):
    drifts = {c: drift() for c in DRIFT_CASES}
    assert decide("lugre-estimate-drift", drift_rep(ratio_l=ratio_l), drifts).verdict == verdict


@pytest.mark.parametrize(
    ("dwell", "verdict"),
    [
        (1e-3, SUPPORTED),  # rate(1 ms) = 0.0078 1/s (test_drift.py) ≤ 0.5·0.16
        (5e-3, PARTLY),  # rate(5 ms) = 36 − asinh(0.18)/5e-3 = 0.19 1/s > 0.08
    ],
)
def test_drift_checks_the_step_grid_dwell_record_too(dwell, verdict):
    drifts = {c: drift(dwell_rate=0.003) for c in DRIFT_CASES}
    r = drift_rep()
    # A record of 1000 dwells in a narrow bin at ``dwell``, one 0.2 s dwell of a move (left
    # out: above CHATTER_DWELL_MAX) and the open last bin.
    record = SimpleNamespace(
        edges=np.array([0.99 * dwell, 1.01 * dwell, 0.19, 0.21, np.inf]),
        counts=np.array([1000.0, 0.0, 1.0, 0.0]),
    )
    r.results[("lugre-62.8", "adaptive")].dwell = record
    claim = decide("lugre-estimate-drift", r, drifts)
    assert claim.verdict == verdict
    expected = 36 - np.arcsinh(36 * dwell) / dwell  # rate(τ) = a − asinh(aτ)/τ at ζ = 1
    got = claim.numbers["dwell_decay_rate_step_grid_lugre-62.8"]
    assert got == pytest.approx(expected, rel=1e-3)  # the bin centre is 1e-4 off dwell


def test_drift_needs_every_case_to_pass_the_theory_check():
    drifts = {"lugre-62.8": drift(dwell_rate=0.03), "lugre-220": drift(dwell_rate=0.1)}
    claim = decide("lugre-estimate-drift", drift_rep(), drifts)
    assert claim.verdict == PARTLY  # 220: 0.1 > 0.5 · 0.16


def test_drift_threshold_flips_the_verdict():
    drifts = {c: drift() for c in DRIFT_CASES}
    r = drift_rep()
    # The prediction is 393/390 − 1 = 0.77 % off: a 0.5 % tolerance fails it.
    tight = {"prediction_error": 0.005}
    assert decide("lugre-estimate-drift", r, drifts).verdict == SUPPORTED
    assert decide("lugre-estimate-drift", r, drifts, tight).verdict == PARTLY


def test_drift_without_the_long_hold_is_left_out_and_nan_is_an_error():
    drifts = {c: drift() for c in DRIFT_CASES}
    assert decide("lugre-estimate-drift", rep(), drifts) is None
    assert (
        decide("lugre-estimate-drift", rep(**{"long-hold": long_hold(0.7)}), drifts) is None
    )  # no gain runs
    broken = {c: drift(rate=float("nan")) for c in DRIFT_CASES}
    with pytest.raises(ParameterError, match="drift rate"):
        decide("lugre-estimate-drift", drift_rep(), broken)
    with pytest.raises(ParameterError, match="rate of fall"):
        decide("lugre-estimate-drift", drift_rep(ratio_k=-1.0), drifts)  # rising: not a fall


# --- coulomb-stick-step ------------------------------------------------------------


def stick_run(rms_error=1e-3, end=2e-3):
    """20 s at 1 kHz, ±0.02 rad square wave at 0.1 Hz; in every hold e rises linearly
    from 1 mrad (at +0.3 s) to 2 mrad at +2.5 s and then goes to ``end`` at the hold's end."""
    t = np.arange(20_001) * 1e-3
    r = np.where((t // 5.0) % 2 == 0, 0.02, -0.02)
    s = t % 5.0
    e = np.interp(s, [0.0, 0.3, 2.5, 5.0], [0.0, 1e-3, 2e-3, end])
    return Run({"t": t, "r": r, "e": e, "w": np.zeros_like(t)}, rms_error=rms_error)


@pytest.mark.parametrize(
    ("rms_half", "verdict"),
    [
        (1.01e-3, SUPPORTED),  # +1 % ≤ 2 %
        (0.99e-3, SUPPORTED),  # −1 %
        (1.22e-3, NOT_SUPPORTED),  # +22 %, as the pure sgn model today
    ],
)
def test_stick_verdicts(rms_half, verdict):
    r = rep(stick=stick_run(), **{"stick-half-dt": stick_run(rms_error=rms_half)})
    claim = decide("coulomb-stick-step", r)
    assert claim.verdict == verdict and claim.figure == "Figure 2"
    assert claim.numbers["change_stick"] == pytest.approx(rms_half / 1e-3 - 1)


def test_stick_shows_the_pure_sgn_model_beside_it():
    key = ("coulomb-62.8", "none")
    r = rep(stick=stick_run(), **{"stick-half-dt": stick_run()})
    # The pure sgn model at dt and dt/2: 2.504 and 3.052 mrad (the reproduction at 1 µs).
    r.results[key], r.refined[key] = Run(rms_error=2.504e-3), Run(rms_error=3.052e-3)
    claim = decide("coulomb-stick-step", r)
    assert claim.numbers["change_sgn"] == pytest.approx(3.052 / 2.504 - 1)
    assert "+22 %" in claim.evidence


@pytest.mark.parametrize(
    ("end", "words"),
    [
        (2e-3, "is met there"),  # grows ×2 ≥ 1.2 and ends at its maximum (100 % ≥ 95 %)
        (1e-3, "is met for the growth only"),  # ends at 50 % of the maximum < 95 %
    ],
)
def test_stick_checks_the_papers_growing_error_on_the_stick_plant(end, words):
    r = rep(stick=stick_run(end=end), **{"stick-half-dt": stick_run()})
    claim = decide("coulomb-stick-step", r)
    assert words in claim.evidence
    # |e| at +0.3 s is 1 mrad (the window's first sample), the maximum 2 mrad: ×2.
    assert claim.numbers["stick_rise_ratio"] == pytest.approx([2.0] * 4, rel=1e-2)
    assert "grows ×2 from 0.3 s" in claim.evidence  # one value where every hold agrees


def test_stick_without_its_runs_is_left_out_and_a_zero_rms_is_an_error():
    assert decide("coulomb-stick-step", rep(stick=Run())) is None
    r = rep(stick=stick_run(rms_error=0.0), **{"stick-half-dt": stick_run()})
    with pytest.raises(ParameterError, match="RMS"):
        decide("coulomb-stick-step", r)


# --- chatter-free ------------------------------------------------------------------


def square_run(u_amplitude, itae, kind):
    """20 s at 10 kHz, r a ±0.02 rad square wave at 0.1 Hz, u a 700 Hz oscillation."""
    t = np.arange(200_001) * 1e-4
    r = np.where((t // 5.0) % 2 == 0, 0.02, -0.02)
    u = u_amplitude * np.sign(np.sin(2 * np.pi * 700 * t + 0.1))
    return Run({"t": t, "r": r, "u": u}, kind=kind, itae=itae)


@pytest.mark.parametrize(
    ("free_amplitude", "itae_free", "verdict"),
    [
        (0.02, 1.05, SUPPORTED),  # peak-to-peak 0.04 vs 0.56: ×14 ≥ 10; ITAE +5 % ≤ 10 %
        (0.02, 0.13, SUPPORTED),  # ITAE −87 % (as measured): better is no failure
        (0.02, 1.2, PARTLY),  # quiet, but ITAE +20 % > 10 %
        (0.1, 1.05, PARTLY),  # ×2.8 < 10
        (0.1, 1.2, NOT_SUPPORTED),  # ×2.8 and ITAE +20 %
    ],
)
def test_chatter_free_verdicts(free_amplitude, itae_free, verdict):
    r = rep(**{"chatter-free": square_run(free_amplitude, itae_free, "adaptive-smooth")})
    r.results[("lugre-62.8", "adaptive")] = square_run(0.28, 1.0, "adaptive")  # 0.56 p-p
    claim = decide("chatter-free", r)
    assert claim.verdict == verdict and claim.figure == "Figure 4"
    assert claim.numbers["u_peak_to_peak_paper"] == pytest.approx([0.56] * 4)
    assert "adaptive-smooth" in claim.paper


def test_chatter_free_without_its_run_is_left_out():
    assert decide("chatter-free", rep()) is None


def test_evaluate_returns_only_the_decidable_claims_and_refuses_unknown_names():
    drifts = {c: drift() for c in DRIFT_CASES}
    r = drift_rep()
    assert [c.key for c in beyond.evaluate_beyond_claims(r, drifts)] == ["lugre-estimate-drift"]
    with pytest.raises(ParameterError, match="no claim"):
        beyond.evaluate_beyond_claims(r, drifts, thresholds={"nonsense": {}})
    with pytest.raises(ParameterError, match="no threshold"):
        beyond.evaluate_beyond_claims(r, drifts, thresholds={"chatter-free": {"x": 1.0}})


def test_drift_says_where_the_decay_curve_reaches_the_drift_rate():
    # All dwell times 1 ms; rate(τ) = 36 − asinh(36τ)/τ reaches 0.16 1/s at τ ≈ 4.57 ms
    # (rate(4.6 ms) = 36 − (0.1656 − 0.1656³/6 + 3·0.1656⁵/40)/4.6e-3 = 0.1625 by hand).
    d = drift(rate=0.16)
    d = HoldDrift(**{**d.__dict__, "dwells": np.full(10, 1e-3)})
    text = drift_claim._crossing_text(d, 0.16)
    assert "τ = 4.6 ms" in text and "longer than 100 % of" in text
    assert drift_claim._crossing_text(d, 40.0) == ""  # above K/2 = 36: the curve never gets there


def test_extra_runs_are_the_long_hold_and_the_registered_blocks():
    from frictionlab.friction.models import FRICTION_MODELS
    from frictionlab.report.runs import (
        STICK_MODEL,
        ReproductionSettings,
        chatter_free_kind,
        extra_scenarios,
        plan_runs,
    )

    settings = ReproductionSettings()
    runs = extra_scenarios(settings)
    long = runs["long-hold"]
    # One step of the paper's 0.02 rad (section 4) held 15 s, the paper's observer and step.
    assert long.reference.kind == "step" and long.reference.amplitude == 0.02
    assert long.settings.t_end == 15.0 and long.settings.dt == 1e-6
    assert (long.compensator.K, long.compensator.L) == (72.0, 1296.0)
    assert long.friction.model == "lugre"
    # K doubled and L halved from the paper's 72, 1296; 3 s each.
    gains = {k: (runs[k].compensator.K, runs[k].compensator.L) for k in ("gain-2K", "gain-half-L")}
    assert gains == {"gain-2K": (144.0, 1296.0), "gain-half-L": (72.0, 648.0)}
    assert runs["gain-2K"].settings.t_end == 3.0
    assert ("stick" in runs) == ("stick-half-dt" in runs) == (STICK_MODEL in FRICTION_MODELS)
    assert ("chatter-free" in runs) == (chatter_free_kind() is not None)
    if "stick" in runs:
        assert runs["stick-half-dt"].settings.dt == runs["stick"].settings.dt / 2 == 5e-7
    keys, _ = plan_runs(settings)
    assert [k for k in keys if k.startswith("extra/")] == [f"extra/{k}" for k in runs]


def test_hold_peak_to_peak_per_hold_and_a_jump_at_the_end_is_no_hold():
    # Holds [0, 5), [5, 10), ... of 20 s; u = 0.28 sgn(sin): 0.56 in each of the four
    # second halves; the jump at the last sample (t = 20 s) opens no hold.
    run = square_run(0.28, 1.0, "adaptive")
    assert hold_peak_to_peak(run, "u", skip=2.5) == pytest.approx([0.56] * 4)
    with pytest.raises(ParameterError, match="no hold"):
        hold_peak_to_peak(run, "u", skip=6.0)


# --- issue 20: what the drift claim says, and the chatter-free claim's fragility -------


def sliding_drift(bristle=0.55, signed=0.86, level=496.0, mean=504.0):
    """A HoldDrift with the half-cycle measures of the paper's 62.8 rad/s holds (the
    quick reproduction's numbers: 55 % near z_ss, friction of the sign of w 86 % of the
    time, 47 µrad per half cycle against 8.2 µrad, Coulomb level 496 against mean â_c 504)."""
    d = drift()
    n = len(d.windows)
    return HoldDrift(
        **{
            **d.__dict__,
            "a_mean": [mean] * n,
            "coulomb_level": [level] * n,
            "bristle_fraction": [bristle] * n,
            "bristle_fraction_median": [0.5] * n,
            "friction_sign_fraction": [signed] * n,
            "travel_per_half_cycle": [47e-6] * n,
            "bristle_length": [8.2e-6] * n,
        }
    )


def test_drift_evidence_has_the_bristle_fraction_and_the_coulomb_level_not_a_plant_at_rest():
    drifts = {c: sliding_drift() for c in DRIFT_CASES}
    claim = decide("lugre-estimate-drift", drift_rep(), drifts)
    assert claim.verdict == SUPPORTED
    quantities = " | ".join(r.quantity for r in claim.rows)
    assert "z·sgn(w) ≥ 0.9 z_ss(w)" in quantities
    assert "least-squares Coulomb level ⟨F sgn w⟩/J" in quantities
    values = " | ".join(r.value for r in claim.rows)
    assert "55 %" in values and "86 %" in values  # the fractions, as percent
    assert "496 against 504 rad/s²" in values  # the level beside the mean â_c
    assert "47 / 8.2 µrad = 5.7" in values  # 47/8.2 = 5.73 bristle lengths
    assert claim.numbers["bristle_fraction_lugre-62.8"] == pytest.approx(0.55)
    assert claim.numbers["coulomb_level_lugre-220"] == [496.0] * 4
    text = claim.evidence + " " + claim.conclusion
    for wrong in ("at rest", "no friction that switches", "consistent with a plant at rest"):
        assert wrong not in text
    assert "the plant slides" in claim.conclusion and "bias of (12)" in claim.conclusion
    assert "5.7 bristle lengths each half cycle" in claim.conclusion


def test_drift_conclusion_says_what_failed_when_the_computations_disagree():
    drifts = {c: sliding_drift() for c in DRIFT_CASES}
    claim = decide("lugre-estimate-drift", drift_rep(ratio_k=2.0, ratio_l=1.0), drifts)
    assert claim.verdict == PARTLY  # the scaling fails (×2 and ×1), the rest holds
    assert claim.conclusion.startswith("The computations do not explain the drift")
    assert "scale with L alone" in claim.conclusion


def with_slip(run, size, after=1.2):
    """``run`` with ``u`` moved by ``size`` N·m for 0.1 s at ``after`` s into each hold (a
    slip after the move: inside the windows from 1 s, outside those from 2.5 s)."""
    t = run.t
    u = run["u"] + np.where(((t % 5.0) >= after) & ((t % 5.0) < after + 0.1), size, 0.0)
    return Run({"t": t, "r": run["r"], "u": u}, kind=run.scenario.compensator.kind,
               itae=run.metrics.itae)  # fmt: skip


def test_chatter_free_verdict_says_its_evidence_is_fragile():
    paper = square_run(0.28, 1.0, "adaptive")  # 0.56 N·m peak-to-peak
    free = with_slip(square_run(0.02, 0.13, "adaptive-smooth"), 0.5)  # 0.04; 0.54 from 1 s
    r = rep(**{"chatter-free": free})
    r.results[("lugre-62.8", "adaptive")] = paper
    claim = decide("chatter-free", r)
    assert claim.verdict == SUPPORTED  # ×14 from 2.5 s, ITAE −87 %: the criterion holds
    # From 1 s: 0.56/0.54 = ×1.04 < 10, so the verdict carries the fragility.
    assert claim.caveat == "fragile: ×1 from 1 s after the jump in the worst hold"
    assert "the evidence is fragile" in claim.conclusion
    assert claim.numbers["peak_ratio_from_steady_skip"] == pytest.approx([0.56 / 0.54] * 4)
    # A run at dt/2 whose u is 0.0736 N·m peak-to-peak from 2.5 s: ×7.6 (as measured at
    # dt = 5e-7 s, docs/chatter-free-compensation.md) is fragile too, and said so.
    half = square_run(0.0368, 0.13, "adaptive-smooth")
    r = rep(**{"chatter-free": square_run(0.02, 0.13, "adaptive-smooth"),
               "chatter-free-half-dt": half})  # fmt: skip
    r.results[("lugre-62.8", "adaptive")] = paper
    claim = decide("chatter-free", r)
    assert claim.numbers["peak_ratio_half_dt"] == pytest.approx([0.56 / 0.0736] * 4)
    assert claim.caveat == "fragile: ×7.6 at dt/2 in the worst hold"
    # Robust from 1 s and at dt/2 alike: no caveat, and the conclusion says it holds.
    r.extra["chatter-free-half-dt"] = square_run(0.02, 0.13, "adaptive-smooth")
    claim = decide("chatter-free", r)
    assert claim.caveat == ""
    assert "it holds from 1 s after each jump and at dt/2 too" in claim.conclusion
