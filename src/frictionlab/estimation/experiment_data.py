"""The data a simulated axis gives on an experiment: the pipeline checked before hardware.

:func:`simulate_experiment` runs an :class:`~frictionlab.estimation.experiments.
ExperimentDesign` through the compiled closed loop (:func:`frictionlab.sim.engine.
simulate`): the axis (plant, catalogue friction model, ITAE position loop) tracks the
design as a ``sampled`` reference, and the trace at the design's sample rate becomes a
measured log: the position through an encoder (seeded Gaussian noise, then counts of
``resolution``), the drive's velocity (the true velocity plus seeded noise: a drive's
filtered velocity estimate, not a difference of counts), the torque it commanded (plus
seeded noise). :mod:`frictionlab.io.experiments` writes it in the format
``frictionlab estimate`` and ``estimate-map`` read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError

if TYPE_CHECKING:
    from frictionlab.estimation.experiments import ExperimentDesign
    from frictionlab.friction.models import FrictionModel
    from frictionlab.sim.scenario import Scenario

__all__ = [
    "MAX_DT",
    "MeasurementNoise",
    "SimulatedExperiment",
    "axis_scenario",
    "experiment_step",
    "simulate_experiment",
]

MAX_DT = 1e-5
"""Largest RK4 step of an experiment's simulation, s (the paper's LuGre cases need 1e-5
at 62.8 rad/s)."""

_NICE = (1, 2, 5)


@dataclass(frozen=True)
class MeasurementNoise:
    """What the sensors add to the simulated axis, seeded.

    Attributes
    ----------
    position : float
        Standard deviation of Gaussian position noise, rad or m, >= 0.
    velocity : float
        Of the velocity signal, rad/s or m/s, >= 0.
    input : float
        Of the logged torque or force, N·m or N, >= 0.
    resolution : float
        Encoder count, rad or m, >= 0: the logged position is ``resolution ·
        floor(position / resolution)`` (counts passed); 0 for none.
    seed : int
        Seed of :func:`numpy.random.default_rng`, >= 0.
    """

    position: float = 0.0
    velocity: float = 0.0
    input: float = 0.0
    resolution: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("position", "velocity", "input", "resolution"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                label = "resolution" if name == "resolution" else f"{name}_noise"
                raise ParameterError(f"{label} must be a finite number >= 0; got {value!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError(f"seed must be a whole number >= 0; got {self.seed!r}")


@dataclass(frozen=True, eq=False)
class SimulatedExperiment:
    """A design run on a simulated axis: the measured log it gives, and the truth.

    Attributes
    ----------
    design : ExperimentDesign
    scenario : Scenario
        The simulated closed loop (its reference the design, its settings the run's).
    noise : MeasurementNoise
    t : ndarray, shape (n,)
        Sample times, s (the design's).
    reference, position, velocity, input : ndarray, shape (n,)
        The logged signals: the reference (position, or torque for a torque drive),
        measured position (noise, counts), velocity (noise), the torque or force the
        drive applied (noise).
    true_position, true_velocity, friction : ndarray, shape (n,)
        The simulated axis's own position, velocity and friction force.
    """

    design: ExperimentDesign
    scenario: Scenario
    noise: MeasurementNoise
    t: NDArray[np.float64]
    reference: NDArray[np.float64]
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    input: NDArray[np.float64]
    true_position: NDArray[np.float64]
    true_velocity: NDArray[np.float64]
    friction: NDArray[np.float64]

    def columns(self) -> dict[str, NDArray[np.float64]]:
        """The log's columns by name: ``t, reference, position, velocity, input``."""
        return {
            "t": self.t,
            "reference": self.reference,
            "position": self.position,
            "velocity": self.velocity,
            "input": self.input,
        }

    def summary(self) -> dict[str, Any]:
        """The simulated axis and what its log holds, in plain numbers (``experiment.json``)."""
        friction = self.scenario.friction
        settings = self.scenario.settings
        return {
            "plant": {"J": self.scenario.plant.J},
            "friction": friction.model_dump(),
            "controller": self.scenario.controller.model_dump(),
            "dt": settings.dt,
            "noise": asdict(self.noise),
            "peak_input": float(np.max(np.abs(self.input))),
            "peak_friction": float(np.max(np.abs(self.friction))),
            "peak_velocity": float(np.max(np.abs(self.true_velocity))),
            "coulomb_level": float(friction.coulomb_level),
        }


def axis_scenario(
    J: float,
    friction: FrictionModel | Mapping[str, Any],
    *,
    wn: float = 62.8,
    values: Mapping[str, Any] | None = None,
) -> Scenario:
    """The simulated axis: plant ``J``, a friction model, the ITAE position loop at ``wn``.

    Parameters
    ----------
    J : float
        kg·m² (or kg), > 0.
    friction : FrictionModel or mapping
        A registered catalogue model, or its scenario-file table (``{"model":
        "stribeck", "Fc": 0.285, ...}``).
    wn : float
        The loop's natural frequency, rad/s (the PID gains of (72)).
    values : mapping, optional
        Further parameters by their scenario-file paths (``{"friction.Fs": 0.335,
        "plant.J": 4e-4}``), as :meth:`Scenario.with_values` takes them.

    Returns
    -------
    Scenario
        Named ``experiment-axis``; no compensation. Its reference and settings are
        replaced by :func:`simulate_experiment`.

    Raises
    ------
    ParameterError
        A value out of range or a parameter the model lacks, named by its path
        (``with_values: friction.Fs: Field required``).
    """
    from frictionlab.control.pid import ITAEPID
    from frictionlab.friction.models import Coulomb
    from frictionlab.plant import Plant
    from frictionlab.sim.scenario import Scenario, SimulationSettings

    base = Scenario(
        name="experiment-axis",
        plant=Plant(J=J),
        friction=friction if not isinstance(friction, Mapping) else Coulomb(Fc=0.0),
        controller=ITAEPID(wn=wn),
        settings=SimulationSettings(t_end=1.0, dt=1e-5),
    )
    changes: dict[str, Any] = {}
    if isinstance(friction, Mapping):
        changes["friction"] = dict(friction)
    changes.update(values or {})
    return base.with_values(changes) if changes else base


def _stiffness(friction: FrictionModel) -> float:
    """The contact stiffness of a dynamic model, N·m/rad (0 for a static one)."""
    sigma0 = getattr(friction, "sigma0", None)
    if sigma0 is not None:
        return float(sigma0)
    elements = getattr(friction, "k", None)  # Maxwell-slip elements in parallel
    if isinstance(elements, tuple):
        return float(sum(elements))
    return 0.0


def _peak_speed(design: ExperimentDesign, axis: Scenario) -> float:
    """The design's peak speed, rad/s or m/s: its reference's, or for a torque drive the
    speed the axis's own steady-state friction balances the peak torque at (at most what
    the torque above the Coulomb level could accelerate the axis to in the design)."""
    if design.velocity is not None:
        return float(np.max(np.abs(design.velocity)))
    peak = float(np.max(np.abs(design.torque)))
    level = float(axis.friction.coulomb_level)
    bound = max(peak - level, 0.0) * design.duration / axis.plant.J
    speeds = np.geomspace(1e-9, max(bound, 1e-9), 400)
    force = np.abs(np.asarray(axis.friction.force(speeds), dtype=float))
    above = np.flatnonzero(force >= peak)
    return float(speeds[above[0]]) if above.size else bound


def experiment_step(design: ExperimentDesign, axis: Scenario) -> float:
    """The default RK4 step for simulating ``design`` on ``axis``, s.

    At most :data:`MAX_DT`; for a model with a contact stiffness ``sigma0`` (LuGre,
    Dahl, elasto-plastic, the sum of the Maxwell-slip elements' ``k``) also at most
    ``2 Fc / (sigma0 v)`` at 1.5 times the design's peak speed ``v`` (a torque drive's:
    where the model's steady-state friction balances the peak torque) (the bristle mode
    ``sigma0 |w| / h(w)`` inside RK4's stability limit 2.785, with ``h >= Fc``) and
    ``2 sqrt(J / sigma0)`` (the contact's oscillation). A whole number of steps per
    sample: ``1 / (sample_rate k)`` with ``k`` the next of 1, 2, 5, 10, 20, ….
    """
    limit = MAX_DT
    sigma0 = _stiffness(axis.friction)
    if sigma0 > 0:
        v_peak = 1.5 * _peak_speed(design, axis)
        level = max(float(axis.friction.coulomb_level), 1e-300)
        if v_peak > 0:
            limit = min(limit, 2.0 * level / (sigma0 * v_peak))
        limit = min(limit, 2.0 * math.sqrt(axis.plant.J / sigma0))
    sample_time = 1.0 / design.sample_rate
    needed = sample_time / limit
    decade = 10 ** math.floor(math.log10(max(needed, 1.0)))
    k = next((m * decade for m in (*_NICE, 10) if m * decade >= needed - 1e-9), 10 * decade)
    return sample_time / max(1, round(k))


def simulate_experiment(
    design: ExperimentDesign,
    axis: Scenario,
    *,
    noise: MeasurementNoise | None = None,
    dt: float | None = None,
) -> SimulatedExperiment:
    """Run ``design`` on the simulated ``axis`` and log it as a drive would.

    Parameters
    ----------
    design : ExperimentDesign
    axis : Scenario
        Plant, friction model and controller of the simulated axis (e.g.
        :func:`axis_scenario`); its reference and settings are replaced, its
        compensator is kept (none, for an identification run). A torque drive replaces
        the controller by :class:`~frictionlab.control.OpenLoop` and the compensator by
        none: the design's torque is what the plant gets.
    noise : MeasurementNoise, optional
        Default: none.
    dt : float, optional
        RK4 step, s; default :func:`experiment_step`. It must divide the sample time.

    Returns
    -------
    SimulatedExperiment

    Raises
    ------
    ParameterError
        A ``dt`` that does not divide the sample time, or a value the scenario refuses.
    SimulationError
        The simulation failed (its message names the step to use).
    """
    from frictionlab.sim.engine import simulate

    noise = MeasurementNoise() if noise is None else noise
    sample_time = 1.0 / design.sample_rate
    if dt is None:
        dt = experiment_step(design, axis)
    elif not (math.isfinite(dt) and 0 < dt <= sample_time):
        raise ParameterError(f"dt must be in (0, {sample_time:g}] s (the sample time); got {dt!r}")
    per_sample = sample_time / dt
    if abs(per_sample - round(per_sample)) > 1e-6 * per_sample:
        raise ParameterError(
            f"dt = {dt:g} s must divide the sample time {sample_time:g} s a whole number of "
            f"times; e.g. {sample_time / math.ceil(per_sample):.6g} s"
        )
    samples = design.t.size
    values = design.position if design.drive == "position" else design.torque
    changes: dict[str, Any] = {}
    if design.drive == "torque":  # open loop: the reference's value is the torque
        changes["controller"] = {"kind": "open-loop"}
        changes["compensator"] = {"kind": "none"}
    scenario = axis.with_values(
        {
            **changes,
            "name": f"experiment-{design.kind}",
            "reference": {"kind": "sampled", "t": design.t.tolist(), "r": values.tolist()},
            "settings": {
                "t_end": float((samples - 1) * sample_time), "dt": float(dt),
                "output_rate": float(design.sample_rate), "integrator": "rk4",
            },
        }
    )  # fmt: skip
    result = simulate(scenario)
    if result.t.size != samples:  # the trace is at the sample rate by construction
        raise ParameterError(
            f"the trace has {result.t.size} samples, the design {samples}; dt = {dt:g} s "
            f"does not fit the sample time"
        )
    rng = np.random.default_rng(noise.seed)
    theta = np.asarray(result["theta"], dtype=float)
    w = np.asarray(result["w"], dtype=float)
    u = np.asarray(result["u"], dtype=float)
    position = theta + noise.position * rng.standard_normal(samples)
    if noise.resolution > 0:
        position = noise.resolution * np.floor(position / noise.resolution)
    velocity = w + noise.velocity * rng.standard_normal(samples)
    torque = u + noise.input * rng.standard_normal(samples)
    return SimulatedExperiment(
        design=design,
        scenario=scenario,
        noise=noise,
        t=design.t.copy(),
        reference=values.copy(),
        position=position,
        velocity=velocity,
        input=torque,
        true_position=theta,
        true_velocity=w,
        friction=np.asarray(result["friction"], dtype=float),
    )
