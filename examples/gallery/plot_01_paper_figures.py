"""
The paper's figures 2, 4 and 5
==============================

Section 4 of the paper simulates one rotary axis (Table 2: ``J = 3.8623e-4 kg·m²``,
``Fc = 0.285 N·m``) tracking a 0.02 rad, 0.1 Hz square wave with an ITAE PID (72) and
its pre-filter (73), in three compensation modes: none, a fixed static model with
5 % misidentified parameters, and the adaptive observer (2), (12) with ``K = 72 1/s``,
``L = 1296 1/s²`` (ζ = 1, ωn = 36 rad/s by (62)–(63)).

* Figure 2: Coulomb plant, PID ωn = 62.8 rad/s;
* Figure 4: LuGre plant (74)–(76), ωn = 62.8 rad/s;
* Figure 5: LuGre plant, ωn = 220 rad/s.

**Step used here: dt = 5 µs** (``frictionlab.report.QUICK_DT``, what
``frictionlab reproduce --quick`` uses), five times the paper's 1 µs, so that the nine
20 s runs take a few seconds while the documentation builds. At this step the ITAE of
the LuGre case at 62.8 rad/s differs from its 1 µs value by 0.03 % (``docs/app.md``
gives the measurement); ``frictionlab reproduce`` runs the paper's step.
"""

import frictionlab as fl
from frictionlab.plotting import plot_case
from frictionlab.report import QUICK_DT

DT = QUICK_DT  # 5e-6 s
MODES = ("none", "fixed", "adaptive")

# %%
# Figure 2: the Coulomb plant
# ---------------------------
# Without compensation the error creeps through about ±2 mrad in every hold while
# the PID's integral works against the friction; the fixed model over-compensates (its
# Fc is 5 % too large) and chatters; the adaptive observer learns ``a_c = Fc/J`` within
# a fraction of a second and the error in the holds vanishes.

runs = {}
for case in ("coulomb-62.8", "lugre-62.8", "lugre-220"):
    runs[case] = [fl.simulate(fl.paper_scenario(case, mode), dt=DT) for mode in MODES]

fig = plot_case(runs["coulomb-62.8"], MODES, title=f"Figure 2: Coulomb plant, dt = {DT:g} s")

# %%
# Figure 4: the LuGre plant at ωn = 62.8 rad/s
# --------------------------------------------
# With the dynamic LuGre friction the observer's Coulomb model is no longer exact, yet
# its estimate still removes most of the tracking error of the low-bandwidth PID.

fig = plot_case(runs["lugre-62.8"], MODES, title=f"Figure 4: LuGre plant, dt = {DT:g} s")

# %%
# Figure 5: the LuGre plant at ωn = 220 rad/s
# -------------------------------------------
# A faster PID rejects much of the friction by itself: every mode's ITAE is smaller
# than at 62.8 rad/s (printed below), and the observer still gives the smallest.

fig = plot_case(runs["lugre-220"], MODES, title=f"Figure 5: LuGre plant, ωn = 220, dt = {DT:g} s")

# %%
# The integral of the time-weighted absolute error (68) of every run, rad·s², taken
# on the full RK4 grid:

for case, results in runs.items():
    itae = ", ".join(f"{m} {r.metrics.itae:.3e}" for m, r in zip(MODES, results, strict=True))
    print(f"{case:13s} ITAE: {itae}")
