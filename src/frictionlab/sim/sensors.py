"""What a sampled controller measures: encoder, velocity estimate, noise, delay, predictor.

A :class:`Sensor` (the ``[sensor]`` table of a scenario) says how the position and
velocity the controller and the observer read at each sample ``t_k = k Ts`` are made
from the plant's true ``theta(t_k)``, ``w(t_k)``. Each effect is optional; applied in
this order:

1. **encoder**: ``counts_per_rev`` (rotary, step ``q = 2 pi / counts`` rad) or
   ``counts_per_m`` (linear, ``q = 1 / counts`` m); the position is floor-quantised,
   ``theta_q = q floor(theta / q)`` (the count of edges passed, edges at the multiples of
   ``q``), so ``0 <= theta - theta_q < q``;
2. **velocity**: ``"plant"`` (the true ``w(t_k)``, what the continuous loop reads),
   ``"difference"`` (``(theta_q[k] - theta_q[k-1]) / Ts``: at a constant speed only the
   multiples ``n q / Ts`` are seen, the velocity resolution ``q / Ts``) or
   ``"tracking"`` (a type-2 tracking loop on ``theta_q``, PLL-like, see below);
3. **noise**: ``velocity_noise`` (rad/s), Gaussian, from a counter-based generator keyed by
   ``seed`` and the sample index: the same numbers in every run, process and numba cache;
4. **delay**: ``delay`` (s, a whole number ``d`` of samples): the controller reads the
   sample taken ``d`` samples before (the first sample until ``d`` have passed);
5. **predictor** (``predictor = true``): the delayed measurement carried forward over the
   delay with the plant model ``J w' = u - F``, using the inputs applied since and the
   observer's friction estimates: ``w_pred = w_meas + (Ts / J) sum_{j=k-d}^{k-1} (u_j -
   F_hat_j)`` and ``theta_pred = theta_meas + sum_j (Ts w_j + Ts² (u_j - F_hat_j) /
   (2 J))`` with ``w_j`` the velocity so predicted. Exact for a plant whose friction is
   ``F_hat`` driven by a zero-order-held ``u``.

The tracking loop is forward Euler of ``theta_e' = w_e + k1 (theta_q - theta_e)``,
``w_e' = k2 (theta_q - theta_e)`` with ``k1 = 2 omega``, ``k2 = omega²`` (critically
damped, ``omega = velocity_bandwidth`` rad/s). Its error on a constant-speed ramp obeys
``x_{k+1} = [[1 - 2 omega Ts, Ts], [-omega² Ts, 1]] x_k``, whose characteristic
polynomial is ``(z - (1 - omega Ts))²``: a double pole at ``1 - omega Ts``, stable for
``0 < omega Ts < 2`` (dead-beat at ``omega Ts = 1``: two samples). Bandwidths at or above
``2 / Ts`` are refused.

The arithmetic is :mod:`frictionlab.sim._sensor_kernels` (numba, one sample at a time,
the state an explicit array); this module holds the parameters and their checks.
See ``docs/sensor-effects.md``.
"""

from __future__ import annotations

import math
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field, model_validator

from frictionlab._params import ParameterError, Params

__all__ = [
    "MAX_DELAY_SAMPLES",
    "SEED_MAX",
    "TRACKING_LIMIT",
    "VELOCITY_SOURCES",
    "Sensor",
    "SensorParams",
    "check_sensor",
    "measure",
]

VELOCITY_SOURCES = ("plant", "difference", "tracking")
"""Where the measured velocity comes from (:attr:`Sensor.velocity`)."""
TRACKING_LIMIT = 2.0
"""The tracking loop's stability limit on ``velocity_bandwidth · Ts`` (exclusive): its
double pole ``1 - omega Ts`` leaves the unit disc at -1."""
MAX_DELAY_SAMPLES = 100_000
"""Most samples of measurement delay (the delay line's length)."""
SEED_MAX = 2**32 - 1
"""Largest ``seed`` (the noise generator's key is 32 bits)."""
MULTIPLE_TOLERANCE = 1e-9
"""Relative tolerance of ``delay / Ts`` being a whole number (decimal sample times such
as 1e-3 are not exact in binary)."""

MODE_PLANT, MODE_DIFFERENCE, MODE_TRACKING = 0.0, 1.0, 2.0
"""The kernel's codes of :data:`VELOCITY_SOURCES`."""


class SensorParams(NamedTuple):
    """The numbers the sensor kernel reads, resolved for a sample time (SI units)."""

    q: float  # encoder step, rad or m; 0: no encoder
    mode: float  # MODE_PLANT | MODE_DIFFERENCE | MODE_TRACKING
    Ts: float  # sample time, s
    inv_Ts: float  # 1/s
    k1: float  # tracking loop, 2 omega, 1/s
    k2: float  # tracking loop, omega², 1/s²
    sigma: float  # velocity noise std, rad/s
    seed: float  # the noise generator's key, a whole number in [0, 2**32)
    delay: float  # delay, whole samples
    predictor: float  # 1.0: predict over the delay, 0.0: not
    inv_J: float  # the predictor's 1/J, 1/(kg·m²)


class Sensor(Params):
    """How the sampled loop measures position and velocity (each effect optional).

    Parameters
    ----------
    counts_per_rev : int or None
        Rotary encoder counts per revolution (after any quadrature), ``>= 1``: step
        ``q = 2 pi / counts_per_rev`` rad. None: the position is not quantised.
    counts_per_m : float or None
        Linear encoder counts per metre, ``> 0``: step ``q = 1 / counts_per_m`` m (the
        axis's position is then read in m). Not together with ``counts_per_rev``.
    velocity : {"plant", "difference", "tracking"}
        The measured velocity: the plant's own (default), the backward difference of the
        (quantised) position over ``Ts``, or the tracking loop's estimate.
    velocity_bandwidth : float or None
        The tracking loop's bandwidth ``omega``, rad/s, ``> 0`` and ``< 2 / Ts``; required
        with ``velocity = "tracking"`` and refused otherwise.
    velocity_noise : float
        Standard deviation of the Gaussian noise added to the measured velocity, rad/s,
        ``>= 0``.
    seed : int
        The noise's seed, ``0 <= seed <= 2**32 - 1``: the same seed gives the same noise.
    delay : float
        Measurement delay, s, ``>= 0``, a whole number of sample times and shorter than
        the run (at most :data:`MAX_DELAY_SAMPLES` samples).
    predictor : bool
        Carry the delayed measurement forward over the delay with the plant model and
        the observer's friction estimate (module docstring).

    References
    ----------
    ``docs/sensor-effects.md``; paper section 5 (the authors' list of what a real
    controller adds: sampling, encoder resolution, delay).

    Examples
    --------
    >>> s = Sensor(counts_per_rev=4096, velocity="difference")
    >>> round(s.step, 9)  # rad
    0.001533981
    >>> s.resolve(Ts=1e-3, t_end=1.0, J=1.0).delay
    0.0
    """

    counts_per_rev: int | None = Field(
        default=None, ge=1, description="rotary encoder counts per revolution (>= 1)"
    )
    counts_per_m: float | None = Field(
        default=None, gt=0, description="linear encoder counts per metre, 1/m (> 0)"
    )
    velocity: Literal["plant", "difference", "tracking"] = Field(
        default="plant", description="measured velocity: plant | difference | tracking"
    )
    velocity_bandwidth: float | None = Field(
        default=None, gt=0, description="tracking loop bandwidth, rad/s (0 < omega < 2/Ts)"
    )
    velocity_noise: float = Field(
        default=0.0, ge=0, description="velocity noise standard deviation, rad/s (>= 0)"
    )
    seed: int = Field(default=0, ge=0, le=SEED_MAX, description="noise seed (0 .. 2**32-1)")
    delay: float = Field(
        default=0.0, ge=0, description="measurement delay, s (>= 0, a multiple of Ts)"
    )
    predictor: bool = Field(
        default=False, description="predict the delayed measurement over the delay"
    )

    @model_validator(mode="after")
    def _consistent(self) -> Sensor:
        if self.counts_per_rev is not None and self.counts_per_m is not None:
            raise ValueError(
                "counts_per_rev and counts_per_m: give one (a rotary or a linear encoder), "
                f"not both (got {self.counts_per_rev} and {self.counts_per_m:g})"
            )
        if self.velocity == "tracking" and self.velocity_bandwidth is None:
            raise ValueError(
                "velocity_bandwidth: required with velocity = 'tracking' (rad/s, > 0 and < 2/Ts)"
            )
        if self.velocity != "tracking" and self.velocity_bandwidth is not None:
            raise ValueError(
                f"velocity_bandwidth: only used with velocity = 'tracking' (got velocity = "
                f"{self.velocity!r}); remove it or set velocity = 'tracking'"
            )
        return self

    @property
    def is_ideal(self) -> bool:
        """True where it measures the plant's own ``theta`` and ``w`` (every effect off:
        no encoder, the plant's velocity, no noise, no delay)."""
        return (
            self.step == 0.0
            and self.velocity == "plant"
            and self.velocity_noise == 0.0
            and self.delay == 0.0
        )

    @property
    def step(self) -> float:
        """The encoder step ``q``, rad (rotary) or m (linear); 0.0 without an encoder."""
        if self.counts_per_rev is not None:
            return 2.0 * math.pi / self.counts_per_rev
        if self.counts_per_m is not None:
            return 1.0 / self.counts_per_m
        return 0.0

    def delay_samples(self, Ts: float, *, ts_name: str = "Ts") -> int:
        """The delay as a whole number of samples of ``Ts`` s.

        Raises
        ------
        ParameterError
            ``delay`` is not a whole multiple of ``Ts`` (naming both and the nearest
            multiples) or is more than :data:`MAX_DELAY_SAMPLES` samples.
        """
        ratio = self.delay / Ts
        d = round(ratio)
        if abs(ratio - d) > MULTIPLE_TOLERANCE * max(1.0, ratio):
            lo, hi = math.floor(ratio), math.ceil(ratio)
            raise ParameterError(
                f"sensor.delay: {self.delay:g} s is not a whole number of sample times "
                f"{ts_name} = {Ts:g} s ({ratio:.6g} samples); the nearest are "
                f"{lo * Ts:.10g} s and {hi * Ts:.10g} s"
            )
        if d > MAX_DELAY_SAMPLES:
            raise ParameterError(
                f"sensor.delay: {self.delay:g} s is {d} samples of {ts_name} = {Ts:g} s; "
                f"at most {MAX_DELAY_SAMPLES} samples ({MAX_DELAY_SAMPLES * Ts:.6g} s)"
            )
        return d

    def resolve(
        self, Ts: float, t_end: float, J: float, *, ts_name: str = "Ts", t_end_name: str = "t_end"
    ) -> SensorParams:
        """Check this sensor against a sample time and a run, and give the kernel's numbers.

        Parameters
        ----------
        Ts : float
            Sample time, s, ``> 0``.
        t_end : float
            The run's length, s: the delay must be shorter.
        J : float
            The predictor's inertia, kg·m² (kg), ``> 0`` (the plant's).
        ts_name, t_end_name : str
            How the messages name ``Ts`` and ``t_end`` (``controller.sample_time``).

        Returns
        -------
        SensorParams

        Raises
        ------
        ParameterError
            A delay that is not a whole number of samples, or not shorter than the run;
            a tracking bandwidth at or beyond the stability limit ``2 / Ts``; a ``Ts``,
            ``t_end`` or ``J`` that is not a positive finite number.
        """
        for name, value in ((ts_name, Ts), (t_end_name, t_end), ("plant.J", J)):
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ParameterError(f"{name}: must be a finite number > 0 (got {value!r})")
        d = self.delay_samples(Ts, ts_name=ts_name)
        if self.delay >= t_end:
            raise ParameterError(
                f"sensor.delay: {self.delay:g} s is not shorter than the run, "
                f"{t_end_name} = {t_end:g} s"
            )
        k1 = k2 = 0.0
        mode = {"plant": MODE_PLANT, "difference": MODE_DIFFERENCE}.get(self.velocity)
        if self.velocity == "tracking":
            omega = float(self.velocity_bandwidth)
            if omega * Ts >= TRACKING_LIMIT:
                raise ParameterError(
                    f"sensor.velocity_bandwidth: {omega:g} rad/s times {ts_name} = {Ts:g} s "
                    f"is {omega * Ts:.6g}, at or beyond {TRACKING_LIMIT:g}, the stability "
                    f"limit of the discretised tracking loop (double pole at 1 - omega·Ts); "
                    f"use velocity_bandwidth < {TRACKING_LIMIT / Ts:.6g} rad/s "
                    f"(dead-beat at {1.0 / Ts:.6g})"
                )
            mode, k1, k2 = MODE_TRACKING, 2.0 * omega, omega * omega
        return SensorParams(
            q=self.step,
            mode=mode,
            Ts=float(Ts),
            inv_Ts=1.0 / Ts,
            k1=k1,
            k2=k2,
            sigma=float(self.velocity_noise),
            seed=float(self.seed),
            delay=float(d),
            predictor=1.0 if self.predictor and d > 0 else 0.0,
            inv_J=1.0 / J,
        )


def check_sensor(scenario: Any, times: Any) -> None:
    """Check a scenario's sensor against its sampled loop (its validation calls this).

    Parameters
    ----------
    scenario : Scenario
        Its ``sensor``, ``settings.t_end`` and ``plant.J`` are read.
    times : SampleTimes or None
        The loop's sample times (:attr:`Scenario.sampling`); None for a continuous loop.

    Raises
    ------
    ParameterError
        A sensor with any effect in a continuous loop, or one that does not fit the
        controller's sample time or the run (:meth:`Sensor.resolve`'s messages, naming
        ``sensor.<key>``, ``controller.sample_time`` and ``settings.t_end``); a
        ``ValueError``, so the scenario's validator reports it as its own.
    """
    sensor = scenario.sensor
    if sensor.is_ideal:
        return
    if times is None:
        raise ParameterError(
            "sensor: the sensors act in the sampled loop only; set controller.sample_time "
            "(s), or remove the [sensor] table's effects"
        )
    sensor.resolve(
        times.controller, scenario.settings.t_end, scenario.plant.J,
        ts_name="controller.sample_time", t_end_name="settings.t_end",
    )  # fmt: skip


def measure(
    params: SensorParams,
    theta: ArrayLike,
    w: ArrayLike,
    u: ArrayLike | None = None,
    f_hat: ArrayLike | None = None,
    *,
    theta0: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """What the sensor reads over sampled true positions and velocities (no loop).

    Parameters
    ----------
    params : SensorParams
        From :meth:`Sensor.resolve`.
    theta, w : array_like, shape (n,)
        True position (rad or m) and velocity (rad/s or m/s) at ``t_k = k Ts``.
    u, f_hat : array_like, shape (n,), optional
        The input held from sample ``k`` to ``k + 1`` and the friction estimate it held
        (N·m or N), for the predictor; zeros if not given.
    theta0 : float, optional
        The position the difference and the tracking loop start from (default
        ``theta[0]``).

    Returns
    -------
    theta_m, w_m : ndarray, shape (n,)
        The measured position and velocity.
    """
    from frictionlab.sim import _sensor_kernels as kern

    theta = np.ascontiguousarray(theta, dtype=float)
    w = np.ascontiguousarray(w, dtype=float)
    n = theta.shape[0]
    u = np.zeros(n) if u is None else np.ascontiguousarray(u, dtype=float)
    f_hat = np.zeros(n) if f_hat is None else np.ascontiguousarray(f_hat, dtype=float)
    for name, values in (("theta", theta), ("w", w), ("u", u), ("f_hat", f_hat)):
        if values.shape != (n,):
            raise ParameterError(f"{name}: shape {values.shape}; expected ({n},) like theta")
        if not np.all(np.isfinite(values)):
            raise ParameterError(f"{name}: must be finite (NaN or infinity found)")
    state = np.zeros(kern.state_size(int(params.delay)))
    p = tuple(float(v) for v in params)
    kern.sensor_reset(state, p, float(theta[0] if theta0 is None else theta0) if n else 0.0)
    theta_m = np.empty(n)
    w_m = np.empty(n)
    kern.sensor_run(state, p, theta, w, u, f_hat, theta_m, w_m)
    return theta_m, w_m
