"""The periodic decay rate's closed form against the monodromy matrix built with expm."""

import math

import numpy as np
import pytest
from scipy import linalg

import frictionlab as fl
from frictionlab import analysis as an


def _brute_force_rate(K, L, tau):
    """−ln ρ(e^{A_2τ} e^{A_1τ}) / (2τ), (14) written out, scipy's expm and eigvals."""
    A1 = np.array([[-K, -1.0], [L, 0.0]])
    A2 = np.array([[-K, 1.0], [-L, 0.0]])
    monodromy = linalg.expm(A2 * tau) @ linalg.expm(A1 * tau)
    return -math.log(max(abs(np.linalg.eigvals(monodromy)))) / (2 * tau)


@pytest.mark.parametrize(
    ("K", "L", "tau"),
    [
        (72.0, 1296.0, 0.01),  # the paper's design, ζ = 1
        (72.0, 1296.0, 0.2),  # long dwell: the rate approaches α = K/2
        (20.0, 1296.0, 0.05),  # under-damped
        (200.0, 1296.0, 0.02),  # over-damped
        (200.0, 9999.0, 1.2),  # over-damped, slow q = 1: aτ = 120 (logarithmic branch), qτ = 1.2
        (200.0, 9999.0, 0.4),  # the same, qτ = 0.4 < 1
        (200.0, 9000.0, 0.5),  # aτ = 50, qτ = 15.8
    ],
)
def test_periodic_rate_is_the_monodromy_rate(K, L, tau):
    # expm of a 2x2 with entries up to e^{-aτ}: 1e-12 relative of the rate (which is
    # O(a) here, no cancellation in −ln ρ).
    expected = _brute_force_rate(K, L, tau)
    assert an.periodic_decay_rate(K, L, [tau])[0] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("tau", [0.0, -1e-3, math.nan, math.inf])
def test_dwell_times_must_be_finite_and_positive(tau):
    with pytest.raises(fl.ParameterError, match="tau must hold finite dwell times > 0 s"):
        an.periodic_decay_rate(72.0, 1296.0, [0.01, tau])
