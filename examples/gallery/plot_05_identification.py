"""
Identifying an axis: experiments, static map, output error, compensators
=========================================================================

The walk-through of ``docs/identification.md`` in Python, on a simulated axis with
known LuGre friction: design a constant-velocity experiment and run it on the
simulated axis (seeded noise, a 0.1 µrad encoder), fit the steady-state maps to its
plateaus (``estimate-map``), fit LuGre by output error to open-loop torque ramps
(``estimate --fit-model``), and compare compensators on a scenario of the identified
axis. **Steps used: dt = 10 µs for the simulated axis and the comparison; the
output-error fit chooses its own (about 11 µs).** Shorter runs than the page's (four
speeds a direction, one pair of torque ramps at 2 kHz): about 15 s of CPU, most of it
the output-error fit's 150 simulations. (At 1 kHz the 71 Hz bristle mode is too close
to the differentiator's 100 Hz cut-off and σ0 comes out 2.5 times too stiff.)
"""

import tempfile
from pathlib import Path

import frictionlab as fl
from frictionlab.estimation import (
    MeasurementNoise,
    axis_scenario,
    breakaway_experiment,
    constant_velocity_experiment,
    estimate_map,
    fit_output_error,
    simulate_experiment,
)
from frictionlab.io.experiments import DATA_COLUMNS, write_experiment_files
from frictionlab.io.logs import read_log
from frictionlab.observers import LuGreObserver
from frictionlab.plotting import plot_comparison
from frictionlab.plotting.experiments import plot_experiment
from frictionlab.plotting.static_map import plot_static_map

J = 0.05  # kg·m²
truth = fl.LuGre(Fc=0.5, Fs=0.7, ws=0.1, Fv=0.2, sigma0=1e4, sigma1=2.0)
axis = axis_scenario(J, truth, wn=62.8)
sensors = MeasurementNoise(position=1e-7, velocity=2e-3, input=2e-3, resolution=1e-7, seed=1)
folder = Path(tempfile.mkdtemp())

# %%
# 1. Constant-velocity plateaus, both ways, slowest first. Each settle time is
# 10/wn plus the time the loop's integral action takes to build the Coulomb torque
# from rest; the shaded windows are what the map will average.

design = constant_velocity_experiment(J, 0.5, velocity_range=(0.02, 5.0), levels=4, hold=0.3)
plateaus = simulate_experiment(design, axis, noise=sensors)
write_experiment_files(design, plateaus, folder / "cv")
fig = plot_experiment(design, plateaus)

# %%
# 2. The steady-state maps of the catalogue, fitted to the plateaus and selected by
# BIC. LuGre settles on the Stribeck map, so ``stribeck`` is selected.

static = estimate_map([folder / "cv" / "data.csv"], DATA_COLUMNS)
chosen = static.models[static.selected]
print(f"selected: {static.selected} ({static.selection.evidence})")
for name, estimate in chosen.parameters.items():
    print(f"  {name:4s} {estimate.value:.5g} {estimate.unit}  (truth {getattr(truth, name)})")
fig = plot_static_map(static)

# %%
# 3. Torque ramps to 2 Fc and back, open loop: pre-sliding, breakaway, sliding and
# stick in one log. Output error simulates the axis with the logged torque and fits
# LuGre's six parameters to the measured velocity; the last 25 % is held out.

ramps = breakaway_experiment(J, 0.5, drive="torque", torque_peak=2.0, ramp_time=0.5, repeats=1,
                             sample_rate=2000.0)  # fmt: skip
torque_log = simulate_experiment(ramps, axis, noise=MeasurementNoise(
    position=1e-7, input=1e-3, resolution=1e-7, seed=2))  # fmt: skip
write_experiment_files(ramps, torque_log, folder / "br")
log = read_log(folder / "br" / "data.csv", "time=t,position=position,input=input")
dynamic = fit_output_error(log, "lugre", inertia=J, jobs=1)
print(f"output error: fit {dynamic.fit_percent:.3f} %, held out "
      f"{dynamic.validation_percent:.3f} %, {dynamic.simulations} simulations")  # fmt: skip
for name in ("Fc", "Fs", "ws", "Fv", "sigma0", "sigma1"):
    print(f"  {name:6s} {dynamic.parameters[name].value:.5g}  (truth {getattr(truth, name)})")

# %%
# 4. A scenario of the identified axis (the output-error LuGre model as its friction)
# and four compensators on it: none, the identified static map, the identified LuGre
# model as an observer, the paper's adaptive observer. On this stiff loop the
# uncompensated axis already tracks well; the static map's ``Fs sgn(w)`` keeps the axis
# hunting at every hold, and the LuGre observer is the one that does not make it worse.

identified = fl.Scenario(
    name="identified-axis",
    plant=fl.Plant(J=J),
    friction=dynamic.friction,
    controller=fl.ITAEPID(wn=62.8),
    reference=fl.SquareWave(amplitude=0.02, frequency=0.5),
    settings=fl.SimulationSettings(t_end=2.0, dt=1e-5),
)
static_map = fl.StribeckViscous(**{k: e.value for k, e in chosen.parameters.items()})
compensators = {
    "none": fl.NoCompensation(),
    "fixed": fl.FixedCompensation(friction=static_map),
    "lugre-observer": LuGreObserver(friction=dynamic.friction, k=0.0),
    "adaptive": fl.AdaptiveObserver(K=72.0, L=1296.0),
}
results = [
    fl.simulate(identified.with_values({"compensator": c.model_dump()}))
    for c in compensators.values()
]
for name, result in zip(compensators, results, strict=True):
    print(f"{name:15s} ITAE {result.metrics.itae:.4g} rad·s², IAE {result.metrics.iae:.4g} rad·s")
fig = plot_comparison(results, list(compensators), title="identified axis: dt = 1e-05 s")
