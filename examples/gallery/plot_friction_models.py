"""
The friction-model catalogue: force against velocity, pre-sliding hysteresis
============================================================================

Every friction model a scenario's ``[friction] model = ...`` can name, at the paper's
Table 2 levels (Fc = 0.285 N·m, Fs = 0.335 N·m, ws = 0.01 rad/s, sigma0 = 3.5e4 N·m/rad).
Each model is driven by a prescribed velocity outside the closed loop
(``frictionlab.friction.friction_response``, the model's own block function under
``scipy.integrate.solve_ivp``). Coarse: 401 samples per curve. ``docs/friction-models.md``
gives each model's equations and source.
"""

import frictionlab.friction as fr
from frictionlab.plotting import force_velocity_figure, presliding_figure

FC, FS, WS, FV, SIGMA0 = 0.285, 0.335, 0.01, 0.018, 3.5e4
models = {
    "Coulomb": fr.Coulomb(Fc=FC, Fv=FV),
    "Stribeck (77)": fr.StribeckViscous(Fc=FC, Fs=FS, ws=WS, Fv=FV),
    "Karnopp": fr.Karnopp(Fc=FC, Fs=FS, Fv=FV, dv=2e-3),
    "Simscape tanh": fr.SmoothStribeck(Fc=FC, Fbrk=FS, w_brk=WS, Fv=FV),
    "asymmetric": fr.AsymmetricCoulomb(Fc_pos=0.30, Fc_neg=0.25, Fv=FV, F0=0.02),
    "Dahl": fr.Dahl(Fc=FC, sigma0=SIGMA0, Fv=FV),
    "LuGre": fr.LuGre(Fc=FC, Fs=FS, ws=WS, Fv=FV, sigma0=SIGMA0, sigma1=0.1),
    "elasto-plastic": fr.ElastoPlastic(
        Fc=FC, Fs=FS, ws=WS, Fv=FV, sigma0=SIGMA0, sigma1=0.1, z_ba=4e-6
    ),
    "GMS, 3 elements": fr.GeneralizedMaxwellSlip(
        k=(2e4, 1e4, 4e3), alpha=(0.5, 0.3, 0.2), Fc=FC, Fs=FS, ws=WS, C=20.0, Fv=FV
    ),
}

# %%
# Force against velocity
# ----------------------
# The steady-state map of each model (blue) and, for the models with states, a slow
# sweep -0.05 -> 0.05 -> -0.05 rad/s in 2 s from the steady state (orange): the loop
# around the map near w = 0 is the frictional lag of the states. Karnopp's stick band
# is shaded: there the friction takes whatever torque is applied, up to Fs.

fig = force_velocity_figure(models, samples=401)

# %%
# Pre-sliding hysteresis
# ----------------------
# Small sinusoidal displacements of 0.5, 1, 2 and 4 times each model's pre-sliding
# range (Fc/sigma0, Fc/sum(k) for GMS), from rest: the first quarter is the virgin
# curve. Dahl and LuGre have no purely elastic range (even the smallest loop is open
# and hysteretic); elasto-plastic is a spring up to its breakaway deflection
# z_ba = 4 µrad; GMS gives the piecewise-linear loops of its stick/slip elements.

dynamic = {name: m for name, m in models.items() if m.block_states()}
fig2 = presliding_figure(dynamic, samples=401)
