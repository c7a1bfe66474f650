"""Velocity and acceleration from a sampled position (or acceleration from velocity).

Two methods, both zero-phase (no lag between the derivative and the input it is
regressed on):

``"butterworth"``
    What the EMPS authors do (Janot, Gautier, Brunot 2019, their IDIM-LS script): a
    Butterworth low-pass of order 4, run forwards and backwards
    (``scipy.signal.sosfiltfilt``; the amplitude response is the square of the
    filter's, so the −3 dB point of the pair is a little below the cut-off), then
    central differences ``(x[k+1] − x[k−1]) / (2 Ts)`` (``numpy.gradient``; one-sided
    at the two ends), once for the velocity and once more for the acceleration. The
    default cut-off is a tenth of the sampling rate, the authors' 100 Hz at 1 kHz.
``"savgol"``
    Savitzky–Golay (``scipy.signal.savgol_filter`` with ``deriv=1`` and ``deriv=2``): a
    local least-squares polynomial of degree ``polyorder`` over ``window`` samples,
    differentiated analytically. The default window gives the same cut-off as the
    Butterworth default by Schafer's rule ``fc / (fs/2) ≈ (N + 1) / (3.2 M − 4.6)``
    for a window ``2M + 1`` and degree ``N`` (R. W. Schafer, "What is a Savitzky–Golay
    filter?", IEEE Signal Processing Magazine 28(4), 2011): 17 samples for ``N = 3``.

Encoder quantisation is the normal case: a position that moves in steps of one count
has a raw difference quotient of 0 or ±count/Ts; both methods average over the filter's
time scale ``≈ 1/fc`` and so resolve speeds down to about ``count · fc``.

The first and last ``border`` samples hold the filters' start-up transients; the
identification leaves them out (:attr:`Derivatives.border`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError

__all__ = ["DIFFERENTIATION_METHODS", "Derivatives", "differentiate", "savgol_window_for"]

DIFFERENTIATION_METHODS = ("butterworth", "savgol")
BUTTERWORTH_ORDER = 4
"""Order of the Butterworth low-pass (the EMPS authors' ``nfilt = 4``)."""
DEFAULT_CUTOFF_FRACTION = 0.1
"""Default cut-off as a fraction of the sampling rate (100 Hz at 1 kHz, as for EMPS)."""
BORDER_PERIODS = 5.0
"""Samples left out at each end: this many periods of the cut-off (50 at 1 kHz/100 Hz)."""


@dataclass(frozen=True, eq=False)
class Derivatives:
    """Smoothed signal, first and second derivatives of a uniformly sampled signal.

    Attributes
    ----------
    velocity : ndarray, shape (n,)
        First derivative of the position (or the smoothed velocity when the log held
        velocity).
    acceleration : ndarray, shape (n,)
    method : str
        ``"butterworth"`` or ``"savgol"``.
    cutoff : float
        Cut-off frequency, Hz (for Savitzky–Golay: Schafer's estimate for the window).
    border : int
        Samples at each end that hold filter transients.
    settings : dict
        Everything that determines the result, for the outputs (method, cut-off, order or
        window and degree, border, what was differentiated).
    """

    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    method: str
    cutoff: float
    border: int
    settings: dict = field(default_factory=dict)


def savgol_window_for(cutoff: float, sample_time: float, polyorder: int) -> int:
    """Odd window length whose cut-off is ``cutoff`` by Schafer's rule (see module docs)."""
    ratio = cutoff * 2.0 * sample_time  # fc / (fs/2)
    half = ((polyorder + 1) / ratio + 4.6) / 3.2
    smallest = polyorder + 1 if polyorder % 2 == 0 else polyorder + 2  # odd, > polyorder
    return max(smallest, 2 * round(half) + 1)


def _savgol_cutoff(window: int, polyorder: int, sample_time: float) -> float:
    # Schafer's rule holds for windows well above the degree; below its range (a
    # denominator <= N + 1) the filter passes nearly everything: the Nyquist frequency.
    denominator = 3.2 * (window - 1) / 2 - 4.6
    ratio = (polyorder + 1) / denominator if denominator > polyorder + 1 else 1.0
    return ratio / (2.0 * sample_time)


def differentiate(
    signal: NDArray[np.float64],
    sample_time: float,
    *,
    of: str = "position",
    method: str = "butterworth",
    cutoff: float | None = None,
    window: int | None = None,
    polyorder: int = 3,
) -> Derivatives:
    """Velocity and acceleration of a sampled position (or acceleration of a velocity).

    Parameters
    ----------
    signal : ndarray, shape (n,)
        Position (rad or m) or velocity (rad/s or m/s), uniformly sampled.
    sample_time : float
        Ts, s, finite and > 0.
    of : {"position", "velocity"}
        What ``signal`` is. For a velocity, the returned velocity is the signal
        smoothed by the same filter and the acceleration its derivative.
    method : {"butterworth", "savgol"}
    cutoff : float, optional
        Butterworth cut-off, Hz, in ``(0, 1/(2 Ts))``; default ``0.1/Ts``. With
        ``method="savgol"`` and no ``window``, the window is chosen for this cut-off.
    window : int, optional
        Savitzky–Golay window, odd, ``> polyorder``, at most the number of samples.
    polyorder : int, optional
        Savitzky–Golay degree, 2 to 6 (at least 2 for an acceleration); default 3.

    Returns
    -------
    Derivatives

    Raises
    ------
    ParameterError
        Unknown method, an out-of-range sample time, cut-off, window or degree, or too
        few samples for the filter (each message gives the limit).
    """
    from scipy import signal as sps

    if method not in DIFFERENTIATION_METHODS:
        raise ParameterError(
            f"--differentiation: unknown method {method!r}; allowed: "
            f"{', '.join(DIFFERENTIATION_METHODS)}"
        )
    if of not in ("position", "velocity"):
        raise ParameterError(f"of must be 'position' or 'velocity'; got {of!r}")
    if not (math.isfinite(sample_time) and sample_time > 0):
        raise ParameterError(f"sample time must be a finite number > 0 s; got {sample_time!r}")
    nyquist = 0.5 / sample_time
    x = np.asarray(signal, dtype=np.float64)
    n = x.size
    if cutoff is None and not (method == "savgol" and window is not None):
        cutoff = DEFAULT_CUTOFF_FRACTION / sample_time
    if cutoff is not None and not (math.isfinite(cutoff) and 0 < cutoff < nyquist):
        raise ParameterError(
            f"--cutoff must be in (0, {nyquist:.6g}) Hz, below the Nyquist frequency of the "
            f"sample time {sample_time:.6g} s; got {cutoff!r}"
        )
    if method == "butterworth":
        sos = sps.butter(BUTTERWORTH_ORDER, cutoff, btype="low", output="sos", fs=1.0 / sample_time)
        padlen = 3 * (2 * len(sos) + 1)
        if n <= padlen:
            raise ParameterError(
                f"too few samples for the Butterworth filter: {n}; at least {padlen + 1}"
            )
        smooth = sps.sosfiltfilt(sos, x)
        if of == "position":
            first = np.gradient(smooth, sample_time)
            del smooth
        else:
            first = smooth
        second = np.gradient(first, sample_time)
        settings = {
            "method": method,
            "cutoff_hz": float(cutoff),
            "order": BUTTERWORTH_ORDER,
            "zero_phase": "sosfiltfilt",
            "derivative": "central differences",
        }
        used_cutoff = float(cutoff)
    else:
        if not (isinstance(polyorder, int) and 2 <= polyorder <= 6):
            raise ParameterError(f"--polyorder must be an integer in [2, 6]; got {polyorder!r}")
        if window is None:
            window = savgol_window_for(cutoff, sample_time, polyorder)
        if not (isinstance(window, int) and window % 2 == 1 and polyorder < window):
            raise ParameterError(
                f"--window must be an odd integer greater than --polyorder {polyorder}; "
                f"got {window!r}"
            )
        if window > n:
            raise ParameterError(f"--window {window} is longer than the log ({n} samples)")
        used_cutoff = _savgol_cutoff(window, polyorder, sample_time)
        if of == "position":
            first = sps.savgol_filter(x, window, polyorder, deriv=1, delta=sample_time)
            second = sps.savgol_filter(x, window, polyorder, deriv=2, delta=sample_time)
        else:
            first = sps.savgol_filter(x, window, polyorder, deriv=0)
            second = sps.savgol_filter(x, window, polyorder, deriv=1, delta=sample_time)
        settings = {
            "method": method,
            "window": int(window),
            "polyorder": int(polyorder),
            "cutoff_hz": used_cutoff,
        }
    settings["differentiated"] = of
    border = max(1, math.ceil(BORDER_PERIODS / (used_cutoff * sample_time)))
    if method == "savgol":
        border = max(border, window // 2)
    settings["border_samples"] = border
    return Derivatives(first, second, method, used_cutoff, border, settings)
