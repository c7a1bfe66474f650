"""The sensor's velocity noise: seeded, deterministic across processes, and what it does
to the observer's estimate (its spread over seeds, predicted from the discrete observer's
own linear recursion)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import linalg, stats

from frictionlab.observers.streaming import StreamingAdaptiveObserver
from frictionlab.sim import _sensor_kernels as kern
from frictionlab.sim.sensors import Sensor, measure

TS = 1e-3
SRC = Path(__file__).resolve().parents[2] / "src"


def _fmix32_reference(h: int) -> int:
    """murmur3's fmix32 with Python's exact integers (the kernel splits the products)."""
    h ^= h >> 16
    h = (h * 0x85EBCA6B) % 2**32
    h ^= h >> 13
    h = (h * 0xC2B2AE35) % 2**32
    return h ^ (h >> 16)


def test_hash_is_murmur3s_finaliser():
    rng = np.random.default_rng(0)
    for h in [0, 1, 2**31, 2**32 - 1, *rng.integers(0, 2**32, 200).tolist()]:
        assert kern.fmix32(h) == _fmix32_reference(h)
    assert _fmix32_reference(1) == 0x514E28B7  # murmur3's published fmix32(1)


def test_noise_is_sigma_times_the_seeded_gaussian_and_has_its_std():
    """w_m - w = sigma n_k exactly; over 40000 samples the std is sigma within the 99.9 %
    chi-square interval, the mean within 3.3 standard errors, consecutive samples
    uncorrelated (|r| < 3.3/sqrt(n)) and the law normal (KS p > 1e-3)."""
    n, sigma = 40_000, 0.05
    w = np.full(n, 1.0)
    p = Sensor(velocity_noise=sigma, seed=11).resolve(TS, 100.0, 1.0)
    _, w_m = measure(p, np.zeros(n), w)
    noise = (w_m - w) / sigma
    assert np.allclose(noise[:50], [kern.gaussian(11, k) for k in range(50)], rtol=1e-12)
    lo, hi = stats.chi2.ppf([0.0005, 0.9995], n - 1) / (n - 1)
    assert lo < np.var(noise, ddof=1) < hi
    assert abs(noise.mean()) < 3.3 / math.sqrt(n)
    assert abs(np.corrcoef(noise[1:], noise[:-1])[0, 1]) < 3.3 / math.sqrt(n)
    assert stats.kstest(noise, "norm").pvalue > 1e-3


def test_same_seed_same_noise_other_seed_other_noise():
    p = Sensor(velocity_noise=1.0, seed=4).resolve(TS, 1.0, 1.0)
    a = measure(p, np.zeros(500), np.zeros(500))[1]
    b = measure(p, np.zeros(500), np.zeros(500))[1]
    c = measure(p._replace(seed=5.0), np.zeros(500), np.zeros(500))[1]
    assert np.array_equal(a, b)
    assert abs(np.corrcoef(a, c)[0, 1]) < 0.2  # independent streams: r ~ N(0, 1/500)


_SCRIPT = """
import json, sys
from frictionlab.sim import _sensor_kernels as kern
print(json.dumps([kern.gaussian(int(sys.argv[1]), k) for k in range(64)]))
"""


def test_noise_is_the_same_in_fresh_processes_with_and_without_numbas_cache(tmp_path):
    """Two new interpreters with an empty numba cache folder (the first compiles and
    writes it, the second loads it) give this process's numbers, bit for bit."""
    env = {**os.environ, "PYTHONPATH": str(SRC), "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    runs = [
        json.loads(
            subprocess.run(
                [sys.executable, "-c", _SCRIPT, "123"],
                env=env,
                capture_output=True,
                text=True,
                check=True,
                timeout=300,
            ).stdout
        )  # fmt: skip
        for _ in range(2)
    ]
    assert any((tmp_path / "cache").rglob("*.nbi"))  # the cache was written, then read
    here = [kern.gaussian(123, k) for k in range(64)]
    assert runs[0] == here and runs[1] == here


def _observer_recursion(K: float, L: float, sigma: float):
    """The adaptive streaming observer's update (implicit midpoint, one coulomb term) at
    ``sgn(w) = 1``, linear in its deviation from the noiseless equilibrium.

    With ``h = Ts/2``, ``r = 1/(1 + hK + h²L)``, ``m_k = sigma (n_{k-1} + n_k)/2`` (the
    midpoint of the measured velocity's noise): ``e = r (m_k - dw + h da)``,
    ``da' = da - Ts L e``, ``dw' = 2 (m_k - e) - dw`` (docs/multi-parameter-observer.md
    and _streaming_kernels.multi_parameter_update). State ``(dw, da, n_{k-1})``, input
    ``n_k`` white with unit variance: ``x' = A x + B n_k``.
    """
    h = 0.5 * TS
    r = 1.0 / (1.0 + h * K + h * h * L)
    # e = r (sigma/2 n_prev + sigma/2 n - dw + h da)
    e_x = r * np.array([-1.0, h, 0.5 * sigma])
    e_n = r * 0.5 * sigma
    A = np.zeros((3, 3))
    B = np.zeros(3)
    A[0] = np.array([-1.0, 0.0, sigma]) - 2.0 * e_x
    B[0] = sigma - 2.0 * e_n
    A[1] = np.array([0.0, 1.0, 0.0]) - TS * L * e_x
    B[1] = -TS * L * e_n
    B[2] = 1.0  # n_k becomes n_{k-1}
    return A, B


@pytest.mark.parametrize("sigma", [0.01, 0.04])
def test_noise_spreads_the_estimate_as_the_observers_recursion_predicts(sigma):
    """The std over 300 seeds of a_c_hat after 1 s (the error poles at 0.965, 1000
    samples: stationary) is the stationary std of the recursion above (discrete Lyapunov
    equation), within the 99.9 % chi-square interval of 300 samples; so it scales with
    the noise std. The paper's gains K = 72, L = 1296 (62)-(63), J and Fc of Table 2, the
    axis at a constant 1 rad/s (sgn(w) = 1 throughout: |n| <= 6.7, 6.7 sigma < 1)."""
    J, Fc, K, L = 3.8623e-4, 0.285, 72.0, 1296.0
    a_c = Fc / J
    n, seeds = 1000, 300
    w = np.full(n, 1.0)
    u = np.full(n, Fc)  # the torque that balances the friction: the axis keeps 1 rad/s
    finals = np.empty(seeds)
    for seed in range(seeds):
        p = Sensor(velocity_noise=sigma, seed=seed).resolve(TS, 10.0, J)
        _, w_m = measure(p, np.zeros(n), w)
        obs = StreamingAdaptiveObserver(J=J, K=K, L=L, Ts=TS, a_c_hat0=a_c, w_hat0=1.0)
        trace = obs.run(w_m, u)
        finals[seed] = trace.parameters["coulomb"][-1] / J
    A, B = _observer_recursion(K, L, sigma)
    assert np.max(np.abs(np.linalg.eigvals(A))) < 1.0
    cov = linalg.solve_discrete_lyapunov(A, np.outer(B, B))
    predicted = math.sqrt(cov[1, 1])
    lo, hi = stats.chi2.ppf([0.0005, 0.9995], seeds - 1) / (seeds - 1)
    assert lo < np.var(finals, ddof=1) / predicted**2 < hi
    assert abs(np.mean(finals) - a_c) < 3.5 * predicted / math.sqrt(seeds)  # unbiased
