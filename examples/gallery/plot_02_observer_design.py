"""
Observer design by (62)–(66), and figure 3
==========================================

The error matrices ``A_1``, ``A_2`` of (14) share the characteristic polynomial
``s² + K s + L``. Matching it with ``s² + 2ζωn s + ωn²`` gives ``L = ωn²`` (62),
``K = 2ζωn`` (63); (64)–(66) promise a 2 % settling time and an overshoot for the
estimate ``â_c``. :func:`frictionlab.design_from_specs` turns a settling time and an
overshoot into gains, :func:`frictionlab.design_from_damping` does the same from ζ and
ωn, and :func:`frictionlab.design_from_gains` says what given gains promise.

This example designs the eight observers of the paper's figure 3 and runs each on the
Coulomb plant (PID ωn = 62.8 rad/s) for 2 s. **Step used: dt = 5 µs.**
"""

import frictionlab as fl
from frictionlab.plotting import plot_designs
from frictionlab.report import FIG3_DESIGNS

DT = 5e-6

# %%
# Gains from specifications
# -------------------------
# The paper's gains follow from Ts = 1/6 s and no overshoot (ζ = 1, rule (66)):

design = fl.design_from_specs(settling_time=1 / 6, overshoot_percent=0.0)
print(
    f"K = {design.K:.6g} 1/s, L = {design.L:.6g} 1/s², zeta = {design.zeta:g}, "
    f"wn = {design.wn:.6g} rad/s, rule {design.settling_time_rule}"
)
print(fl.design_from_gains(72.0, 1296.0))

# %%
# Figure 3: â_c(t) for eight designs
# ----------------------------------
# The promised settling time and overshoot hold only while the velocity keeps its
# sign long enough (Remark 2.7); on the plant, the first reversal of ``w`` comes
# during the transient, so the measured figures differ from the linear promise.

base = fl.paper_scenario("coulomb-62.8", "adaptive")
designs = []
for zeta, wn in FIG3_DESIGNS:
    d = fl.design_from_damping(zeta, wn)
    scenario = base.model_copy(update={"compensator": fl.AdaptiveObserver(K=d.K, L=d.L)})
    designs.append((d, fl.simulate(scenario, dt=DT, t_end=2.0, output_rate=10_000.0)))

fig = plot_designs(designs)

# %%
# Promised against simulated
# --------------------------
# Settling time (s) and overshoot (%) of ``â_c`` towards ``Fc/J``, from the design
# rules and from the simulation (on the full RK4 grid).

print(
    f"{'zeta':>5} {'wn':>5} {'Ts promised':>12} {'Ts simulated':>13} {'PO promised':>12} "
    f"{'PO simulated':>13}"
)
for d, result in designs:
    m = result.metrics
    ts = "n/a" if m.a_c_hat_settling_time is None else f"{m.a_c_hat_settling_time:.3f}"
    print(
        f"{d.zeta:5.2g} {d.wn:5.3g} {d.settling_time:12.3f} {ts:>13} "
        f"{d.overshoot_percent:12.1f} {m.a_c_hat_overshoot_percent:13.1f}"
    )
