"""Friction from a measured log: derivatives, least squares, the observers, side by side.

:func:`estimate_friction` is what ``frictionlab estimate`` runs:

1. velocity and acceleration from the log (:func:`differentiate`, Butterworth by default);
2. inverse-model least squares (:func:`identify_least_squares`) with parallel
   decimation, ``J`` fixed when given;
3. each requested streaming observer over the whole log, at the log's sample time, with
   ``J`` the given inertia or the least-squares one and gains from
   :func:`frictionlab.estimation.offline.default_gains`;
4. for every method the relative force reconstruction error
   ``‖u − û‖ / ‖u‖`` with ``û = J q'' + F̂(q')`` and ``F̂`` its final model, on the
   samples free of filter transients;
5. each catalogue model of ``fit_models`` fitted by output error
   (:func:`frictionlab.estimation.output_error.fit_output_error`): the axis simulated
   with the log's input, its velocity error minimised, and ranked by the error on the
   held-out end of the log.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError
from frictionlab.estimation.derivatives import Derivatives, differentiate
from frictionlab.estimation.least_squares import (
    LeastSquaresResult,
    check_terms,
    identify_least_squares,
    relative_rms,
)
from frictionlab.estimation.offline import (
    OBSERVER_KEYS,
    OBSERVERS,
    ObserverGains,
    ObserverRun,
    default_gains,
    run_observer,
)
from frictionlab.io.logs import MeasuredLog

__all__ = ["MAX_SERIES_POINTS", "MIN_SAMPLES", "Estimate", "FrictionEstimate", "estimate_friction"]

MAX_SERIES_POINTS = 50_000
"""The estimates over time are kept at most this often (every ``stride``-th sample)."""
MIN_SAMPLES = 100
"""Fewest samples :func:`estimate_friction` accepts (filter padding, then the fit)."""
MAX_MAGNITUDE = 1e100
"""Largest ``|value|`` (SI units) of a log's signals, their derivatives and ``J q''``
that the estimation computes with: their squares, summed over a log, stay far inside
float64's range (1.8e308); no axis moves or pushes that much."""


@dataclass(frozen=True)
class Estimate:
    """One estimated quantity: ``value``, ``std`` (``None``: not determined), ``unit``."""

    value: float
    std: float | None
    unit: str

    def as_dict(self) -> dict[str, Any]:
        return {"value": self.value, "std": self.std, "unit": self.unit}


@dataclass(frozen=True, eq=False)
class FrictionEstimate:
    """Everything :func:`estimate_friction` found.

    Attributes
    ----------
    log : MeasuredLog
    derivatives : Derivatives
    least_squares : LeastSquaresResult
    observers : dict
        Observer name -> :class:`~frictionlab.estimation.offline.ObserverRun`.
    inertia : float
        The ``J`` the observers used (given, or identified).
    gains : ObserverGains
    errors : dict
        Method key -> relative force reconstruction error of its final model.
    stride : int
        The estimates over time are every ``stride``-th sample.
    window : slice
        Samples used for fitting and errors (the filters' transients left out).
    warnings : tuple of str
    settings : dict
    output_error : dict
        Model name -> :class:`~frictionlab.estimation.output_error.OutputErrorFit`,
        best first (smallest validation error); empty unless ``fit_models`` was given.
    """

    log: MeasuredLog
    derivatives: Derivatives
    least_squares: LeastSquaresResult
    observers: dict[str, ObserverRun]
    inertia: float
    gains: ObserverGains
    errors: dict[str, float]
    stride: int
    window: slice
    warnings: tuple[str, ...] = ()
    settings: dict = field(default_factory=dict)
    output_error: dict[str, Any] = field(default_factory=dict)

    @property
    def estimates(self) -> dict[str, dict[str, Estimate]]:
        """Method key (``least_squares``, ``adaptive``, ...) -> term -> :class:`Estimate`."""
        axis = self.log.axis
        ls = self.least_squares
        out = {
            "least_squares": {
                term: Estimate(ls.values[term], _finite_or_none(ls.std[term]), axis.unit(term))
                for term in ls.values
            }
        }
        for name, run in self.observers.items():
            out[OBSERVER_KEYS[name]] = {
                term: Estimate(run.values[term], run.spread[term], axis.unit(term))
                for term in run.values
            }
        return out

    def series(self) -> dict[str, tuple[NDArray[np.float64], str]]:
        """Name -> (values every ``stride``-th sample, unit): time, motion, input, estimates."""
        axis, s = self.log.axis, self.stride
        out = {"t": (self.log.t[::s], "s")}
        if self.log.position is not None:
            out["position"] = (self.log.position[::s], axis.position)
        out["velocity"] = (self.derivatives.velocity[::s], axis.velocity)
        out["acceleration"] = (self.derivatives.acceleration[::s], axis.acceleration)
        out["input"] = (self.log.input[::s], axis.force)
        for name, run in self.observers.items():
            key = OBSERVER_KEYS[name]
            for term, values in run.series.items():
                unit = axis.force if term == "F_hat" else axis.unit(term)
                out[f"{key}_{term}"] = (values, unit)
        for model, fit in self.output_error.items():
            if fit.settings.get("loop") is None:
                out[f"output_error_{model}_velocity"] = (fit.simulated[::s], axis.velocity)
            else:  # closed loop: the simulated drive force
                out[f"output_error_{model}_input"] = (fit.simulated[::s], axis.force)
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-able summary: the log, units, one object per method, diagnostics, settings."""
        log, axis = self.log, self.log.axis
        out: dict[str, Any] = {
            "log": {
                "file": str(log.path),
                "samples": log.n_samples,
                "sample_time_s": log.sample_time,
                "duration_s": float(log.t[-1] - log.t[0]),
                "axis": axis.kind,
                "columns": dict(log.columns),
                "input_gain": log.input_gain,
                "repairs": list(log.repairs),
                "units_read": dict(log.units),
                "metadata": dict(log.metadata),
            },
            "units": {
                "inertia": axis.inertia,
                "coulomb": axis.force,
                "coulomb_positive": axis.force,
                "coulomb_negative": axis.force,
                "viscous": axis.viscous,
                "offset": axis.force,
                "position": axis.position,
                "velocity": axis.velocity,
                "force": axis.force,
            },
        }
        for method, terms in self.estimates.items():
            out[method] = {term: e.as_dict() for term, e in terms.items()}
        ls = self.least_squares
        out["diagnostics"] = {
            "least_squares": {
                "condition_number": _finite_or_none(ls.condition_number),
                "relative_error_decimated": _finite_or_none(ls.relative_error),
                "residual_std": ls.residual_std,
                "rows": ls.samples,
                "force_reconstruction_error": self.errors["least_squares"],
            },
            **{
                OBSERVER_KEYS[name]: {
                    "force_reconstruction_error": self.errors[OBSERVER_KEYS[name]],
                    "force_reconstruction_error_online": run.online_error,
                    "final": run.final,
                }
                for name, run in self.observers.items()
            },
        }
        if self.output_error:
            out["output_error"] = {m: fit.to_dict() for m, fit in self.output_error.items()}
            out["output_error_ranking"] = [
                {"model": m, "validation_percent": fit.validation_percent,
                 "fit_percent": fit.fit_percent}  # fmt: skip
                for m, fit in self.output_error.items()
            ]
        out["warnings"] = list(self.warnings)
        out["settings"] = self.settings
        return out


def _check_identifiable(log: MeasuredLog, of: str, signal: NDArray[np.float64]) -> None:
    """Refuse a log from which nothing can be identified: one that does not move, has no
    input, or holds values too large to compute with; each reason named."""
    column = log.columns.get(of, of)  # a MeasuredLog built by hand may lack the names
    source = log.columns.get("input", "input")
    unit = getattr(log.axis, of)
    _check_magnitude(_peak(signal), f"column {column!r} ({of})", unit)
    _check_magnitude(
        _peak(log.input), f"column {source!r} (input × gain)", log.axis.force
    )
    if of == "position" and float(np.ptp(signal)) == 0.0:
        raise ParameterError(
            f"{log.path.name}: the position (column {column!r}) never changes (it is "
            f"{float(signal[0]):.6g} {unit} in all {log.n_samples} samples): a log without "
            "motion determines neither J nor any friction term; record one that moves"
        )
    if of == "velocity" and not np.any(signal):
        raise ParameterError(
            f"{log.path.name}: the velocity (column {column!r}) is 0 in all "
            f"{log.n_samples} samples: a log without motion determines neither J nor any "
            "friction term; record one that moves"
        )
    if not np.any(log.input):
        raise ParameterError(
            f"{log.path.name}: the input (column {source!r}) is 0 in all "
            f"{log.n_samples} samples: nothing drives the axis, so there is no force to "
            "identify friction from"
        )


def _peak(values: NDArray[np.float64]) -> float:
    return float(np.max(np.abs(values))) if values.size else 0.0


def _check_magnitude(peak: float, what: str, unit: str) -> None:
    """Refuse a peak ``|value|`` beyond :data:`MAX_MAGNITUDE` (or NaN), naming ``what``."""
    if not peak <= MAX_MAGNITUDE:  # also NaN: an overflow on the way
        shown = f"{peak:.3g} {unit}" if math.isfinite(peak) else "beyond float64's range"
        raise ParameterError(
            f"{what} reaches {shown}; the estimation computes with values up to "
            f"{MAX_MAGNITUDE:g} (SI units), beyond which their squares overflow: is the log "
            "in SI units (--input-gain, --axis), and the inertia in kg·m² or kg?"
        )


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def estimate_friction(
    log: MeasuredLog,
    *,
    inertia: float | None = None,
    terms: tuple[str, ...] = ("coulomb", "viscous", "offset"),
    observers: tuple[str, ...] = OBSERVERS,
    method: str = "butterworth",
    cutoff: float | None = None,
    window: int | None = None,
    polyorder: int = 3,
    decimation: int | None = None,
    deadband: float = 0.0,
    settling_time: float | None = None,
    K: float | None = None,
    L: float | None = None,
    gamma: dict[str, float] | None = None,
    fp_k: float | None = None,
    fp_mu: float = 1.0,
    tail_fraction: float = 0.2,
    fit_models: tuple[str, ...] = (),
    oe_windows: int = 1,
    oe_validation: float = 0.25,
    oe_dt: float | None = None,
    jobs: int | None = None,
    oe_loop: Any = None,
    oe_start: Any = None,
) -> FrictionEstimate:
    """Identify the friction of a measured log by least squares and by the observers.

    Parameters
    ----------
    log : MeasuredLog
        With an ``input`` column, and a position or a velocity.
    inertia : float, optional
        Known ``J`` (kg·m² or kg); ``None`` identifies it by least squares.
    terms : tuple of str
        Friction terms of least squares and the multi-parameter observer.
    observers : tuple of str
        From :data:`OBSERVERS`; may be empty.
    method, cutoff, window, polyorder
        Differentiation (:func:`differentiate`).
    decimation : int, optional
        Least-squares parallel decimation; default ``round(fs / fc)`` with ``fc`` the
        Butterworth's design cut-off (10 at 1 kHz and 100 Hz, the EMPS authors' factor)
        or the Savitzky–Golay filter's −3 dB point.
    deadband : float
        Least squares leaves out rows with ``|q'|`` at most this.
    settling_time, K, L, gamma, fp_k, fp_mu
        Observer gains (:func:`default_gains`).
    tail_fraction : float
        In ``(0, 1)``: the observers are summarised over this last part of the log.
    fit_models : tuple of str
        Catalogue models to fit by output error (``FITTABLE_MODELS`` of
        :mod:`frictionlab.estimation.oe_parameters`); none by default.
    oe_windows, oe_validation, oe_dt, jobs
        The output-error fit's windows, held-out fraction, RK4 step and worker
        processes (:func:`~frictionlab.estimation.output_error.fit_output_error`).
    oe_loop : ClosedLoop, optional
        The position loop the log was taken inside: output error in closed loop
        (DIDIM, the force fitted); default open loop.
    oe_start : MapStart, StaticMapFit or mapping, optional
        Where each output-error fit starts (``start=`` of ``fit_output_error``: a
        static map gives each model its entry or its steady-state twin's); default
        least squares.

    Returns
    -------
    FrictionEstimate

    Raises
    ------
    ParameterError
        No input column, too few samples, an out-of-range setting (each message names
        it and its range), or gains an observer's discretisation refuses; a log that
        cannot identify anything: a position that never changes, a velocity or an input
        that is zero throughout, an inertia least squares cannot determine, or values
        (signals, derivatives, ``J q''``) beyond :data:`MAX_MAGNITUDE`.
    SimulationError
        An output-error simulation failed (the message names the parameters).
    """
    if log.input is None:
        raise ParameterError("--columns: input=NAME is required (the drive's input)")
    if log.n_samples < MIN_SAMPLES:
        raise ParameterError(
            f"too few samples: {log.n_samples}; estimation needs at least {MIN_SAMPLES}"
        )
    if not (math.isfinite(tail_fraction) and 0 < tail_fraction < 1):
        raise ParameterError(f"tail fraction must be in (0, 1); got {tail_fraction!r}")
    terms = check_terms(terms)
    if fit_models:
        from frictionlab.estimation.output_error import parse_models

        fit_models = parse_models(",".join(fit_models))
    unknown = [o for o in observers if o not in OBSERVERS]
    if unknown:
        raise ParameterError(
            f"--observers: unknown observer(s) {', '.join(unknown)}; "
            f"allowed: {', '.join(OBSERVERS)}"
        )
    Ts = log.sample_time
    of = "position" if log.position is not None else "velocity"
    signal = log.position if log.position is not None else log.velocity
    _check_identifiable(log, of, signal)
    d = differentiate(signal, Ts, of=of, method=method, cutoff=cutoff, window=window,
                      polyorder=polyorder)  # fmt: skip
    axis = log.axis
    _check_magnitude(_peak(d.velocity), "the velocity q'", axis.velocity)
    peak_acceleration = _peak(d.acceleration)
    _check_magnitude(peak_acceleration, "the acceleration q''", axis.acceleration)
    if inertia is not None and math.isfinite(inertia) and inertia > 0:
        # A product of Python floats: inf, not a numpy overflow warning.
        _check_magnitude(inertia * peak_acceleration, f"--inertia {inertia:g}: J·q''", axis.force)
    if decimation is None:
        # fs / fc: the Butterworth's design cut-off (10 at 1 kHz, the EMPS authors'
        # factor), the Savitzky-Golay filter's -3 dB point.
        fc = d.settings.get("design_cutoff_hz", d.cutoff)
        decimation = max(1, round(1.0 / (fc * Ts)))
    n = log.n_samples
    if 2 * d.border >= n - MIN_SAMPLES // 2:
        raise ParameterError(
            f"too few samples: {n}; the filters' transients take {d.border} at each end "
            f"(raise --cutoff or give a longer log)"
        )
    used = slice(d.border, n - d.border)
    ls = identify_least_squares(
        d.velocity, d.acceleration, log.input, terms=terms, inertia=inertia,
        decimation=decimation, border=d.border, deadband=deadband,
    )  # fmt: skip
    J = ls.values["inertia"]
    if not ls.inertia_fixed and not math.isfinite(ls.std["inertia"]):
        raise ParameterError(
            "least squares cannot determine the inertia from this log: its acceleration "
            "q'' is zero or a combination of the friction terms' regressors (condition "
            f"number {ls.condition_number:.3g}); give --inertia"
        )
    if not (math.isfinite(J) and J > 0):
        raise ParameterError(
            f"least squares found the inertia {J!r}, not > 0: the log does not determine it; "
            "give --inertia"
        )
    _check_magnitude(J * peak_acceleration, f"J·q'' with the identified J = {J:.3g}", axis.force)
    duration = float(log.t[-1] - log.t[0])
    gains = default_gains(duration, d.velocity, terms, settling_time=settling_time, K=K, L=L,
                          gamma=gamma, fp_k=fp_k, fp_mu=fp_mu)  # fmt: skip
    stride = max(1, math.ceil(n / MAX_SERIES_POINTS))
    u_used, v_used = log.input[used], d.velocity[used]
    measured = u_used - J * d.acceleration[used]  # the friction force the log shows
    runs = {}
    for name in observers:
        runs[name] = run_observer(
            name, d.velocity, log.input, Ts, J, gains, terms=terms,
            window=used, stride=stride, tail_fraction=tail_fraction, measured_friction=measured,
        )  # fmt: skip
    # û = J q'' + F̂(q') of each method's final model; with the least-squares J for the
    # observers (they were given it), so u − û = measured − F̂.
    errors = {"least_squares": relative_rms(measured - ls.friction(v_used), u_used)}
    for name, run in runs.items():
        errors[OBSERVER_KEYS[name]] = relative_rms(measured - run.friction(v_used), u_used)
    del measured
    fits = {}
    if fit_models:
        from frictionlab.estimation.output_error import fit_output_error

        for model in fit_models:
            fits[model] = fit_output_error(
                log, model, derivatives=d, inertia=inertia, windows=oe_windows,
                validation_fraction=oe_validation, dt=oe_dt, jobs=jobs, loop=oe_loop,
                start=oe_start,
            )  # fmt: skip
        fits = dict(sorted(fits.items(), key=lambda item: item[1].validation_percent))
    settings = {
        "differentiation": dict(d.settings),
        "least_squares": {
            "terms": list(terms),
            "inertia_fixed": ls.inertia_fixed,
            "decimation": decimation,
            "decimation_filter": "Chebyshev I, order 8, 0.05 dB, at 0.8 of the new Nyquist, "
            "zero phase",
            "border_samples": d.border,
            "deadband": deadband,
        },
        "observers": {
            "names": [OBSERVER_KEYS[o] for o in observers],
            "J": J,
            "J_source": "given (--inertia)" if inertia is not None else "least squares",
            "tail_fraction": tail_fraction,
            "gains": gains.as_dict(),
        },
        "series_stride": stride,
    }
    return FrictionEstimate(
        log=log, derivatives=d, least_squares=ls, observers=runs, inertia=J, gains=gains,
        errors=errors, stride=stride, window=used, warnings=ls.warnings, settings=settings,
        output_error=fits,
    )  # fmt: skip
