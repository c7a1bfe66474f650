"""Every claim's verdict branches, on small made-up measures whose verdict is known.

The claim functions read a few members of a Reproduction (metrics, the reference, the
designs) and of TraceMeasures (hold measures, overshoots). The fakes below hold just
those; every number is made up for the branch under test, and the comment by each says
which side of the criterion's threshold it is on.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from frictionlab.report import claims
from frictionlab.report.context import ClaimContext, TraceMeasures
from frictionlab.report.framework import NOT_SUPPORTED, PARTLY, SUPPORTED
from frictionlab.report.runs import CASES, MODES
from frictionlab.report.traces import HoldStats
from frictionlab.sim.reference import SquareWave

TARGET = 737.9  # Fc/J of Table 2, rad/s² (0.285 / 3.8623e-4)


def decide(key, rep, m=None, thresholds=None):
    """The claim ``key`` of :data:`claims.CLAIMS` decided on ``rep`` and measures ``m``."""
    (spec,) = [s for s in claims.CLAIMS if s.key == key]
    return spec.evaluate(ClaimContext(rep, m), thresholds)


def metrics(itae=1.0, iae=0.1, rms_error=1e-3, final=None, ts=None, po=None):
    return SimpleNamespace(
        itae=itae,
        iae=iae,
        rms_error=rms_error,
        final_a_c_hat=final,
        a_c_hat_settling_time=ts,
        a_c_hat_overshoot_percent=po,
    )


def result(**kw):
    return SimpleNamespace(
        metrics=metrics(**kw),
        coulomb_target=TARGET,
        scenario=SimpleNamespace(reference=SquareWave(amplitude=0.02, frequency=0.1)),
    )


def reproduction(overrides=None, designs=()):
    """Every case × mode with neutral metrics (ITAE 1), ``overrides`` replacing some."""
    results = {(c, m): result() for c in CASES for m in MODES}
    results.update(overrides or {})
    return SimpleNamespace(results=results, designs=list(designs), refined={})


def holds(n=4, **fields):
    """HoldStats of ``n`` holds [1, 5) s; each field one value for every hold."""
    values = {
        "abs_error_start": 1e-3,
        "abs_error_max": 1e-3,
        "abs_error_end": 1e-3,
        "time_of_max": 1.0,
        "mean_abs_error_first_half": 1e-3,
        "mean_abs_error_second_half": 1e-3,
        "error_peak_to_peak": 1e-3,
        "reversals": 0,
        "slips": 0,
    }
    values.update(fields)
    return HoldStats(
        windows=[(1.0 + 5 * k, 5.0 + 5 * k) for k in range(n)],
        threshold=0.01,
        **{k: v if isinstance(v, list) else [v] * n for k, v in values.items()},
    )


def measures(steady=None, growth=None, overshoot=None):
    every = {(c, m): holds() for c in CASES for m in MODES}
    return TraceMeasures(
        steady={**every, **(steady or {})},
        growth={**every, **(growth or {})},
        refined_growth={},
        refined_steady={},
        overshoot={
            **{(c, m): [10.0, 5.0, 5.0, 5.0] for c in CASES for m in MODES},
            **(overshoot or {}),
        },
    )


# --- coulomb-growing-error --------------------------------------------------------


@pytest.mark.parametrize(
    ("start", "peak", "end", "verdict"),
    [
        (1e-3, 2e-3, 2e-3, SUPPORTED),  # ×2 ≥ 1.2, ends at its max (≥ 95 %)
        (1e-3, 2e-3, 1e-3, PARTLY),  # ×2, but ends at 50 % of the max
        (1e-3, 1.1e-3, 1.1e-3, NOT_SUPPORTED),  # ×1.1 < 1.2: no growth
    ],
)
def test_growing_error_verdicts(start, peak, end, verdict):
    key = ("coulomb-62.8", "none")
    m = measures(growth={key: holds(abs_error_start=start, abs_error_max=peak, abs_error_end=end)})
    assert decide("coulomb-growing-error", reproduction(), m).verdict == verdict


def test_growing_error_needs_every_hold_to_grow():
    key = ("coulomb-62.8", "none")
    # Three holds grow ×2, one only ×1.1.
    g = holds(abs_error_start=1e-3, abs_error_max=[2e-3, 2e-3, 2e-3, 1.1e-3], abs_error_end=2e-3)
    assert (
        decide("coulomb-growing-error", reproduction(), measures(growth={key: g})).verdict
        == NOT_SUPPORTED
    )


# --- coulomb-fixed-degrades --------------------------------------------------------


@pytest.mark.parametrize(
    ("itae_fixed", "reversals", "verdict"),
    [
        (3.0, 20, SUPPORTED),  # ×3 > 2, 20 per 4 s hold = 5/s ≥ 2/s
        (1.5, 20, NOT_SUPPORTED),  # ×1.5 is not > 2
        (3.0, 4, NOT_SUPPORTED),  # 4 per 4 s hold = 1/s < 2/s: no sustained oscillation
    ],
)
def test_coulomb_fixed_verdicts(itae_fixed, reversals, verdict):
    rep = reproduction({("coulomb-62.8", "fixed"): result(itae=itae_fixed)})
    m = measures(steady={("coulomb-62.8", "fixed"): holds(reversals=reversals)})
    assert decide("coulomb-fixed-degrades", rep, m).verdict == verdict


# --- coulomb-adaptive-eliminates ---------------------------------------------------


@pytest.mark.parametrize(
    ("hold_error", "final", "overshoot", "verdict"),
    [
        (1e-8, TARGET, [131.0, 2.0, 2.0, 2.0], SUPPORTED),  # 1e-5 of none's; initial 131 %
        (1e-8, TARGET, [2.0, 2.0, 2.0, 2.0], PARTLY),  # first step not above the later ones
        (1e-8, TARGET, [0.5, 0.1, 0.1, 0.1], PARTLY),  # first step below 1 %
        (5e-4, TARGET, [131.0, 2.0, 2.0, 2.0], NOT_SUPPORTED),  # 50 % of none's error
        (1e-8, 1.01 * TARGET, [131.0, 2.0, 2.0, 2.0], NOT_SUPPORTED),  # â_c 1 % off
    ],
)
def test_coulomb_adaptive_verdicts(hold_error, final, overshoot, verdict):
    key = ("coulomb-62.8", "adaptive")
    rep = reproduction({key: result(final=final, po=0.0)})
    m = measures(
        steady={
            key: holds(mean_abs_error_first_half=hold_error, mean_abs_error_second_half=hold_error)
        },
        overshoot={key: overshoot},
    )
    claim = decide("coulomb-adaptive-eliminates", rep, m)
    assert claim.verdict == verdict
    assert f"{overshoot[0]:.3g} % at the first step" in claim.evidence


# --- design-trends -----------------------------------------------------------------


def designs(ts_sim, po_sim):
    theory = [(0.2, 50.0), (0.3, 20.0), (0.4, 5.0), (0.5, 0.0)]  # Ts (s), PO (%)
    return [
        (SimpleNamespace(settling_time=ts, overshoot_percent=po), result(ts=a, po=b))
        for (ts, po), a, b in zip(theory, ts_sim, po_sim, strict=True)
    ]


@pytest.mark.parametrize(
    ("ts_sim", "po_sim", "verdict"),
    [
        ([0.3, 0.5, 0.6, 0.9], [40.0, 30.0, 8.0, 1.0], SUPPORTED),  # same order: ρ = 1, 1
        ([0.9, 0.6, 0.5, 0.3], [40.0, 30.0, 8.0, 1.0], NOT_SUPPORTED),  # Ts reversed: ρ = −1
        ([0.3, 0.5, 0.6, 0.9], [1.0, 8.0, 30.0, 40.0], NOT_SUPPORTED),  # PO reversed
        ([0.3, 0.5, 0.6, None], [40.0, 30.0, 8.0, 1.0], NOT_SUPPORTED),  # one never settles
    ],
)
def test_design_trend_verdicts(ts_sim, po_sim, verdict):
    rep = reproduction(designs=designs(ts_sim, po_sim))
    assert decide("design-trends", rep).verdict == verdict


# --- lugre-fixed-chatters ----------------------------------------------------------


@pytest.mark.parametrize(
    ("fixed", "verdict"),
    [
        ({"reversals": 40, "error_peak_to_peak": 1e-2}, SUPPORTED),  # 10/s; ×100 adaptive's
        ({"reversals": [40, 40, 40, 4], "error_peak_to_peak": 1e-2}, NOT_SUPPORTED),  # 1/s once
        ({"reversals": 40, "error_peak_to_peak": 5e-4}, NOT_SUPPORTED),  # ×5 < ×10 adaptive's
        ({"reversals": 10, "error_peak_to_peak": 1e-2}, NOT_SUPPORTED),  # 2.5/s < 2 × none's 2/s
    ],
)
def test_lugre_chattering_verdicts(fixed, verdict):
    case = "lugre-62.8"
    m = measures(
        steady={
            (case, "fixed"): holds(**fixed),
            (case, "none"): holds(reversals=8),  # 2/s
            (case, "adaptive"): holds(error_peak_to_peak=1e-4),
        }
    )
    assert decide("lugre-fixed-chatters", reproduction(), m).verdict == verdict


# --- lugre-hunting -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("slips", "peak_to_peak", "verdict"),
    [
        (4, 1e-2, SUPPORTED),  # ≥ 2 slips, 10 mrad = 50 % of the 20 mrad amplitude
        ([4, 4, 1, 4], 1e-2, NOT_SUPPORTED),  # one hold with a single slip
        (4, 1e-3, NOT_SUPPORTED),  # 1 mrad = 5 % < 10 % of the amplitude
    ],
)
def test_hunting_verdicts(slips, peak_to_peak, verdict):
    m = measures(
        steady={("lugre-62.8", "none"): holds(slips=slips, error_peak_to_peak=peak_to_peak)}
    )
    assert decide("lugre-hunting", reproduction(), m).verdict == verdict


# --- adaptive-best -----------------------------------------------------------------


def test_adaptive_best_verdicts():
    best = {(c, "adaptive"): result(itae=0.1) for c in CASES}  # ×10 below none, fixed (1)
    assert decide("adaptive-best", reproduction(best)).verdict == SUPPORTED
    # Fixed compensation beats the adaptive observer in one case.
    one_lost = {**best, ("lugre-220", "fixed"): result(itae=0.05)}
    claim = decide("adaptive-best", reproduction(one_lost))
    assert claim.verdict == NOT_SUPPORTED
    assert "fixed is best" in claim.evidence


# --- hunting-fades -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("high", "verdict", "words"),
    [
        ({"error_peak_to_peak": 1e-3, "slips": 0}, SUPPORTED, "vanishes"),  # ×0.1, no slips
        ({"error_peak_to_peak": 1e-3, "slips": 8}, PARTLY, "slips more often"),  # 2/s vs 1/s
        ({"error_peak_to_peak": 1e-3, "slips": 2}, PARTLY, "slips less often"),  # 0.5/s vs 1/s
        ({"error_peak_to_peak": 8e-3, "slips": 4}, NOT_SUPPORTED, "somewhat smaller"),  # ×0.8
        ({"error_peak_to_peak": 2e-2, "slips": 4}, NOT_SUPPORTED, "does not get smaller"),
    ],
)
def test_hunting_fades_verdicts_and_words(high, verdict, words):
    m = measures(
        steady={
            ("lugre-62.8", "none"): holds(error_peak_to_peak=1e-2, slips=4),  # 1 slip/s
            ("lugre-220", "none"): holds(**high),
        }
    )
    claim = decide("hunting-fades", reproduction(), m)
    assert claim.verdict == verdict
    assert words in claim.evidence
    assert ("does not vanish" in claim.evidence) == (high["slips"] > 0)


# --- fixed-220-deteriorates --------------------------------------------------------


@pytest.mark.parametrize(
    ("fixed", "verdict"),
    [
        ({"itae": 2.0, "iae": 0.2, "rms_error": 2e-3}, SUPPORTED),  # all three above none's
        ({"itae": 2.0, "iae": 0.05, "rms_error": 5e-4}, PARTLY),  # ITAE only
        ({"itae": 0.5, "iae": 0.05, "rms_error": 5e-4}, NOT_SUPPORTED),  # all three below
    ],
)
def test_fixed_220_verdicts(fixed, verdict):
    rep = reproduction({("lugre-220", "fixed"): result(**fixed)})
    assert decide("fixed-220-deteriorates", rep, measures()).verdict == verdict


@pytest.mark.parametrize(
    ("reversals", "words"), [(40, "oscillates more"), (4, "oscillates about as much")]
)
def test_fixed_220_says_how_much_it_oscillates(reversals, words):
    m = measures(
        steady={
            ("lugre-220", "fixed"): holds(reversals=reversals),
            ("lugre-220", "none"): holds(reversals=4),
        }
    )
    assert words in decide("fixed-220-deteriorates", reproduction(), m).evidence


# --- observer-redundant-220 --------------------------------------------------------


@pytest.mark.parametrize(
    ("itae_adaptive_220", "verdict", "words"),
    [
        (0.21, SUPPORTED, "less than half"),  # ×4.8 at 220, below half the ×10 at 62.8
        (0.1, NOT_SUPPORTED, "about the same factor"),  # ×10 at both
        (0.05, NOT_SUPPORTED, "larger factor"),  # ×20 at 220
    ],
)
def test_redundant_220_verdicts_and_words(itae_adaptive_220, verdict, words):
    rep = reproduction(
        {
            ("lugre-62.8", "adaptive"): result(itae=0.1),  # ×10 below none's 1
            ("lugre-220", "adaptive"): result(itae=itae_adaptive_220),
        }
    )
    claim = decide("observer-redundant-220", rep)
    assert claim.verdict == verdict
    assert words in claim.evidence


# --- overshoot-220 -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("at_220", "verdict"),
    [
        ({"none": 2.0, "fixed": 2.0, "adaptive": 2.0}, SUPPORTED),  # all below the 5 % at 62.8
        ({"none": 2.0, "fixed": 8.0, "adaptive": 2.0}, PARTLY),  # fixed rises
        ({"none": 8.0, "fixed": 8.0, "adaptive": 5.0}, NOT_SUPPORTED),  # none lower (5 = 5)
    ],
)
def test_overshoot_220_verdicts(at_220, verdict):
    # The first entry (the step from rest) is left out of the mean: 99 % must not count.
    over = {("lugre-220", k): [99.0, v, v, v] for k, v in at_220.items()}
    claim = decide("overshoot-220", reproduction(), measures(overshoot=over))
    assert claim.verdict == verdict
    assert "40 mrad jump" in claim.criterion  # 2 × the 0.02 rad amplitude


# --- degenerate input: an error, never a verdict ----------------------------------


def test_no_hold_window_is_an_error_naming_the_run():
    m = measures(steady={("lugre-62.8", "none"): holds(n=0)})
    with pytest.raises(ValueError, match="lugre-hunting.*lugre-62.8 none.*no hold window"):
        decide("lugre-hunting", reproduction(), m)
    g = measures(growth={("coulomb-62.8", "none"): holds(n=0)})
    with pytest.raises(ValueError, match="coulomb-62.8 none"):
        decide("coulomb-growing-error", reproduction(), g)


def test_nan_itae_is_an_error_not_a_verdict():
    # NaN adaptive ITAE at 220: min() over the modes would skip it and pass.
    rep = reproduction(
        {(c, "adaptive"): result(itae=0.1) for c in CASES}
        | {("lugre-220", "adaptive"): result(itae=np.nan)}
    )
    with pytest.raises(ValueError, match="adaptive-best.*lugre-220 adaptive ITAE"):
        decide("adaptive-best", rep)
    with pytest.raises(ValueError, match="lugre-220 adaptive ITAE"):
        decide("observer-redundant-220", rep)


def test_nan_overshoot_is_an_error_not_a_verdict():
    over = {("lugre-220", "fixed"): [3.0, np.nan, 1.0, 1.0]}
    with pytest.raises(ValueError, match="overshoot-220.*lugre-220 fixed position overshoot"):
        decide("overshoot-220", reproduction(), measures(overshoot=over))
    missing = {("coulomb-62.8", "adaptive"): [131.0]}  # no reversal to compare with
    with pytest.raises(ValueError, match="fewer than 2"):
        decide(
            "coulomb-adaptive-eliminates",
            reproduction({("coulomb-62.8", "adaptive"): result(final=TARGET)}),
            measures(overshoot=missing),
        )


def test_empty_hold_stats_raise_instead_of_dividing_by_zero():
    empty = holds(n=0)
    for measure in ("duration", "reversal_rate", "slip_rate", "max_peak_to_peak"):
        with pytest.raises(ValueError, match="no hold window"):
            getattr(empty, measure)


# --- the thresholds table: the same measures, a threshold moved across them -------------


@pytest.mark.parametrize(
    ("thresholds", "verdict"),
    [
        ({}, SUPPORTED),  # the defaults: ITAE ×3 > 2, 5 reversals/s ≥ 2
        ({"itae_ratio": 3.5}, NOT_SUPPORTED),  # ×3 is not > 3.5
        ({"itae_ratio": 2.9}, SUPPORTED),  # ×3 > 2.9
        ({"reversal_rate": 5.5}, NOT_SUPPORTED),  # 5/s < 5.5/s
        ({"reversal_rate": 4.5}, SUPPORTED),  # 5/s ≥ 4.5/s
    ],
)
def test_a_verdict_flips_where_its_threshold_crosses_the_measure(thresholds, verdict):
    rep = reproduction({("coulomb-62.8", "fixed"): result(itae=3.0)})
    m = measures(steady={("coulomb-62.8", "fixed"): holds(reversals=20)})  # 20 / 4 s = 5/s
    claim = decide("coulomb-fixed-degrades", rep, m, thresholds)
    assert claim.verdict == verdict
    # The criterion sentence is written from the thresholds used.
    used = {**claims.THRESHOLDS["coulomb-fixed-degrades"], **thresholds}
    assert f"more than {used['itae_ratio']:g} ×" in claim.criterion


def test_growing_error_flips_with_its_rise_threshold():
    key = ("coulomb-62.8", "none")
    m = measures(growth={key: holds(abs_error_start=1e-3, abs_error_max=2e-3, abs_error_end=2e-3)})
    assert decide("coulomb-growing-error", reproduction(), m).verdict == SUPPORTED  # ×2 ≥ 1.2
    assert (
        decide("coulomb-growing-error", reproduction(), m, {"rise": 2.5}).verdict == NOT_SUPPORTED
    )


def test_every_claim_has_an_entry_in_the_table_and_unknown_names_are_refused():
    keys = list(claims.THRESHOLDS)
    assert len(keys) == 11 and len(set(keys)) == 11
    with pytest.raises(ValueError, match="no threshold"):
        decide("coulomb-fixed-degrades", reproduction(), measures(), {"itae": 2.0})
    with pytest.raises(ValueError, match="no claim"):
        claims.evaluate_claims(reproduction(), measures(), thresholds={"no-such-claim": {}})
