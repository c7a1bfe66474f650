"""Output-error identification: fit a catalogue friction model by simulating the axis.

The axis ``J q'' = u − offset − F(q', z)`` is simulated with the log's measured input
``u`` through the compiled engine (:func:`frictionlab.sim.engine.simulate`): the input
samples are a :class:`~frictionlab.sim.reference.Sampled` reference (linear
interpolation between samples) and the controller is
:class:`~frictionlab.control.OpenLoop` (``u_p = r − offset``), so the simulated axis is
a scenario like any other, RK4 at a step chosen from the model's stiffness
(:func:`integration_step`). The model's parameters minimise the **velocity** error

    e_k = v̂_k − v_k,

``v`` the log's velocity as the estimator sees it (the position differentiated, or the
velocity smoothed, by :func:`~frictionlab.estimation.derivatives.differentiate`) and
``v̂`` the simulated position (or velocity) passed through the same differentiator with
the same settings, so the filter's lag and attenuation apply to both and the bristle
mode's ringing above the cut-off is compared with nothing. Velocity, not position: the
position of an integrating plant driven open loop drifts with any error of the offset
or of ``Fc`` (the error grows like ``t``), so a position fit weighs the end of a window
most and trades every parameter against the drift; the velocity of a damped axis
(viscous friction, stick) forgets its errors, which is why output-error friction
identification uses it (Gautier, Janot, Vandanjon 2013, DIDIM).

Closed-loop logs (a position loop, as EMPS): the measured input is used as the
open-loop input of the simulated axis, which then drifts from the measured one. The
fit is made on ``windows`` windows, each simulated from the measured position and
velocity at its start (multiple shooting with the states re-initialised from the
measurement, friction states at rest), so a drift can grow for one window only. This
needs no knowledge of the controller (DIDIM simulates the closed loop with it); its
limit is that a window must be long enough for the friction to show (several
reversals or a stick) and short enough for the drift to stay small.

The fit is ``scipy.optimize.least_squares`` (trust-region reflective, bounds) in the
internal coordinates of :mod:`frictionlab.estimation.oe_parameters`, from the
least-squares estimates or from a given start (``start=``: a static map's parameters,
:mod:`frictionlab.estimation.oe_start`); its Jacobian is forward differences computed
as **one batch** of perturbed simulations per evaluation
(:func:`frictionlab.sim.batch.run_batch`, parallel over the cores). It uses the first
``1 − validation_fraction`` of the log; the rest (25 % by default) is the held-out
validation, simulated with the fitted parameters.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError
from frictionlab.estimation._oe_runs import JACOBIAN_STEP, OutputErrorRuns, rms, split_windows
from frictionlab.estimation.derivatives import Derivatives, differentiate
from frictionlab.estimation.oe_parameters import (
    FITTABLE_MODELS,
    ParameterSpace,
    parameter_space,
    start_at,
    unit_of,
    with_start,
)
from frictionlab.estimation.oe_start import resolve_start
from frictionlab.estimation.pipeline import Estimate
from frictionlab.io.logs import MeasuredLog

__all__ = [
    "DEFAULT_VALIDATION_FRACTION",
    "ClosedLoop",
    "OutputErrorFit",
    "fit_output_error",
    "integration_step",
    "parse_models",
]

DEFAULT_VALIDATION_FRACTION = 0.25
"""The last quarter of the log is held out: simulated with the fitted parameters only."""
MAX_EVALUATIONS = 40
"""Most residual evaluations of one fit (each one simulation per window)."""
MAX_ROUNDS = 3
"""A fit that ends on a stiffness bound is run again from its result, at most this often."""
RK4_MARGIN = 2.5
"""``dt`` times the fastest real mode stays below this: RK4's limit is 2.785, and 2.5
is the engine's own check of LuGre's bristle mode (``engine.BRISTLE_STIFFNESS_LIMIT``)."""
OSCILLATION_STEPS = 2.0
"""``dt`` times the pre-sliding frequency ``sqrt(σ0/J)`` stays below ``1/`` this."""
MIN_WINDOW_BORDERS = 6
"""A window holds at least this many filter borders (see :class:`Derivatives`)."""
CHATTER_FRACTION = 1e-3
"""A model with a jump at ``q' = 0`` (``sgn``) chatters there by ``Fs dt / J`` in velocity
on RK4's grid; the step keeps that below this fraction of the largest ``|q'|``."""
START_DEADBAND_FRACTION = 0.01
"""The start's least squares leaves out ``|q'|`` below this fraction of the largest: at
rest ``sgn(q')`` of the measured velocity is noise and pulls ``Fc`` down (on the LuGre
test log 0.109 instead of 0.285 N·m without it, 0.285 with it)."""
_JUMP_AT_ZERO = ("coulomb", "stribeck", "asymmetric", "tanh", "karnopp")


@dataclass(frozen=True, eq=False)
class ClosedLoop:
    """The position loop a log was taken inside, for a closed-loop (DIDIM) fit.

    The simulated axis runs inside :class:`~frictionlab.control.Cascade`,
    ``u = kv (kp (r − θ) − θ') + ki ∫ (kp (r − θ) − θ') dt``, following the log's
    ``reference``; the fit compares the simulated force ``u`` with the measured input.

    Parameters
    ----------
    kp : float
        Position gain, 1/s, ``> 0``.
    kv : float
        Velocity gain in the **recorded input's units** per velocity (EMPS: V·s/m, the
        drive's ``kv``); the fit multiplies it by the log's ``input_gain``, as the input.
    reference : ndarray, shape (n,)
        The loop's position reference at the log's samples, SI (rad or m).
    ki : float
        Integral gain of the velocity controller, recorded input's units per position,
        ``>= 0``; 0 (default) is the P–P cascade.
    """

    kp: float
    kv: float
    reference: NDArray[np.float64] = field(repr=False)
    ki: float = 0.0

    def __post_init__(self) -> None:
        for name, value, low in (("kp", self.kp, "> 0"), ("kv", self.kv, "> 0"),
                                 ("ki", self.ki, ">= 0")):  # fmt: skip
            ok = isinstance(value, int | float) and math.isfinite(value)
            if not ok or not (value > 0 if low == "> 0" else value >= 0):
                raise ParameterError(f"--oe-{name} must be a finite number {low}; got {value!r}")
        ref = np.asarray(self.reference, dtype=float)
        if ref.ndim != 1 or not np.all(np.isfinite(ref)):
            raise ParameterError("--columns: reference= must be a finite 1-D column")
        object.__setattr__(self, "reference", ref)


@dataclass(frozen=True, eq=False)
class OutputErrorFit:
    """One model fitted by output error (:func:`fit_output_error`).

    Attributes
    ----------
    model : str
        Catalogue name (``lugre``).
    parameters : dict
        Name -> :class:`~frictionlab.estimation.pipeline.Estimate`: the model's fitted
        fields, ``offset`` (when fitted) and ``inertia`` (std 0 when given).
    friction : FrictionModel
        The fitted model.
    fit_rms, validation_rms : float
        RMS error on the fitting windows and on the held-out part: of the velocity,
        rad/s or m/s (open loop), or of the force, N·m or N (closed loop).
    fit_percent, validation_percent : float
        The same as a percentage of the RMS of the measured signal there.
    simulations : int
        Simulations the fit took (residuals, Jacobians, the validation).
    velocity, simulated : ndarray, shape (n,)
        The measured signal compared and the simulated one (NaN outside the windows):
        the velocity, or in closed loop the force (input).
    settings : dict
        Step, windows, validation fraction, optimiser's outcome.
    """

    model: str
    parameters: dict[str, Estimate]
    friction: Any
    fit_rms: float
    fit_percent: float
    validation_rms: float
    validation_percent: float
    simulations: int
    velocity: NDArray[np.float64] = field(repr=False)
    simulated: NDArray[np.float64] = field(repr=False)
    settings: dict = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """``{PARAM: {value, std, unit}, ..., "fit": {...}, "validation": {...}, ...}``."""
        out: dict[str, Any] = {name: e.as_dict() for name, e in self.parameters.items()}
        out["fit"] = {"rms": self.fit_rms, "percent": self.fit_percent,
                      "samples": self.settings["fit_samples"]}  # fmt: skip
        out["validation"] = {
            "rms": self.validation_rms,
            "percent": self.validation_percent,
            "samples": self.settings["validation_samples"],
            "fraction": self.settings["validation_fraction"],
        }
        out["simulations"] = self.simulations
        out["settings"] = self.settings
        return out


def parse_models(text: str) -> tuple[str, ...]:
    """``"lugre,dahl"`` or ``"all"`` -> model names, checked against :data:`FITTABLE_MODELS`."""
    names = [s.strip() for s in text.split(",") if s.strip()]
    if names == ["all"]:
        return FITTABLE_MODELS
    unknown = [n for n in names if n not in FITTABLE_MODELS]
    if unknown or not names:
        raise ParameterError(
            f"--fit-model: unknown model(s) {', '.join(unknown) or repr(text)}; allowed: "
            f"{', '.join(FITTABLE_MODELS)} or all"
        )
    return tuple(dict.fromkeys(names))


def integration_step(
    space: ParameterSpace, sample_time: float, max_speed: float, inertia: float
) -> float:
    """RK4 step for fitting ``space``: the log's sample time divided by a whole number.

    The step keeps RK4 stable and accurate for the stiffest parameters the bounds allow:
    ``dt σ0 |q'|max / Fc <= 2.5`` (the bristle relaxation, the engine's own check for
    LuGre), ``dt sqrt(σ0/J) <= 1/2`` (the pre-sliding oscillation), ``dt σ1/J <= 2``.
    A model with a jump at rest (``sgn``) keeps its chatter ``Fs dt / J`` below
    :data:`CHATTER_FRACTION` of the largest speed. Otherwise the sample time.
    """
    upper = space.values(space.bounds[1])
    start = space.values(space.x0)
    J = space.values(space.bounds[0]).get("inertia", inertia)  # the smallest J tried
    rates = []
    if "sigma0" in upper:
        sigma0 = upper["sigma0"]
        Fc = start["Fc"]
        rates.append(sigma0 * max_speed / Fc / RK4_MARGIN)
        rates.append(OSCILLATION_STEPS * math.sqrt(sigma0 / J))
    if "sigma1" in upper:
        rates.append(upper["sigma1"] / J / RK4_MARGIN)
    if space.model in _JUMP_AT_ZERO:
        # Twice the start's level: the Coulomb bounds are wide (a factor 20) and the
        # chatter is an error of the simulation, not its stability.
        levels = ("Fc", "Fs", "Fbrk", "Fc_pos", "Fc_neg")
        level = 2 * max(v for k, v in start.items() if k in levels)
        rates.append(level / (J * CHATTER_FRACTION * max_speed))
    fastest = max(rates, default=0.0)
    k = max(1, math.ceil(sample_time * fastest))
    return sample_time / k


def fit_output_error(
    log: MeasuredLog,
    model: str,
    *,
    derivatives: Derivatives | None = None,
    inertia: float | None = None,
    least_squares: Any = None,
    windows: int = 1,
    validation_fraction: float = DEFAULT_VALIDATION_FRACTION,
    dt: float | None = None,
    jobs: int | None = None,
    loop: ClosedLoop | None = None,
    start: Any = None,
) -> OutputErrorFit:
    """Fit the catalogue friction model ``model`` to ``log`` by output error.

    Parameters
    ----------
    log : MeasuredLog
        With an input column and a position (or a velocity).
    model : str
        One of :data:`~frictionlab.estimation.oe_parameters.FITTABLE_MODELS`.
    derivatives : Derivatives, optional
        The log's velocity (default: :func:`differentiate` with its defaults); the
        simulated signal goes through the same settings.
    inertia : float, optional
        Known ``J``, kg·m² or kg; ``None`` fits it too, from least squares.
    least_squares : LeastSquaresResult, optional
        The start (default: :func:`identify_least_squares` with coulomb, viscous and
        offset, leaving out ``|q'|`` below :data:`START_DEADBAND_FRACTION` of the
        largest); its ``offset`` term, when it has one, is fitted.
    windows : int
        Fitting windows, each simulated from the measured state at its start (>= 1;
        see the module docstring: more for a closed-loop log that drifts).
    validation_fraction : float
        The last part of the log held out, in ``[0.1, 0.5]``.
    dt : float, optional
        RK4 step, s; default :func:`integration_step` (a divisor of the sample time).
    jobs : int, optional
        Worker processes of each batch; default the number of cores.
    loop : ClosedLoop, optional
        The log's position loop: simulate the axis inside it (DIDIM) and fit the
        force; default ``None``, open loop (the input drives the axis, velocity error).
    start : mapping, MapFit, StaticMapFit or MapStart, optional
        The initial point, where given, in place of the least-squares one: a mapping
        parameter name -> value (SI units; a name the model does not fit, or a value
        that is not finite, is refused), or a static map (``estimate-map``; see
        :mod:`frictionlab.estimation.oe_start`) whose entry of ``model``, or of its
        steady-state twin, gives the parameters of the same name: LuGre's steady
        sliding is the Stribeck map, so its ``Fc, Fs, ws, Fv`` (and offset) start
        there; ``sigma0, sigma1`` and what the map lacks start from least squares. The
        values are clipped into the bounds; ``settings["start_from"]`` says which start.

    Returns
    -------
    OutputErrorFit

    Raises
    ------
    ParameterError
        An unknown model, a setting out of range (named with its range), a log too
        short for the windows, a ``start`` value unknown to the model or not finite.
    SimulationError
        A simulation failed at parameters the optimiser tried (the message gives them).

    References
    ----------
    Gautier, M., Janot, A. & Vandanjon, P.-O. (2013), "A new closed-loop output error
    method for parameter identification of robot dynamics", IEEE Trans. Control Systems
    Technology 21(2); Janot, Gautier & Brunot (2019), the EMPS benchmark.
    """
    from scipy.optimize import least_squares as solve

    from frictionlab.estimation.least_squares import ExcitationWarning, identify_least_squares

    if log.input is None:
        raise ParameterError("--columns: input=NAME is required (the drive's input)")
    if not (isinstance(windows, int) and windows >= 1):
        raise ParameterError(f"--oe-windows must be an integer >= 1; got {windows!r}")
    if not (math.isfinite(validation_fraction) and 0.1 <= validation_fraction <= 0.5):
        raise ParameterError(f"--oe-validation must be in [0.1, 0.5]; got {validation_fraction!r}")
    if loop is not None:
        if log.position is None:
            raise ParameterError("--oe-loop cascade needs a position column (the loop's)")
        if loop.reference.size != log.n_samples:
            raise ParameterError(
                f"--columns: reference= has {loop.reference.size} samples, the log "
                f"{log.n_samples}"
            )
    Ts = log.sample_time
    if dt is not None and not (math.isfinite(dt) and 0 < dt <= Ts):
        raise ParameterError(f"--oe-dt must be in (0, Ts = {Ts:g} s]; got {dt!r}")
    if derivatives is None:
        signal = log.position if log.position is not None else log.velocity
        of = "position" if log.position is not None else "velocity"
        derivatives = differentiate(signal, Ts, of=of)
    d = derivatives
    n, b = log.n_samples, d.border
    max_speed = float(np.max(np.abs(d.velocity[b : n - b])))
    if least_squares is None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ExcitationWarning)  # the caller's LS warns
            least_squares = identify_least_squares(
                d.velocity, d.acceleration, log.input, inertia=inertia, border=d.border,
                deadband=START_DEADBAND_FRACTION * max_speed,
            )  # fmt: skip
    ls = least_squares.values
    J = float(inertia) if inertia is not None else float(ls["inertia"])
    if not (math.isfinite(J) and J > 0):
        raise ParameterError(f"least squares found the inertia {J!r}, not > 0; give --inertia")
    n_fit = round((1.0 - validation_fraction) * n)
    min_length = MIN_WINDOW_BORDERS * b
    fit_windows = split_windows(b, n_fit, windows, min_length)
    val_count = max(1, round(windows * validation_fraction / (1.0 - validation_fraction)))
    val_windows = split_windows(n_fit, n - b, val_count, min_length)
    coulomb = ls.get("coulomb")
    if coulomb is None:
        coulomb = 0.5 * (ls.get("coulomb_positive", 0.0) + ls.get("coulomb_negative", 0.0))
    space = parameter_space(
        model, inertia=J, coulomb=coulomb, viscous=ls.get("viscous", 0.0),
        offset=ls.get("offset"), max_speed=max_speed, fit_inertia=inertia is None,
    )  # fmt: skip
    start_values, start_from = resolve_start(start, model, space.names)
    if start_values:
        space = start_at(space, start_values)
    jobs = jobs or os.cpu_count() or 1
    earlier = 0  # simulations of the rounds before the last
    rounds = 0
    while True:
        rounds += 1
        step = dt if dt is not None else integration_step(space, Ts, max_speed, J)
        problem = OutputErrorRuns(log, d, space, J, step, fit_windows, jobs, f"oe-{model}",
                                  loop)  # fmt: skip
        result = solve(
            problem.residuals, space.x0, jac=problem.jacobian, bounds=space.bounds,
            method="trf", x_scale=1.0, max_nfev=MAX_EVALUATIONS, ftol=1e-5, xtol=1e-6,
            gtol=1e-8,
        )  # fmt: skip
        values = space.values(result.x)
        stiff = [c for c in space.coordinates if c.name == "sigma0"]
        on_bound = bool(stiff) and result.x[space.names.index("sigma0")] > stiff[0].upper - 1e-3
        if not on_bound or rounds >= MAX_ROUNDS or dt is not None:
            break
        earlier += problem.simulations
        space = with_start(space, values)
    # The covariance in the internal coordinates, then by the map's Jacobian G.
    residual = result.fun
    m, p = residual.size, result.x.size
    sigma2 = float(residual @ residual) / max(1, m - p)
    A = result.jac
    cov_x = sigma2 * np.linalg.pinv(A.T @ A)
    G = space.jacobian(result.x)
    cov = G @ cov_x @ G.T
    std = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    axis = log.axis
    parameters = {
        name: Estimate(float(values[name]), float(s), unit_of(name, axis))
        for name, s in zip(space.names, std, strict=True)
    }
    if "inertia" not in parameters:
        parameters["inertia"] = Estimate(J, 0.0, axis.inertia)
    # The held-out part, and the whole picture for the figure.
    val_inputs = problem.inputs(val_windows)
    simulated_fit = problem.simulate([result.x])[0]
    simulated_val = problem.simulate([result.x], windows=val_windows, inputs=val_inputs)[0]
    simulations = earlier + problem.simulations
    fit_res = problem.residual_of(simulated_fit)
    val_res = problem.residual_of(simulated_val, val_windows)
    simulated = np.full(n, np.nan)
    fit_ref, val_ref = [], []
    for v, w in [*zip(simulated_fit, fit_windows, strict=True),
                 *zip(simulated_val, val_windows, strict=True)]:  # fmt: skip
        simulated[w.first + b : w.last + 1 - b] = v[b:-b]
    measured = problem.measured
    for w in fit_windows:
        fit_ref.append(measured[w.first + b : w.last + 1 - b])
    for w in val_windows:
        val_ref.append(measured[w.first + b : w.last + 1 - b])
    fit_scale = rms(np.concatenate(fit_ref))
    val_scale = rms(np.concatenate(val_ref))
    settings = {
        "error": "velocity (the simulated position through the log's differentiator)"
        if loop is None
        else "force (the simulated control force u + offset against the log's input)",
        "integrator": "rk4",
        "dt": step,
        "steps_per_sample": round(Ts / step),
        "input": "linear interpolation of the log's input (Sampled reference, OpenLoop)"
        if loop is None
        else "linear interpolation of the log's reference (Sampled reference, Cascade)",
        "loop": None if loop is None else {"controller": "cascade", "kp": loop.kp,
                                           "kv": loop.kv, "ki": loop.ki},  # fmt: skip
        "fit_windows": [[float(log.t[w.first]), float(log.t[w.last])] for w in fit_windows],
        "validation_windows": [
            [float(log.t[w.first]), float(log.t[w.last])] for w in val_windows
        ],  # fmt: skip
        "validation_fraction": validation_fraction,
        "fit_samples": int(fit_res.size),
        "validation_samples": int(val_res.size),
        "fixed": dict(space.fixed),
        "start": space.values(space.x0),
        "start_from": start_from,
        "inertia_fixed": inertia is not None,
        "optimizer": {
            "method": "scipy.optimize.least_squares, trf",
            "status": int(result.status),
            "message": str(result.message),
            "evaluations": int(result.nfev),
            "jacobians": int(result.njev or 0),
            "rounds": rounds,
            "jacobian_step": JACOBIAN_STEP,
        },
    }
    return OutputErrorFit(
        model=model, parameters=parameters, friction=space.friction(values),
        fit_rms=rms(fit_res), fit_percent=100.0 * rms(fit_res) / fit_scale,
        validation_rms=rms(val_res), validation_percent=100.0 * rms(val_res) / val_scale,
        simulations=simulations, velocity=measured, simulated=simulated, settings=settings,
    )  # fmt: skip
