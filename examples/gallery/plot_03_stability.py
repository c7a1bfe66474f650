"""
Stability of the switching error system (13)–(32)
=================================================

The estimation errors ``e = [e_w, e_a]`` obey ``ė = A_σ(t) e`` (17), switching between
``A_1`` and ``A_2`` of (14) with the sign of the velocity. Each subsystem is stable;
``V = e_w²/2 + e_a²/(2L)`` (7), (20) is a common Lyapunov function (21) whose
derivative ``−K e_w²`` (11) is only semi-definite, and ``(A_i, C)`` with ``C`` of (22) is
observable. Proposition 2.2 gives exponential decay when the dwell time exceeds
``ln M / δ`` (32), with ``M``, ``δ`` of (30); Remark 2.3 leaves open how the decay
rate depends on the dwell time. This example computes all of it for the paper's gains.
"""

import numpy as np

import frictionlab as fl
from frictionlab.analysis import decay_rate_curve
from frictionlab.plotting import decay_rate_figure

K, L = 72.0, 1296.0

# %%
# The checks of section 2.2
# -------------------------

s = fl.analyse_stability(K, L)
print("eigenvalues of A_1 and A_2 (1/s):", np.round(s.eigenvalues, 6))
print(f"decay rate of each subsystem alpha = {s.spectral_abscissa:.6g} 1/s")
print(f"common Lyapunov function (21): relative residual {s.common_lyapunov_residual:.1e}")
print(f"(A_i, C) observable: {s.observable}")
print(
    f"(30): M = {s.M:.6g}, delta = {s.delta:.6g} 1/s; dwell-time bound (32) "
    f"ln M / delta = {s.dwell_time_bound:.6g} s"
)

# %%
# Decay rate against dwell time
# -----------------------------
# The exact decay rate under periodic switching (from the monodromy matrix), a few
# Monte-Carlo estimates under random dwell times, and the lower bound that (30)–(32)
# guarantee. Below the paper's sufficient dwell time the error still decays: (32) is
# sufficient, not necessary.

curve = decay_rate_curve(K, L, n_random=3, seed=0)
fig = decay_rate_figure(curve)

# %%
# How long does the paper's axis dwell?
# -------------------------------------
# The velocity of the LuGre case (figure 4) changes sign at each reference jump and,
# while the axis hunts, much more often. Its dwell times set against (32):

result = fl.simulate(fl.paper_scenario("lugre-62.8", "adaptive"), dt=1e-5, output_rate=10_000.0)
stats = fl.dwell_time_statistics(result.t, result["w"], required_dwell_time=s.dwell_time_bound)
print(
    f"{stats.count} sign changes of w in 20 s; shortest interval {stats.minimum:.3g} s, "
    f"median {stats.median:.3g} s; (32) satisfied: {stats.satisfies_dwell_condition}"
)
