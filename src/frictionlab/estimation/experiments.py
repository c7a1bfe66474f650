"""Experiments to run on a new axis: the reference trajectories that identify its friction.

Three designs, each a position reference for the axis's own position loop, sampled at the
drive's logging rate:

* :func:`constant_velocity_experiment` — log-spaced constant-velocity plateaus in both
  directions (the static map ``F(v)``: Coulomb, viscous, the Stribeck dip). Each plateau
  is reached with a bounded acceleration, held for a settle time (the loop's transient,
  left out of the measurement) and then for the measurement time, and left back to rest;
  ``+v`` and ``-v`` alternate, so the axis returns to where it started after each pair.
* :func:`presliding_experiment` — a position sine at rest whose torque stays below
  breakaway (half of ``Fc`` by default), so the contact's stiffness ``sigma0`` alone
  balances it (pre-sliding).
* :func:`breakaway_experiment` — slow position ramps forward and back from rest: the
  loop's torque rises until the axis breaks away, so the log shows the breakaway torque.

Every design is an :class:`ExperimentDesign`: the samples ``t, r, r'``, the segments to
measure (with their settle times) and the values the design was made with. The defaults
follow from the axis (``J``, ``Fc``) and the position loop's bandwidth ``wn``:

* settle time :data:`SETTLE_WN` ``/ wn`` (= 0.16 s at the paper's 62.8 rad/s): the ITAE
  loop (72) with its pre-filter (73) tracks a velocity step to within 2 % in under
  ``7 / wn`` on the paper's Coulomb and LuGre axes (``tests/estimation/test_experiments.py``
  measures it); 10/wn leaves a margin for an axis tuned less well;
* acceleration ``Fc / J``: the acceleration torque stays at the Coulomb level, so the
  drive's torque never exceeds about twice the friction it measures;
* measurement time 1 s per plateau, speeds 0.01–10 rad/s (rotary) or 0.001–0.5 m/s
  (linear), 8 per direction.

:func:`frictionlab.estimation.experiment_data.simulate_experiment` runs a design on a
simulated axis, to check the identification pipeline before touching hardware.

References
----------
Armstrong-Hélouvry, Dupont & Canudas de Wit (1994), *A survey of models, analysis tools
and compensation methods for the control of machines with friction*, Automatica 30(7)
(constant-velocity tests, breakaway tests); Canudas de Wit, Olsson, Åström & Lischinsky
(1995), IEEE TAC 40(3) (pre-sliding and ``sigma0``).
"""

from __future__ import annotations

import math

import numpy as np

from frictionlab.control.itae import itae_pid_gains
from frictionlab.errors import ParameterError
from frictionlab.estimation._design import (
    MAX_SAMPLES,
    ExperimentDesign,
    Profile,
    Segment,
    check_axis,
    check_drive,
    check_size,
    common_checks,
    positive,
    whole_number,
)

__all__ = [
    "DEFAULT_RANGES",
    "EXPERIMENTS",
    "MAX_LEVELS",
    "MAX_SAMPLES",
    "SETTLE_WN",
    "ExperimentDesign",
    "Segment",
    "breakaway_experiment",
    "breakaway_wait",
    "check_range",
    "constant_velocity_experiment",
    "presliding_experiment",
]

EXPERIMENTS = ("constant-velocity", "pre-sliding", "breakaway")
"""The experiment kinds, as ``frictionlab experiment`` names them."""

SETTLE_WN = 10.0
"""Default settle time times the position loop's ``wn`` (10/wn s)."""

DEFAULT_RANGES = {"rotary": (0.01, 10.0), "linear": (0.001, 0.5)}
"""Default plateau speeds, SI (rad/s, m/s), by axis kind."""

MAX_LEVELS = 50
"""Most plateau speeds per direction."""

MAX_DECADES = 6.0
"""Widest plateau range, decades (v_max / v_min <= 1e6)."""

DEFAULT_WN = 62.8
"""Default position-loop bandwidth, rad/s (the paper's ITAE design, section 4)."""


def check_range(velocity_range: tuple[float, float], axis: str = "rotary") -> tuple[float, float]:
    """The plateau range ``(v_min, v_max)`` checked: ``0 < v_min < v_max``, at most
    :data:`MAX_DECADES` decades wide.

    Raises
    ------
    ParameterError
        Naming ``velocity_range``, the unit and the allowed limits.
    """
    unit = "rad/s" if axis == "rotary" else "m/s"
    try:
        low, high = (float(v) for v in velocity_range)
    except (TypeError, ValueError):
        raise ParameterError(
            f"velocity_range (--range) must be two numbers V_MIN,V_MAX in {unit}; got "
            f"{velocity_range!r}"
        ) from None
    if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
        raise ParameterError(
            f"velocity_range (--range) must satisfy 0 < V_MIN < V_MAX (finite, {unit}); got "
            f"{low:g},{high:g}"
        )
    if math.log10(high / low) > MAX_DECADES:
        raise ParameterError(
            f"velocity_range (--range) {low:g},{high:g} {unit} spans {math.log10(high / low):.3g} "
            f"decades; at most {MAX_DECADES:g} (V_MAX / V_MIN <= 1e{MAX_DECADES:g})"
        )
    return low, high


def breakaway_wait(J: float, Fc: float, wn: float, speed: float) -> float:
    """The extra settle time of a plateau at ``speed`` reached from rest, s.

    ``2 sqrt(2 Fc / (Ki |v|))`` with ``Ki = J wn³`` the ITAE loop's integral gain (72):
    from rest the axis sticks while the position error grows as ``v t`` and the integral
    action as ``Ki v t² / 2``, so the loop needs ``sqrt(2 Fc / (Ki v))`` to build the
    Coulomb torque, then catches up. On a Coulomb + viscous axis the velocity was within
    2 % of ``v`` after ``10 / wn`` plus 0.7 to 1.7 times that build-up time, 0.01 to
    10 rad/s (``tests/estimation/test_experiments.py``); the factor 2 is the margin.
    """
    return 2.0 * math.sqrt(2.0 * Fc / (J * wn**3 * abs(speed)))


def _common(J, Fc, wn, sample_rate, settle):
    return common_checks(J, Fc, wn, sample_rate, settle, SETTLE_WN)


def constant_velocity_experiment(
    J: float,
    Fc: float,
    *,
    velocity_range: tuple[float, float] | None = None,
    levels: int = 8,
    hold: float = 1.0,
    settle: float | None = None,
    acceleration: float | None = None,
    wn: float = DEFAULT_WN,
    sample_rate: float = 1000.0,
    axis: str = "rotary",
    travel: float | None = None,
) -> ExperimentDesign:
    """Log-spaced constant-velocity plateaus in both directions.

    For each speed, slowest first: accelerate to ``+v`` at ``acceleration``, settle, hold
    for ``hold`` seconds, decelerate to rest, rest for ``settle``; then the same at
    ``-v``. Each pair of plateaus returns the axis to its start.

    Parameters
    ----------
    J : float
        The axis's inertia (kg·m²) or mass (kg), > 0: with ``Fc`` it sets the default
        acceleration.
    Fc : float
        Its Coulomb friction, roughly (N·m or N), > 0.
    velocity_range : (float, float), optional
        ``(v_min, v_max)``, rad/s or m/s, ``0 < v_min < v_max``, at most 6 decades.
        Default 0.01–10 rad/s (rotary), 0.001–0.5 m/s (linear).
    levels : int
        Speeds per direction, log-spaced over the range, 2 to 50. Default 8.
    hold : float
        Measurement time per plateau after its settle time, s, > 0. Default 1.
    settle : float, optional
        Settle time of every plateau, s, > 0. Default: ``10 / wn`` (:data:`SETTLE_WN`)
        plus :func:`breakaway_wait` at the plateau's speed. The rest between plateaus is
        ``10 / wn`` (or ``settle``).
    acceleration : float, optional
        rad/s² or m/s², > 0; default ``Fc / J``.
    wn : float
        Bandwidth of the axis's position loop, rad/s, > 0 (default 62.8, the paper's).
    sample_rate : float
        Logging rate, Hz, in [1, 1e6]. Default 1000.
    axis : {"rotary", "linear"}
    travel : float, optional
        The axis's usable travel, rad or m, > 0: a design whose reference spans more is
        refused, naming the plateau that does not fit. Default: unlimited (a rotary
        axis).

    Returns
    -------
    ExperimentDesign
        One ``"plateau"`` segment per speed and direction: ``+v1, -v1, +v2, -v2, ...``.

    Raises
    ------
    ParameterError
        A value out of its range, named with the range.
    """
    axis = check_axis(axis)
    fixed_settle = settle is not None
    J, Fc, wn, sample_rate, settle = _common(J, Fc, wn, sample_rate, settle)
    low, high = check_range(DEFAULT_RANGES[axis] if velocity_range is None else velocity_range,
                            axis)  # fmt: skip
    levels = whole_number("levels", levels, 2, MAX_LEVELS)
    hold = positive("hold", hold)
    acceleration = Fc / J if acceleration is None else positive("acceleration", acceleration)
    speeds = np.geomspace(low, high, levels)
    rest = settle
    profile = Profile()
    profile.hold(rest)  # at rest: the log starts with a zero-velocity stretch
    segments = []
    settles = []
    for v in speeds:
        wait = settle if fixed_settle else settle + breakaway_wait(J, Fc, wn, float(v))
        settles.append(wait)
        for signed in (float(v), -float(v)):
            profile.ramp_to(signed, acceleration)
            start = profile.now
            profile.hold(wait + hold)
            segments.append(Segment("plateau", start, start + wait, profile.now, signed))
            profile.ramp_to(0.0, acceleration)
            profile.hold(rest)
    check_size(profile.now, sample_rate)
    t, r, v = profile.sample(sample_rate)
    if travel is not None:
        travel = positive("travel", travel)
        span = float(np.ptp(r))
        if span > travel:
            # Each +v, -v pair starts at 0: the fastest plateau goes furthest.
            fast = float(speeds[-1])
            reach = fast**2 / acceleration + fast * (settles[-1] + hold)
            fits = [float(u) for u, w in zip(speeds, settles, strict=True)
                    if u**2 / acceleration + u * (w + hold) <= travel]  # fmt: skip
            ramps = fast**2 / acceleration
            raise ParameterError(
                f"travel: the plateaus need {span:.4g}, the axis has {travel:g}; the plateau at "
                f"{fast:g} travels {reach:.4g} (accelerating and braking {ramps:.4g}, "
                f"settle and hold {fast * (settles[-1] + hold):.4g}); the fastest of its speeds "
                "that fits is "
                + (f"{fits[-1]:.4g}" if fits else "none of the speeds")
                + ": lower V_MAX (--range) or the hold, or raise the acceleration"
            )
    parameters = {
        "J": J, "Fc": Fc, "wn": wn, "velocity_range": [low, high], "levels": levels,
        "speeds": speeds.tolist(), "hold": hold, "settle": settles, "rest": rest,
        "acceleration": acceleration, "travel": travel,
    }  # fmt: skip
    return ExperimentDesign("constant-velocity", t, r, v, tuple(segments), axis, sample_rate,
                            parameters)  # fmt: skip


def presliding_experiment(
    J: float,
    Fc: float,
    *,
    amplitude: float | None = None,
    torque_fraction: float = 0.5,
    drive: str = "position",
    frequency: float = 1.0,
    cycles: int = 5,
    settle: float | None = None,
    wn: float = DEFAULT_WN,
    sample_rate: float = 1000.0,
    axis: str = "rotary",
) -> ExperimentDesign:
    """A position sine at rest whose torque stays below breakaway: the stiffness ``sigma0``.

    Below breakaway the friction is the contact's spring, ``F ≈ sigma0 · theta``: the
    ratio of the loop's torque to the displacement it causes is ``sigma0``. The sine is
    designed for its **torque**, not its motion, so that it stays below breakaway
    whatever ``sigma0`` is: with the axis held by its bristles, the ITAE loop (72) and
    its pre-filter (73) turn a reference ``r`` into the torque ``(Ki / s) r`` (the
    pre-filter cancels the PID's zeros), so a reference amplitude
    ``torque_fraction · Fc · 2 pi f / Ki`` (``Ki = J wn³``) gives a torque amplitude of
    ``torque_fraction · Fc`` on a stiff contact and less on a soft one; the axis moves
    about ``torque_fraction · Fc / sigma0``. The reference is ``amplitude · cos(2 pi f
    (t - t0))`` over whole periods: its integral, and so the torque, has no mean (a
    sine's would, and peak at twice the aim); the step to ``amplitude`` at ``t0`` is no
    torque step (``Ki / s`` has no direct feed-through). On the paper's LuGre axis the default
    (half of ``Fc``, 1 Hz) is a reference of 9.4 mrad and a motion of 4 µrad, and
    the torque peaks at 0.5 ``Fc`` (``tests/estimation/test_experiments.py``).

    Parameters
    ----------
    J, Fc : float
        The axis's inertia and rough Coulomb level, > 0.
    amplitude : float, optional
        The reference's amplitude, rad or m, > 0, at most 1; default from
        ``torque_fraction`` as above.
    torque_fraction : float
        The torque amplitude aimed at, as a fraction of ``Fc``, in (0, 1). Default 0.5.
    drive : {"position", "torque"}
        ``"torque"``: no position loop, the torque ``torque_fraction · Fc · sin(2 pi f
        (t - t0))`` applied open loop (the cleanest pre-sliding test: nothing but the
        contact holds the axis; ``amplitude`` does not apply). Default ``"position"``.
    frequency : float
        Hz, > 0, at most ``sample_rate / 20`` (20 samples a period). Default 1.
    cycles : int
        Periods, 1 to 1000. Default 5.
    settle : float, optional
        Rest before and after the sine, s; default ``10 / wn``.
    wn, sample_rate, axis
        As for :func:`constant_velocity_experiment`.

    Returns
    -------
    ExperimentDesign
        One ``"sine"`` segment; its settle time is the first period.

    Raises
    ------
    ParameterError
        A value out of its range.
    """
    axis = check_axis(axis)
    drive = check_drive(drive)
    J, Fc, wn, sample_rate, settle = _common(J, Fc, wn, sample_rate, settle)
    frequency = positive("frequency", frequency, upper=sample_rate / 20)
    fraction = float(torque_fraction)
    if not (math.isfinite(fraction) and 0 < fraction < 1):
        raise ParameterError(f"torque_fraction must be in (0, 1); got {torque_fraction!r}")
    om = 2 * math.pi * frequency
    _, Ki, _ = itae_pid_gains(J, wn)
    if drive == "torque" and amplitude is not None:
        raise ParameterError("amplitude applies to the position drive; the torque drive "
                             "is sized by torque_fraction")  # fmt: skip
    if amplitude is None:
        amplitude = fraction * Fc * om / Ki
    amplitude = positive("amplitude", amplitude, upper=1.0)
    cycles = whole_number("cycles", cycles, 1, 1000)
    period = 1.0 / frequency
    start = math.ceil(settle * sample_rate - 1e-9) / sample_rate  # on a sample: r(start) = A
    end = start + cycles * period
    duration = end + settle
    check_size(duration, sample_rate)
    n = math.ceil(duration * sample_rate - 1e-9) + 1
    t = np.arange(n) / sample_rate
    inside = (t >= start) & (t <= end)
    # A cosine, not a sine: the torque is the reference's integral, and the integral of
    # cos from its start has no mean (a sine's, (1 - cos) / om, would double the peak).
    phase = om * (t - start)
    r = np.where(inside, amplitude * np.cos(phase), 0.0)
    v = np.where(inside, -amplitude * om * np.sin(phase), 0.0)
    if drive == "torque":
        torque = np.where(inside, fraction * Fc * np.sin(phase), 0.0)
        segments = (Segment("sine", start, start + period, end, fraction * Fc),)
        parameters = {
            "J": J, "Fc": Fc, "drive": drive, "torque_fraction": fraction,
            "frequency": frequency, "cycles": cycles, "settle": settle,
        }  # fmt: skip
        return ExperimentDesign("pre-sliding", t, None, None, segments, axis, sample_rate,
                                parameters, drive="torque", torque=torque)  # fmt: skip
    segments = (Segment("sine", start, start + period, end, amplitude * om),)
    parameters = {
        "J": J, "Fc": Fc, "wn": wn, "drive": drive, "amplitude": amplitude,
        "torque_fraction": fraction, "expected_torque": amplitude * Ki / om,
        "frequency": frequency, "cycles": cycles, "settle": settle,
    }  # fmt: skip
    return ExperimentDesign("pre-sliding", t, r, v, segments, axis, sample_rate, parameters)


def breakaway_experiment(
    J: float,
    Fc: float,
    *,
    drive: str = "position",
    rate: float | None = None,
    torque_peak: float = 1.5,
    ramp_time: float = 2.0,
    repeats: int = 2,
    settle: float | None = None,
    wn: float = DEFAULT_WN,
    sample_rate: float = 1000.0,
    axis: str = "rotary",
    travel: float | None = None,
) -> ExperimentDesign:
    """Slow ramps from rest, forward and back: the breakaway torque.

    ``drive="position"``: each ramp of the position reference starts from rest at a
    constant slow ``rate``; in stick the position error, and with it the loop's torque,
    grows until the torque reaches breakaway and the axis slips. ``drive="torque"``
    (open loop): the torque rises linearly from 0 to ``torque_peak · Fc`` in
    ``ramp_time`` and falls back to 0 in as long; the axis breaks away where the torque
    passes the breakaway level, slides, and sticks again as the torque falls. After
    each ramp ``settle`` at rest, then the same the other way; ``repeats`` pairs.

    Parameters
    ----------
    J, Fc : float
        The axis's inertia and rough Coulomb level, > 0.
    drive : {"position", "torque"}
        Through the axis's position loop, or open loop. Default ``"position"``.
    rate : float, optional
        Position drive: ramp speed, rad/s or m/s, > 0; default the slowest default
        plateau speed (0.01 rad/s, 0.001 m/s).
    torque_peak : float
        Torque drive: the peak torque as a multiple of ``Fc``, in (1, 10]: above any
        breakaway level the axis may have (stiction is rarely above 1.5 ``Fc``).
        Default 1.5.
    ramp_time : float
        Duration of each ramp (of each half of a torque ramp), s, > 0, rounded to whole
        samples. Default 2.
    repeats : int
        Forward-and-back pairs, 1 to 100. Default 2.
    settle : float, optional
        Rest before and between the ramps, s, rounded up to whole samples; default
        ``10 / wn``.
    wn, sample_rate, axis, travel
        As for :func:`constant_velocity_experiment` (``travel``: the position drive's
        ramps; a torque drive's motion is the axis's own).

    Returns
    -------
    ExperimentDesign
        One ``"ramp"`` segment per ramp, signed by its direction (``velocity``: the
        rate, or for a torque drive the peak torque); its settle time is 0 (the
        breakaway is the transient measured).
    """
    axis = check_axis(axis)
    drive = check_drive(drive)
    J, Fc, wn, sample_rate, settle = _common(J, Fc, wn, sample_rate, settle)
    rate = DEFAULT_RANGES[axis][0] if rate is None else positive("rate", rate)
    peak = positive("torque_peak", torque_peak, upper=10.0)
    if peak <= 1.0:
        raise ParameterError(f"torque_peak must be in (1, 10] (times Fc); got {torque_peak!r}")
    ramp_time = positive("ramp_time", ramp_time)
    repeats = whole_number("repeats", repeats, 1, 100)
    step = 1.0 / sample_rate
    # On the sample grid, so that a ramp's end (the peak torque) is a sample.
    settle = max(math.ceil(settle * sample_rate - 1e-9), 2) * step
    ramp_time = max(round(ramp_time * sample_rate), 2) * step
    halves = 2 if drive == "torque" else 1
    duration = settle + 2 * repeats * (halves * ramp_time + settle)
    check_size(duration, sample_rate)
    profile = Profile()  # the position drive's velocity, or the torque drive's torque
    profile.hold(settle)
    segments = []
    for _ in range(repeats):
        for sign in (1.0, -1.0):
            start = profile.now
            if drive == "position":
                # A position ramp's velocity steps from 0 to the rate: knots a sample apart.
                profile.ramp_to(sign * rate, rate / step)
                profile.hold(ramp_time - step)
                profile.ramp_to(0.0, rate / step)
                level = sign * rate
            else:
                level = sign * peak * Fc
                profile.ramp_to(level, peak * Fc / ramp_time)
                profile.ramp_to(0.0, peak * Fc / ramp_time)
            segments.append(Segment("ramp", start, start, profile.now, level))
            profile.hold(settle - (step if drive == "position" else 0.0))
    t, r, v = profile.sample(sample_rate)
    if travel is not None and drive == "position":
        travel = positive("travel", travel)
        if rate * ramp_time > travel:
            raise ParameterError(
                f"travel: each ramp moves {rate * ramp_time:.4g}, the axis has {travel:g}: "
                f"lower the rate or ramp_time (at most {travel / rate:.4g} s at this rate)"
            )
    parameters = {
        "J": J, "Fc": Fc, "wn": wn, "drive": drive, "ramp_time": ramp_time,
        "repeats": repeats, "settle": settle,
    }  # fmt: skip
    if drive == "position":
        parameters["rate"] = rate
        return ExperimentDesign("breakaway", t, r, v, tuple(segments), axis, sample_rate,
                                parameters)  # fmt: skip
    parameters["torque_peak"] = peak
    return ExperimentDesign("breakaway", t, None, None, tuple(segments), axis, sample_rate,
                            parameters, drive="torque", torque=v)  # fmt: skip
