"""A scenario: everything one closed-loop run needs, validated, in SI units.

A scenario is built in Python from the parameter objects or read from a TOML file whose
tables mirror the fields below (see ``scenarios/*.toml``)::

    name = "my-axis"
    [plant]
    J = 3.8623e-4
    [friction]
    model = "lugre"            # coulomb | stribeck | lugre
    Fc = 0.285
    ...
    [controller]
    kind = "itae"              # itae (wn) | pid (Kp, Ki, Kd)
    wn = 62.8
    [compensator]
    kind = "adaptive"          # none | fixed | adaptive | friedland-park
    K = 72.0
    L = 1296.0
    [reference]
    kind = "square"            # square | step | sine | sampled
    amplitude = 0.02
    frequency = 0.1
    [settings]
    t_end = 20.0
    dt = 1e-6
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from pydantic import Field, ValidationError, model_validator

from frictionlab._params import ParameterError, Params, format_validation_error
from frictionlab.control.pid import AnyController
from frictionlab.friction.models import AnyFriction
from frictionlab.observers.compensators import AnyCompensator, NoCompensation
from frictionlab.plant import Plant
from frictionlab.sim.reference import AnyReference, SquareWave

__all__ = ["PAPER_REFERENCE", "Scenario", "SimulationSettings", "load_scenario"]

MAX_STEPS = 1e10
"""Most RK4 steps of one run (about 15 minutes at 75 ns per step)."""
MAX_SAMPLES = 2e7
"""Most trace samples of one run (12 columns of float64: about 2 GB)."""

PAPER_REFERENCE = SquareWave(amplitude=0.02, frequency=0.1)
"""The paper's reference: zero-mean square wave, 0.02 rad, 0.1 Hz (section 4)."""


class SimulationSettings(Params):
    """Integration settings.

    Parameters
    ----------
    t_end : float
        Simulated time, s, ``t_end > 0``. The paper's figures span 20 s.
    dt : float
        RK4 step, s, ``0 < dt <= t_end``, with ``t_end / dt`` a whole number of steps
        (at most 1e10). Paper: 1e-6 (0.001 ms).
    output_rate : float
        Rate of the recorded trace, Hz, ``> 0``, at most 2e7 samples a run; the trace
        keeps every ``round(1 / (output_rate dt))``-th step (at least every step) and
        always the final state at ``t_end``.

    References
    ----------
    Paper section 4: RK4 at a 1 µs step.
    """

    t_end: float = Field(default=20.0, gt=0, description="simulated time, s (> 0)")
    dt: float = Field(default=1e-6, gt=0, description="RK4 step, s (0 < dt <= t_end)")
    output_rate: float = Field(default=1000.0, gt=0, description="trace rate, Hz (> 0)")

    @model_validator(mode="after")
    def _step_fits(self) -> SimulationSettings:
        if self.dt > self.t_end:
            raise ValueError(f"dt ({self.dt} s) must be <= t_end ({self.t_end} s)")
        steps = self.t_end / self.dt
        if steps > MAX_STEPS:
            raise ValueError(f"t_end / dt = {steps:.3g} steps; at most {MAX_STEPS:.0e}")
        n = round(steps)
        if abs(steps - n) > 1e-6 * n:
            raise ValueError(
                f"t_end ({self.t_end} s) must be a whole number of steps dt ({self.dt} s); "
                f"the nearest are {max(1, math.floor(steps)) * self.dt:.10g} s and "
                f"{math.ceil(steps) * self.dt:.10g} s"
            )
        samples = self.t_end * self.output_rate
        if samples > MAX_SAMPLES:
            raise ValueError(
                f"output_rate x t_end = {samples:.3g} trace samples; at most {MAX_SAMPLES:.0e} "
                f"(output_rate <= {MAX_SAMPLES / self.t_end:.3g} Hz for this t_end)"
            )
        return self

    @property
    def n_steps(self) -> int:
        """Number of RK4 steps, ``t_end / dt`` (a whole number, checked)."""
        return max(1, round(self.t_end / self.dt))

    @property
    def decimation(self) -> int:
        """Steps between two recorded samples, ``round(1 / (output_rate dt))``, in [1, n_steps]."""
        per_sample = self.output_rate * self.dt
        if per_sample * self.n_steps <= 1.0:
            return self.n_steps  # fewer than one sample in the run: keep start and end
        return max(1, round(1.0 / per_sample))

    @property
    def trace_rate(self) -> float:
        """The rate the trace is recorded at, Hz: ``1 / (decimation dt)``.

        It differs from ``output_rate`` where ``1 / (output_rate dt)`` is not a whole
        number of steps, and is at most ``1 / dt`` (every step).
        """
        return 1.0 / (self.decimation * self.dt)


class Scenario(Params):
    """One closed loop: plant, friction, PID, compensator, reference and settings.

    Parameters
    ----------
    name : str
        Label used in file names and figures.
    description : str
        Free text.
    plant : Plant
    friction : Coulomb, StribeckViscous or LuGre
    controller : PID or ITAEPID
    compensator : NoCompensation, FixedCompensation, AdaptiveObserver or FriedlandPark
    reference : SquareWave, Step, Sine or Sampled
    settings : SimulationSettings

    References
    ----------
    ``docs/architecture.md`` (parameters layer); paper section 4, Table 2.
    """

    name: str = "custom"
    description: str = ""
    plant: Plant
    friction: AnyFriction
    controller: AnyController
    compensator: AnyCompensator = NoCompensation()
    reference: AnyReference = PAPER_REFERENCE
    settings: SimulationSettings = SimulationSettings()

    @model_validator(mode="after")
    def _controller_gains_finite(self) -> Scenario:
        try:
            self.controller.resolve(self.plant.J)
        except (ParameterError, ValueError) as exc:
            raise ValueError(
                f"controller: the gains derived for J = {self.plant.J} kg·m² are invalid: {exc}"
            ) from None
        return self

    @property
    def coulomb_target(self) -> float:
        """The plant's Coulomb coefficient ``Fc / J``, rad/s² (what ``a_c_hat`` aims at)."""
        return self.friction.coulomb_level / self.plant.J

    def with_settings(self, **changes: float | None) -> Scenario:
        """A copy with some settings changed (``None`` values are ignored), validated."""
        values = self.settings.model_dump()
        values.update({k: v for k, v in changes.items() if v is not None})
        return self.model_copy(update={"settings": SimulationSettings(**values)})

    @classmethod
    def from_toml(cls, path: str | Path) -> Scenario:
        """Read and validate a TOML scenario file (see the module docstring)."""
        return load_scenario(path)

    @classmethod
    def from_dict(cls, data: dict, *, source: str = "scenario") -> Scenario:
        """Validate a nested dict (as parsed from TOML); errors name the offending key."""
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ParameterError(f"{source}: {format_validation_error(exc, '', cls)}") from None


def load_scenario(path: str | Path) -> Scenario:
    """Read a TOML scenario file.

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    ParameterError
        Invalid TOML, an unknown key, a wrong type or a value out of range; the message
        names the file and the key.

    References
    ----------
    ``scenarios/`` (a commented example file); ``docs/architecture.md``.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{path}: invalid TOML: {exc}") from None
    data.setdefault("name", path.stem)
    return Scenario.from_dict(data, source=str(path))
