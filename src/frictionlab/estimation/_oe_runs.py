"""The simulations of an output-error fit: windows of the log, one batch per evaluation.

:class:`OutputErrorRuns` turns points of a :class:`~frictionlab.estimation.oe_parameters.
ParameterSpace` into scenarios (one per window: the plant at the measured state of the
window's start, the catalogue model, :class:`~frictionlab.control.OpenLoop`, the
window's input as a :class:`~frictionlab.sim.reference.Sampled` reference), runs them as
one :func:`~frictionlab.sim.batch.run_batch`, and gives the velocity residuals;
:func:`frictionlab.estimation.output_error.fit_output_error` drives it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from frictionlab._params import ParameterError
from frictionlab.control.cascade import Cascade
from frictionlab.control.open_loop import OpenLoop
from frictionlab.errors import BatchError, SimulationError
from frictionlab.estimation.derivatives import Derivatives, differentiate
from frictionlab.plant import Plant
from frictionlab.sim.batch import run_batch
from frictionlab.sim.reference import Sampled
from frictionlab.sim.scenario import Scenario, SimulationSettings

__all__ = ["JACOBIAN_STEP", "OutputErrorRuns", "Window", "split_windows"]

JACOBIAN_STEP = 2e-3
"""Forward-difference step in the internal coordinates (0.2 % of a positive parameter)."""


@dataclass(frozen=True)
class Window:
    """Samples ``first`` to ``last`` (inclusive) of the log, simulated as one run."""

    first: int  # sample index of the start
    last: int  # sample index of the end (inclusive)


def split_windows(begin: int, end: int, count: int, min_length: int) -> list[Window]:
    """``count`` equal windows over samples ``[begin, end)``, each ``min_length`` or more."""
    length = (end - begin) // count
    if length < min_length:
        raise ParameterError(
            f"--oe-windows: {count} window(s) over {end - begin} samples give {length} "
            f"samples each; at least {min_length} are needed (fewer windows, or a longer log)"
        )
    edges = [begin + i * length for i in range(count)] + [end]
    return [Window(edges[i], edges[i + 1] - 1) for i in range(count)]


class OutputErrorRuns:
    """The residuals of one model's fit, one batch of simulations per evaluation."""

    def __init__(self, log, d, space, J, dt, windows, jobs, name, loop=None):
        self.log, self.d, self.space, self.J, self.dt = log, d, space, J, dt
        self.windows, self.jobs, self.name = windows, jobs, name
        self.loop = loop  # None: open loop (velocity error); a ClosedLoop: force error
        self.simulations = 0
        self._cache: dict[bytes, np.ndarray] = {}
        self._inputs = self.inputs(windows)
        # The measured signal the simulated one is compared with, per sample.
        self.measured = d.velocity if loop is None else log.input

    def inputs(self, windows) -> dict:
        """Each window's reference: the log's input (open loop) or its reference."""
        log = self.log
        signal = log.input if self.loop is None else self.loop.reference
        return {
            (w.first, w.last): Sampled.from_arrays(
                log.t[w.first : w.last + 1] - log.t[w.first], signal[w.first : w.last + 1]
            )
            for w in windows
        }

    def scenario(self, x: np.ndarray, window: Window, inputs=None) -> Scenario:
        values = self.space.values(x)
        J = values.get("inertia", self.J)
        position = self.log.position
        theta0 = float(position[window.first]) if position is not None else 0.0
        reference = (inputs or self._inputs)[(window.first, window.last)]
        w0 = float(self.d.velocity[window.first])
        friction = self.space.friction(values)
        if "z0" in type(friction).model_fields and "sigma0" in values:
            z0 = self._deflection(values, J, w0, window)
            friction = self.space.friction({**values, "z0": z0})
        return Scenario(
            name=f"{self.name} {window.first}-{window.last}",
            plant=Plant(J=J, theta0=theta0, w0=w0),
            friction=friction,
            controller=self._controller(values.get("offset", 0.0)),
            reference=reference,
            settings=SimulationSettings(
                t_end=(window.last - window.first) * self.log.sample_time,
                dt=self.dt,
                output_rate=1.0 / self.log.sample_time,
            ),
        )

    def _controller(self, offset: float):
        if self.loop is None:
            return OpenLoop(offset=offset)
        gain = self.log.input_gain  # the loop's gains are in the recorded input's units
        loop = self.loop
        return Cascade(kp=loop.kp, kv=gain * loop.kv, ki=gain * loop.ki, offset=offset)

    def _deflection(self, values: dict, J: float, w0: float, window: Window) -> float:
        """A bristle model's state at a window's start, from the measured force balance.

        The friction the log shows there, ``u − offset − J q'' − Fv q'``, is taken as the
        bristles' ``σ0 z`` (quasi-static: ``σ1 z'`` neglected), within the sliding level
        ``Fs`` (or ``Fc``), so a window that starts in pre-sliding starts deflected as
        the axis is, not at rest.
        """
        k = window.first
        force = (self.log.input[k] - values.get("offset", 0.0) - J * self.d.acceleration[k]
                 - values.get("Fv", 0.0) * w0)  # fmt: skip
        level = values.get("Fs", values["Fc"])
        return float(np.clip(force, -level, level) / values["sigma0"])

    def simulate(self, points: Sequence[np.ndarray], windows=None, inputs=None) -> list:
        """Each point's simulated signal on each window: the velocity as the differentiator
        sees it (open loop), or the drive's force ``u + offset`` (closed loop)."""
        windows = windows or self.windows
        scenarios = [self.scenario(x, w, inputs) for x in points for w in windows]
        try:
            results = run_batch(scenarios, jobs=self.jobs, progress=False)
        except BatchError as exc:
            cause = exc.__cause__
            if isinstance(cause, SimulationError):
                raise SimulationError(
                    f"output error, {self.space.model}: a simulation failed at the "
                    f"parameters {self.space.values(points[0])} ({cause}); give a smaller "
                    f"--oe-dt than {self.dt:g} s"
                ) from None
            raise
        self.simulations += len(scenarios)
        out = []
        for i in range(len(points)):
            per = []
            offset = self.space.values(points[i]).get("offset", 0.0)
            for j, w in enumerate(windows):
                result = results[i * len(windows) + j]
                n = w.last - w.first + 1
                if self.loop is not None:
                    per.append(np.asarray(result["u"][:n]) + offset)
                    continue
                signal = result["theta"] if self.log.position is not None else result["w"]
                per.append(like(np.asarray(signal[:n]), self.log.sample_time, self.d))
            out.append(per)
        return out

    def residual_of(self, velocities: list, windows=None) -> np.ndarray:
        windows = windows or self.windows
        b = self.d.border
        parts = [
            (v[b:-b] - self.measured[w.first + b : w.last + 1 - b])
            for v, w in zip(velocities, windows, strict=True)
        ]
        return np.concatenate(parts)

    def residuals(self, x: np.ndarray) -> np.ndarray:
        key = x.tobytes()
        if key not in self._cache:
            self._cache = {key: self.residual_of(self.simulate([x])[0])}
        return self._cache[key]

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        base = self.residuals(x)
        lower, upper = self.space.bounds
        steps = []
        points = []
        for j in range(len(x)):
            h = JACOBIAN_STEP if x[j] + JACOBIAN_STEP <= upper[j] else -JACOBIAN_STEP
            p = x.copy()
            p[j] += h
            steps.append(h)
            points.append(p)
        simulated = self.simulate(points)
        columns = [(self.residual_of(v) - base) / h for v, h in zip(simulated, steps, strict=True)]
        return np.column_stack(columns)


def like(signal: np.ndarray, sample_time: float, d: Derivatives) -> np.ndarray:
    """``signal`` through the differentiator ``d`` was made with (its settings)."""
    s = d.settings
    return differentiate(
        signal, sample_time, of=s["differentiated"], method=s["method"],
        cutoff=s.get("design_cutoff_hz") if s["method"] == "butterworth" else None,
        window=s.get("window"), polyorder=s.get("polyorder", 3),
    ).velocity  # fmt: skip


def rms(x: np.ndarray) -> float:
    """Root mean square; NaN for no samples."""
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else math.nan
