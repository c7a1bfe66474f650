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
    kind = "itae"              # itae (wn) | pid (Kp, Ki, Kd) | open-loop (offset) | cascade
    wn = 62.8
    # sample_time = 1e-3       # a sampled controller (docs/sampled-control.md)
    [compensator]
    kind = "adaptive"          # none | fixed | adaptive | friedland-park
    K = 72.0
    L = 1296.0
    [reference]
    kind = "square"            # square | step | sine | sampled
    amplitude = 0.02
    frequency = 0.1
    # kind = "sampled" takes t = [...], r = [...], or a file beside this one:
    # file = "ref.csv", column = "r" (time_column = "t" by default); .csv or .mat
    [settings]
    t_end = 20.0
    dt = 1e-6
    # integrator = "dopri5"    # rk4 (default, fixed step dt) | dopri5 (adaptive)
    # rtol = 1e-8              # dopri5's tolerances
    # atol = 1e-11
    # [sensor]: encoder, velocity, noise, delay of a sampled loop (docs/sensor-effects.md)

:func:`frictionlab.io.load_scenario` reads such a file (and a sampled reference's file);
:meth:`Scenario.from_dict` validates the parsed tables.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import Field, ValidationError, model_validator
from pydantic.fields import FieldInfo

from frictionlab._params import ParameterError, Params, bounded_repr, format_validation_error
from frictionlab.control.pid import AnyController
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel
from frictionlab.observers.compensators import COMPENSATORS, NoCompensation
from frictionlab.plant import Plant
from frictionlab.sim.reference import AnyReference, SquareWave
from frictionlab.sim.sensors import Sensor, check_sensor

__all__ = [
    "ATOL_RANGE",
    "INTEGRATORS",
    "MIN_STEPS_PER_PERIOD",
    "PAPER_REFERENCE",
    "RTOL_RANGE",
    "Scenario",
    "SimulationSettings",
]

MAX_STEPS = 1e10
"""Most RK4 steps of one run (about 15 minutes at 75 ns per step)."""
MAX_SAMPLES = 2e7
"""Most trace samples of one run (12 columns of float64: about 2 GB)."""

INTEGRATORS = ("rk4", "dopri5")
"""The integrators of :attr:`SimulationSettings.integrator`."""
RTOL_RANGE = (1e-13, 1e-2)
"""dopri5's relative tolerance, inclusive: above 1e-2 the step control is meaningless,
below 1e-13 the local error is rounding (about 500 units of float64's epsilon)."""
ATOL_RANGE = (1e-18, 1.0)
"""dopri5's absolute tolerance, inclusive, in each state's unit (> 0: a state that is
exactly zero, such as an unused observer state, would otherwise divide by zero)."""

MIN_STEPS_PER_PERIOD = 10
"""Fewest RK4 steps per period of a periodic reference (square wave, sine).

Below it the step does not resolve the reference: a square wave of period ``dt`` is held
at one level for ever (its midpoint samples all fall on the same phase) and a sine of
period ``dt / k`` is sampled at its zeros, so the run would answer a different question
than the one asked. Such a scenario is refused.
"""
MAX_NAME_LENGTH = 120
"""Most characters of a scenario's ``name`` (it titles figures and names files)."""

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
        Rate of the recorded trace, Hz, ``> 0``, at most 2e7 samples a run. With RK4 the
        trace keeps every ``round(1 / (output_rate dt))``-th step (at least every step);
        with dopri5 it is the dense solution at ``k / output_rate``. Both always end with
        the final state at ``t_end``.
    integrator : {"rk4", "dopri5"}
        ``"rk4"`` (default): the paper's classical RK4 at the fixed step ``dt``.
        ``"dopri5"``: Dormand–Prince 5(4) with step control by ``rtol`` and ``atol``,
        dense output, and every switch of the loop (sign of ``w``, stick/slip, reference
        jumps) located as an event (``docs/architecture.md``); ``dt`` is then unused.
    rtol : float
        dopri5's relative tolerance of each step's local error, 1, in
        ``[1e-13, 1e-2]``. Default 1e-8: on the paper's LuGre adaptive run theta stays
        within 4e-7 rad of the converged solution over 20 s (``docs/performance.md``).
    atol : float
        dopri5's absolute tolerance, in each state's SI unit, in ``[1e-18, 1]``.

    References
    ----------
    Paper section 4: RK4 at a 1 µs step. Hairer, Nørsett & Wanner, *Solving ODEs I*,
    II.4–II.6 (dopri5).
    """

    t_end: float = Field(default=20.0, gt=0, description="simulated time, s (> 0)")
    dt: float = Field(default=1e-6, gt=0, description="RK4 step, s (0 < dt <= t_end)")
    output_rate: float = Field(default=1000.0, gt=0, description="trace rate, Hz (> 0)")
    integrator: Literal["rk4", "dopri5"] = Field(
        default="rk4", description="integrator: rk4 (fixed step dt) | dopri5 (adaptive)"
    )
    rtol: float = Field(
        default=1e-8,
        ge=RTOL_RANGE[0],
        le=RTOL_RANGE[1],
        description="dopri5 relative tolerance, 1 (1e-13 <= rtol <= 1e-2)",
    )
    atol: float = Field(
        default=1e-11,
        ge=ATOL_RANGE[0],
        le=ATOL_RANGE[1],
        description="dopri5 absolute tolerance, state units (1e-18 <= atol <= 1)",
    )

    @model_validator(mode="after")
    def _step_fits(self) -> SimulationSettings:
        # dt is RK4's step: dopri5 has no grid to fit.
        steps = self.t_end / self.dt
        if self.integrator == "rk4" and self.dt > self.t_end:
            raise ValueError(f"dt ({self.dt} s) must be <= t_end ({self.t_end} s)")
        if self.integrator == "rk4" and steps > MAX_STEPS:
            raise ValueError(f"t_end / dt = {steps:.3g} steps; at most {MAX_STEPS:.0e}")
        n = round(steps)
        if self.integrator == "rk4" and abs(steps - n) > 1e-6 * n:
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
        """The rate the trace is recorded at, Hz: ``1 / (decimation dt)`` with RK4.

        With RK4 it differs from ``output_rate`` where ``1 / (output_rate dt)`` is not a
        whole number of steps, and is at most ``1 / dt`` (every step); with dopri5 it is
        ``output_rate`` (the dense solution is sampled at any time).
        """
        if self.integrator == "dopri5":
            return self.output_rate
        return 1.0 / (self.decimation * self.dt)

    def trace_times(self) -> np.ndarray:
        """dopri5's trace times: ``k / output_rate`` up to ``t_end``, and ``t_end``.

        Returns
        -------
        ndarray, shape (n,)
            Increasing, from 0 to ``t_end`` (s).
        """
        n = math.floor(self.t_end * self.output_rate * (1.0 + 1e-12))
        times = np.arange(n + 1) / self.output_rate
        times = times[times < self.t_end * (1.0 - 1e-12)]
        return np.append(times, self.t_end)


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
    controller : PID, ITAEPID, OpenLoop or Cascade
    compensator : NoCompensation, FixedCompensation, AdaptiveObserver or FriedlandPark
    reference : SquareWave, Step, Sine or Sampled
    settings : SimulationSettings
    sensor : Sensor (what a sampled loop measures: ``docs/sensor-effects.md``)

    References
    ----------
    ``docs/architecture.md`` (parameters layer); paper section 4, Table 2.
    """

    name: str = Field(default="custom", max_length=MAX_NAME_LENGTH)
    description: str = ""
    plant: Plant
    friction: FrictionModel  # the registered models, by ``model`` (_registered_union)
    controller: AnyController
    compensator: Params = NoCompensation()  # the registered compensators, by ``kind``
    reference: AnyReference = PAPER_REFERENCE
    settings: SimulationSettings = SimulationSettings()
    sensor: Sensor = Sensor()

    @model_validator(mode="after")
    def _controller_gains_finite(self) -> Scenario:
        try:
            self.controller.resolve(self.plant.J)
        except (ParameterError, ValueError) as exc:
            raise ValueError(
                f"controller: the gains derived for J = {self.plant.J} kg·m² are invalid: {exc}"
            ) from None
        return self

    @model_validator(mode="after")
    def _reference_resolved(self) -> Scenario:
        frequency = getattr(self.reference, "frequency", None)
        if frequency is None or self.settings.integrator != "rk4":
            return self  # dopri5's step follows the reference, and lands on each jump
        dt = self.settings.dt
        steps = 1.0 / (frequency * dt)
        if steps < MIN_STEPS_PER_PERIOD:
            raise ValueError(
                f"reference.frequency: {frequency:g} Hz has a period of {steps:.3g} steps of "
                f"dt = {dt:g} s; the step resolves at most {1.0 / (MIN_STEPS_PER_PERIOD * dt):.6g}"
                f" Hz ({MIN_STEPS_PER_PERIOD} steps per period): lower the frequency or dt"
            )
        return self

    @model_validator(mode="after")
    def _sample_times_fit(self) -> Scenario:
        from frictionlab.sim._sampling import sample_times

        check_sensor(self, sample_times(self))  # ValueError naming the keys and the limits
        return self

    @property
    def sampling(self):
        """The loop's sample times (:class:`~frictionlab.sim._sampling.SampleTimes`), or
        ``None`` for a continuous loop (no ``controller.sample_time``)."""
        from frictionlab.sim._sampling import sample_times

        return sample_times(self)

    @property
    def coulomb_target(self) -> float:
        """The plant's Coulomb coefficient ``Fc / J``, rad/s² (what ``a_c_hat`` aims at)."""
        return self.friction.coulomb_level / self.plant.J

    def with_values(self, values: Mapping[str, Any]) -> Scenario:
        """A copy with parameters changed by their TOML paths, validated as a file is.

        The one safe way to vary any parameter (``model_copy(update=...)`` skips
        validation). The scenario is dumped to its TOML-shaped dict, each value set at
        its dotted path, and the whole rebuilt by :meth:`from_dict`, so every range and
        cross-check of a scenario file applies and an error names the path.

        Parameters
        ----------
        values : mapping of str to object
            ``{"plant.J": 2e-3, "compensator.K": 50.0, "settings.t_end": 5.0}``; a value
            may be a whole table (``{"friction": {"model": "coulomb", "Fc": 0.3}}``),
            which replaces the old one.

        Returns
        -------
        Scenario

        Raises
        ------
        ParameterError
            A path that is not a key of the scenario, or a value out of its range, named
            as a scenario file's errors are
            (``with_values: compensator.adaptive.K: Input should be greater than 0``).

        Examples
        --------
        >>> import frictionlab as fl
        >>> s = fl.get_scenario("paper-lugre-62.8-adaptive")
        >>> s.with_values({"plant.J": 2e-3, "compensator.K": 50.0}).compensator.K
        50.0
        """
        if not isinstance(values, Mapping):
            raise ParameterError(
                "with_values: values must be a mapping of dotted paths to values, such as "
                f"{{'plant.J': 2e-3}}; got a {type(values).__name__} ({bounded_repr(values)})"
            )
        data = self.model_dump()
        for path, value in values.items():
            _set_path(data, path, value)
        return Scenario.from_dict(data, source="with_values")

    def with_settings(self, **changes: float | str | None) -> Scenario:
        """A copy with some settings changed (``None`` values are ignored), validated.

        The settings and the whole scenario are validated again (a reference the new
        ``dt`` does not resolve is refused); errors name ``settings.<key>``.
        """
        changes = {k: v for k, v in changes.items() if v is not None}
        if not changes:
            return self
        data = self.model_dump()
        data["settings"].update(changes)
        return Scenario.from_dict(data, source=self.name)

    @classmethod
    def from_dict(cls, data: dict, *, source: str = "scenario") -> Scenario:
        """Validate a nested dict (as parsed from TOML); errors name the offending key.

        A ``sampled`` reference holds its samples (``t``, ``r``); one given as ``file``
        and ``column`` is read by :func:`frictionlab.io.load_scenario` (files are the
        ``io`` layer's), and refused here with a message that says so.
        """
        ref = data.get("reference") if isinstance(data, dict) else None
        if isinstance(ref, dict) and ref.get("kind") == "sampled" and "file" in ref:
            raise ParameterError(
                f"{source}: reference.file: a sampled reference's file is read with the "
                "scenario file (frictionlab.io.load_scenario) or by "
                "frictionlab.io.read_sampled(path, column); Scenario.from_dict takes the "
                "samples t and r"
            )
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ParameterError(f"{source}: {format_validation_error(exc, '', cls)}") from None


def _registered_union(registry, discriminator: str, default: Any = None) -> FieldInfo:
    """A field holding any class of ``registry``, chosen by its ``discriminator`` key."""
    classes = tuple(registry.get(name) for name in registry.names())
    annotation = Annotated[Union[classes], Field(discriminator=discriminator)]  # noqa: UP007
    if default is None:
        return FieldInfo.from_annotation(annotation)
    return FieldInfo.from_annotated_attribute(annotation, default)


def _refresh_block_fields() -> None:
    """Let :class:`Scenario` accept every registered friction model and compensator.

    Called now and after every registration, so a model in a new file (or a test's toy
    model) is a valid ``[friction] model =`` with no edit here; error messages keep their
    ``friction.<model>.<field>`` paths (a discriminated union).
    """
    Scenario.model_fields["friction"] = _registered_union(FRICTION_MODELS, "model")
    Scenario.model_fields["compensator"] = _registered_union(COMPENSATORS, "kind", NoCompensation())
    Scenario.model_rebuild(force=True)


_refresh_block_fields()
FRICTION_MODELS.watch(_refresh_block_fields)
COMPENSATORS.watch(_refresh_block_fields)


def _set_path(data: dict, path: str, value: Any) -> None:
    """``data[a][b][c] = value`` for ``path = "a.b.c"``; every part but the last must exist."""
    if not isinstance(path, str) or not path or any(not p for p in path.split(".")):
        raise ParameterError(f"with_values: {path!r} is not a dotted path such as 'plant.J'")
    *tables, key = path.split(".")
    node = data
    for depth, part in enumerate(tables):
        if not isinstance(node, dict) or part not in node:
            where = ".".join(tables[: depth + 1])
            keys = ", ".join(node) if isinstance(node, dict) else ""
            raise ParameterError(
                f"with_values: {where}: unknown parameter" + (f"; allowed: {keys}" if keys else "")
            )
        node = node[part]
    if not isinstance(node, dict):
        raise ParameterError(f"with_values: {'.'.join(tables)} is a value, not a table")
    # An unknown last key is kept: validation names it with the keys allowed there.
    node[key] = value
