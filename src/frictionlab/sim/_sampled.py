"""The sampled loop's inputs and errors: held values, the discrete observer, its limits.

A sampled scenario (``controller.sample_time``; :mod:`frictionlab.sim._sampling`
checks the sample times) compiles to a layout whose ``sampled`` entry names the
discrete observer's step (:mod:`frictionlab.observers._streaming_kernels`: the same
compiled function the streaming observers and the generated C use) and maps its state
array onto the compensator block's states; the parameter tuple ``P`` gains four
entries: the held values (``u``, ``F_hat``, the observer's largest speed), the
observer's step arguments, its state array and the sensors' numbers and memory
(:func:`sensor_memory`). The
template ``sim/loops/sampled.py`` runs it. ``docs/sampled-control.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from frictionlab.errors import ParameterError, SimulationError
from frictionlab.sim._sampling import SampleTimes, discrete_observer

__all__ = [
    "SAMPLED_CONSTANTS",
    "SampledParts",
    "attach_observer",
    "observe_outside",
    "observer_limit_error",
    "sampled_parts",
    "sensor_memory",
]

STATUS_SAMPLE_LIMIT = 2
"""``run_sampled``'s status where the discrete observer refuses a measured sample."""
STATUS_OBSERVE = 3
"""``run_sampled``'s status where it hands an observer instant to an outside observer."""
H_U, H_F_HAT, H_LIMIT, H_U_SUM = 0, 1, 2, 3
"""Indices of the held values ``P[8]``: the torque held over the interval, the
compensation in it, the largest speed the discrete observer takes, the sum of the
torques held since the observer's last instant."""
H_EXTERNAL, H_PENDING, H_W, H_THETA, H_U_BAR = 4, 5, 6, 7, 8
"""An observer outside the loop: 1 if there is one, 1 while it owes an instant its step,
and that instant's measured velocity and position and the torque it is fed."""
H_TS, H_PER_OBSERVER, H_NEXT, H_STATUS = 9, 10, 11, 12
"""For dopri5: the controller's sample time (s), controller instants per observer
instant, the index of the next instant to take, and the status of a run the sample
stopped (``STATUS_SAMPLE_LIMIT``)."""
N_HOLD = 13
SAMPLED_CONSTANTS = tuple(
    (name, value)
    for name, value in sorted(globals().items())
    if name.startswith(("STATUS_", "H_")) and isinstance(value, int)
)
"""Constants a sampled layout's module has besides ``kernel.LOOP_CONSTANTS``: the
statuses and the indices of the held values, by name in ``sim/loops/sampled.py``."""

# The compensator block's states from the streaming observer's state array z
# (_streaming_kernels: [w_prev, u_prev, started, w_hat, theta_0..4] or
# [w_prev, u_prev, started, a_c_hat]) and its step arguments D.
_STEPS = {
    "adaptive": ("multi_parameter_step", ("z[3]", "z[4]")),
    "multi-parameter": ("multi_parameter_step", tuple(f"z[{3 + i}]" for i in range(6))),
    # Friedland-Park's block state is z = a_c_hat + k|w|^mu at the sample's w (z[0]).
    "friedland-park": ("friedland_park_step", ("z[3] + D[0] * abs(z[0]) ** D[1]",)),
}


@dataclass(frozen=True)
class SampledParts:
    """What a sampled loop adds to the layout and to ``P``.

    Attributes
    ----------
    times : SampleTimes
        The controller's and the compensator's sample times.
    layout : tuple
        :attr:`LoopLayout.sampled`: ``(step, n_args, states)``.
    P : tuple
        ``(hold, D, z, sensor)``, appended to the loop's ``P``.
    observer : object or None
        The discrete observer (a streaming observer, for its limit's message), or None
        for a compensator without states.
    """

    times: SampleTimes
    layout: tuple
    P: tuple
    observer: Any


def sampled_parts(scenario: Any, times: SampleTimes) -> SampledParts:
    """The sampled layout entry and the extra ``P`` entries of ``scenario``."""
    observer = discrete_observer(scenario, times.compensator)
    hold = np.zeros(N_HOLD)
    hold[H_TS] = times.controller
    hold[H_PER_OBSERVER] = times.per_observer
    sensor = sensor_memory(scenario, times)
    if observer is None:
        hold[H_LIMIT] = np.inf
        return SampledParts(times, ("", 0, ()), (hold, (0.0,), np.zeros(1), sensor), None)
    step, states = _STEPS[observer.observer]
    arguments = observer.kernel_arguments()
    z = np.array(arguments.pop("state"), dtype=np.float64)
    D = tuple(
        np.array(v, dtype=np.float64) if isinstance(v, tuple | list | np.ndarray) else float(v)
        for v in arguments.values()
    )
    hold[H_LIMIT] = observer.speed_limit
    _compile_apart_from_the_loop(step, z, D)
    return SampledParts(times, (step, len(D), states), (hold, D, z, sensor), observer)


def sensor_memory(scenario: Any, times: SampleTimes) -> np.ndarray:
    """The sensors' numbers and memory for the loop's ``measure`` hook (``P[11]``).

    :func:`frictionlab.sim._sensor_kernels.memory` of the scenario's ``[sensor]``, checked
    against the controller's sample time (``docs/sensor-effects.md``); a single 0.0
    for an ideal sensor (every effect off), which the hook reads as the identity. The
    sensors' step is compiled here first, with its own options
    (:func:`~frictionlab.sim._sensor_kernels.compile_apart`).
    """
    from frictionlab.sim import _sensor_kernels

    _sensor_kernels.compile_apart()  # the loop calls it, ideal sensor or not
    sensor = scenario.sensor
    if sensor.is_ideal:
        return np.zeros(1)
    params = sensor.resolve(
        times.controller, scenario.settings.t_end, scenario.plant.J,
        ts_name="controller.sample_time", t_end_name="settings.t_end",
    )  # fmt: skip
    return _sensor_kernels.memory(tuple(params), scenario.plant.theta0)


def _compile_apart_from_the_loop(step: str, z: np.ndarray, D: tuple) -> None:
    """Compile (or load) the discrete observer's step with its own options, here.

    A numba function first compiled as the callee of another is compiled with the
    caller's options, and cached so: the loop's ``fastmath`` contraction would then be in
    the streaming observer's step for every later caller, Python's too (its ``step`` and
    ``run`` would no longer agree to the bit, ``tests/observers/test_streaming_api.py``).
    One call from Python first compiles it with its own options (no ``fastmath``), and
    the loop links that version.
    """
    from frictionlab.observers import _streaming_kernels as kern

    getattr(kern, step)(z.copy(), *D, 0.0, 0.0)



def observer_limit_error(scenario: Any, parts: SampledParts, step: int, w: float,
                         dt: float) -> SimulationError:  # fmt: skip
    """The error of a run stopped where the discrete observer refused a measured sample."""
    observer = parts.observer
    try:
        observer._check_sample(w, 0.0, "")
        why = "the sample is not finite"
    except ParameterError as exc:  # its message is the reason
        why = str(exc)
    return SimulationError(
        f"scenario {scenario.name!r}: at the sample instant t = {step * dt:.9g} s the discrete "
        f"{observer.observer} observer (compensator.sample_time = {parts.times.compensator:g} s) "
        f"refuses the measured velocity: {why}"
    )


def attach_observer(scenario: Any, parts: SampledParts | None, observer: Any) -> None:
    """Let ``observer(z, w, u) -> F_hat`` take the discrete observer's instants.

    Raises
    ------
    ParameterError
        ``observer`` is not callable, or the scenario is not a sampled loop with a
        discrete observer (one it could stand in for).
    """
    if not callable(observer):
        raise ParameterError(
            "observer: must be a callable observer(z, w, u) -> F_hat "
            f"(got {type(observer).__name__})"
        )
    if scenario.settings.integrator != "rk4":
        raise ParameterError(
            "observer: an observer outside the loop runs with integrator = \"rk4\" "
            f"(got {scenario.settings.integrator!r})"
        )
    if parts is None or parts.observer is None:
        raise ParameterError(
            f"observer: scenario {scenario.name!r} has no discrete observer to stand in for; "
            "it needs controller.sample_time and a compensator with a discrete form "
            "(adaptive, friedland-park, multi-parameter)"
        )
    parts.P[0][H_EXTERNAL] = 1.0


def observe_outside(parts: SampledParts, observer: Any) -> None:
    """One observer instant outside the loop: ``F_hat`` into the held values."""
    hold, z = parts.P[0], parts.P[2]
    F_hat = float(observer(z, float(hold[H_W]), float(hold[H_U_BAR])))
    hold[H_F_HAT] = F_hat
