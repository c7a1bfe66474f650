"""
Your own axis: Stribeck friction, designed observer, three compensators
=======================================================================

A scenario for an axis that is not the paper's, built from the Python objects (the
same tree a TOML scenario file holds, see ``scenarios/my-axis-stribeck-fixed.toml``):
a heavier inertia, static Stribeck + viscous friction (77), an ITAE PID at
ωn = 40 rad/s, and a sine reference. The adaptive observer's gains are designed for a
0.3 s settling time with 5 % overshoot by (64)–(65). **Step used: dt = 10 µs.**
"""

import frictionlab as fl
from frictionlab.plotting import plot_comparison

J = 2.0e-3  # kg·m²
friction = fl.StribeckViscous(Fc=0.5, Fs=0.6, ws=0.02, Fv=0.01)
design = fl.design_from_specs(settling_time=0.3, overshoot_percent=5.0)
print(
    f"observer: K = {design.K:.4g} 1/s, L = {design.L:.4g} 1/s² "
    f"(zeta = {design.zeta:.3f}, wn = {design.wn:.4g} rad/s)"
)

compensators = {
    "none": fl.NoCompensation(),
    # A model identified 10 % low in Coulomb level and without its Stribeck hump.
    "fixed": fl.FixedCompensation(friction=fl.Coulomb(Fc=0.45, Fv=0.01)),
    "adaptive": fl.AdaptiveObserver(K=design.K, L=design.L),
}
scenarios = [
    fl.Scenario(
        name=f"my-axis-{name}",
        plant=fl.Plant(J=J),
        friction=friction,
        controller=fl.ITAEPID(wn=40.0),
        compensator=compensator,
        reference=fl.Sine(amplitude=0.1, frequency=0.5),
        settings=fl.SimulationSettings(t_end=4.0, dt=1e-5),
    )
    for name, compensator in compensators.items()
]
results = [fl.simulate(s) for s in scenarios]

fig = plot_comparison(results, list(compensators), title="My axis: dt = 1e-05 s")

# %%
# The metrics, on the full RK4 grid. Which compensator wins depends on the axis: here
# the fixed model, though 10 % low, has the smaller ITAE, and the observer, which
# needs no identified model, still removes most of the uncompensated error.

for name, result in zip(compensators, results, strict=True):
    m = result.metrics
    print(f"{name:9s} ITAE {m.itae:.3e} rad·s²   max|e| {1e3 * m.max_abs_error:.3f} mrad")
