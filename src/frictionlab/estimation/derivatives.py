"""Velocity and acceleration from a sampled position (or acceleration from velocity).

Two methods, both zero-phase (no lag between the derivative and the input it is
regressed on):

``"butterworth"``
    What the EMPS authors do (Janot, Gautier, Brunot 2019, their IDIM-LS script): a
    Butterworth low-pass of order 4, designed for the cut-off ``fc`` (``scipy.signal.butter``,
    −3 dB at ``fc`` for one pass), run forwards and backwards (``scipy.signal.sosfiltfilt``),
    then central differences ``(x[k+1] − x[k−1]) / (2 Ts)`` (``numpy.gradient``; one-sided
    at the two ends), once for the velocity and once more for the acceleration. The
    default design cut-off is a tenth of the sampling rate, the authors' 100 Hz at 1 kHz.
    The pair's amplitude response is the square of one pass's, so the smoothing is
    −3 dB where ``|H|² = 1/√2``: 90 Hz for the default.
``"savgol"``
    Savitzky–Golay (``scipy.signal.savgol_filter`` with ``deriv=1`` and ``deriv=2``): a
    local least-squares polynomial of degree ``polyorder`` over ``window`` samples,
    differentiated analytically. Without a window, the one whose smoothing is −3 dB
    closest to the requested cut-off is chosen (by default to that of the Butterworth
    default: 13 samples for degree 3 at 1 kHz).

The cut-off reported (:attr:`Derivatives.cutoff`, ``cutoff_hz`` in the outputs) is the
−3 dB point of the smoothing each method applies, found on its own frequency response
(``scipy.signal.freqz`` of the Savitzky–Golay FIR ``savgol_coeffs(window, polyorder)``,
``scipy.signal.sosfreqz`` of the Butterworth, squared for the two passes): the first
frequency where the amplitude falls to ``1/√2``, located by a grid and refined by
Brent's method. No rule of thumb is used: Schafer's approximation
(R. W. Schafer, "What is a Savitzky–Golay filter?", IEEE Signal Processing Magazine
28(4), 2011) is made for even degrees and longer windows and puts the 17-point cubic
filter at 95 Hz at 1 kHz, where its response says 63 Hz.

Encoder quantisation is the normal case: a position that moves in steps of one count
has a raw difference quotient of 0 or ±count/Ts; both methods average over the filter's
time scale ``≈ 1/fc`` and so resolve speeds down to about ``count · fc``.

The first and last ``border`` samples hold the filters' start-up transients; the
identification leaves them out (:attr:`Derivatives.border`): ``BORDER_PERIODS`` (5)
periods of the −3 dB point, ``ceil(5 fs / f₋₃dB)`` samples (56 for the default at 1 kHz),
and for Savitzky–Golay at least half the window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError

__all__ = [
    "DIFFERENTIATION_METHODS",
    "Derivatives",
    "butterworth_cutoff",
    "differentiate",
    "savgol_cutoff",
    "savgol_window_for",
]

DIFFERENTIATION_METHODS = ("butterworth", "savgol")
BUTTERWORTH_ORDER = 4
"""Order of the Butterworth low-pass (the EMPS authors' ``nfilt = 4``)."""
DEFAULT_CUTOFF_FRACTION = 0.1
"""Default cut-off as a fraction of the sampling rate (100 Hz at 1 kHz, as for EMPS)."""
BORDER_PERIODS = 5.0
"""Samples left out at each end: this many periods of the −3 dB point (56 at 1 kHz for
the default Butterworth, −3 dB at 90 Hz)."""
HALF_POWER = 1.0 / math.sqrt(2.0)
"""Amplitude at the −3 dB point (half the power)."""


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
        −3 dB point of the smoothing, Hz, from the filter's own frequency response (the
        Nyquist frequency where the response never falls to ``1/√2`` below it).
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


def _first_half_power(grid, amplitude, nyquist: float) -> float:
    """First frequency in ``(0, nyquist)`` where a filter's amplitude falls to ``1/√2``, Hz.

    ``grid()`` gives frequencies from 0 up (Hz) and the amplitude there (one FFT);
    ``amplitude(f)`` the amplitude at one frequency. The first grid point below ``1/√2``
    brackets the crossing with the one before it, and Brent's method refines it to 1e-9
    of the Nyquist frequency. A response that stays at or above ``1/√2`` up to the
    Nyquist frequency gives the Nyquist frequency.
    """
    from scipy.optimize import brentq

    f, magnitude = grid()
    below = np.flatnonzero(magnitude < HALF_POWER)
    if below.size == 0:
        return nyquist
    k = max(1, int(below[0]))  # both filters pass DC with gain 1: the crossing is above it
    return float(brentq(lambda x: amplitude(x) - HALF_POWER, f[k - 1], f[k], xtol=1e-9 * nyquist))


def savgol_cutoff(window: int, polyorder: int, sample_time: float) -> float:
    """−3 dB point of the Savitzky–Golay smoothing of ``window`` samples and degree
    ``polyorder``, Hz, from its frequency response (see module docs).

    Parameters
    ----------
    window : int
        Odd, greater than ``polyorder``.
    polyorder : int
    sample_time : float
        Ts, s.

    Returns
    -------
    float
        Hz; the Nyquist frequency ``1/(2 Ts)`` where the filter passes everything
        (``window = polyorder + 1`` or ``+ 2``: the polynomial interpolates).

    Examples
    --------
    >>> from frictionlab.estimation import savgol_cutoff
    >>> round(savgol_cutoff(17, 3, 1e-3), 1)
    63.1
    """
    from scipy import signal as sps

    fs = 1.0 / sample_time
    h = sps.savgol_coeffs(window, polyorder)
    return _first_half_power(
        lambda: _magnitude(sps.freqz(h, worN=max(1024, 32 * window), fs=fs)),
        lambda x: float(np.abs(sps.freqz(h, worN=[x], fs=fs)[1][0])),
        0.5 * fs,
    )


def _magnitude(response: tuple) -> tuple:
    f, h = response
    return f, np.abs(h)


def butterworth_cutoff(cutoff: float, sample_time: float, order: int = BUTTERWORTH_ORDER) -> float:
    """−3 dB point of the Butterworth of design cut-off ``cutoff`` (Hz) run forwards and
    backwards (amplitude ``|H|²``), Hz, from its frequency response.

    Examples
    --------
    >>> from frictionlab.estimation import butterworth_cutoff
    >>> round(butterworth_cutoff(100.0, 1e-3), 1)
    90.1
    """
    from scipy import signal as sps

    fs = 1.0 / sample_time
    sos = sps.butter(order, cutoff, btype="low", output="sos", fs=fs)

    def grid():
        f, h = sps.sosfreqz(sos, worN=4096, fs=fs)
        return f, np.abs(h) ** 2

    return _first_half_power(
        grid, lambda x: float(np.abs(sps.sosfreqz(sos, worN=[x], fs=fs)[1][0]) ** 2), 0.5 * fs
    )


def savgol_window_for(
    cutoff: float, sample_time: float, polyorder: int, longest: int | None = None
) -> int:
    """Odd window whose Savitzky–Golay smoothing is −3 dB closest to ``cutoff`` (Hz).

    The −3 dB point (:func:`savgol_cutoff`) falls as the window grows; the two windows
    that bracket ``cutoff`` are found by doubling and bisection, and the closer one (by
    the ratio of the frequencies) is returned.

    Parameters
    ----------
    cutoff : float
        Hz, > 0.
    sample_time : float
        Ts, s.
    polyorder : int
    longest : int, optional
        Longest window allowed (the log's length); a cut-off that needs a longer one is
        refused.

    Raises
    ------
    ParameterError
        Even the longest window is −3 dB above ``cutoff``.

    Examples
    --------
    >>> from frictionlab.estimation import savgol_window_for
    >>> savgol_window_for(63.1, 1e-3, 3)
    17
    """
    smallest = polyorder + 1 if polyorder % 2 == 0 else polyorder + 2  # odd, > polyorder
    if savgol_cutoff(smallest, polyorder, sample_time) <= cutoff:
        return smallest
    cap = None if longest is None else longest - 1 + longest % 2  # odd
    low, high = smallest, 2 * smallest + 1  # low: -3 dB above the target; high: ...
    while savgol_cutoff(high, polyorder, sample_time) > cutoff:  # ... at or below it
        if cap is not None and high >= cap:
            raise ParameterError(
                f"--cutoff {cutoff:.6g} Hz needs a Savitzky–Golay window longer than the log "
                f"({longest} samples; {cap} samples are -3 dB at "
                f"{savgol_cutoff(cap, polyorder, sample_time):.4g} Hz); raise --cutoff"
            )
        low, high = high, 2 * high + 1
        if cap is not None:
            high = min(high, cap)
    while high - low > 2:
        mid = (low + high) // 2
        mid += 1 - mid % 2  # odd
        if savgol_cutoff(mid, polyorder, sample_time) > cutoff:
            low = mid
        else:
            high = mid
    above = savgol_cutoff(low, polyorder, sample_time) / cutoff
    below = cutoff / savgol_cutoff(high, polyorder, sample_time)
    return low if above < below else high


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
        Hz, in ``(0, 1/(2 Ts))``. Butterworth: the design cut-off of each pass (default
        ``0.1/Ts``; the pair is −3 dB a little below it, at 0.90 of it for order 4).
        Savitzky–Golay without ``window``: the −3 dB point the window is chosen for
        (default: that of the Butterworth default, ``0.0901/Ts``).
    window : int, optional
        Savitzky–Golay window, odd, ``> polyorder``, at most the number of samples; not
        together with ``cutoff`` (the window sets the cut-off).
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
    if method == "savgol" and window is not None and cutoff is not None:
        raise ParameterError(
            "--cutoff and --window: give one of them; the Savitzky–Golay window sets the "
            "cut-off"
        )
    if cutoff is None and not (method == "savgol" and window is not None):
        cutoff = DEFAULT_CUTOFF_FRACTION / sample_time
        if method == "savgol":  # the same smoothing as the Butterworth default
            cutoff = butterworth_cutoff(cutoff, sample_time)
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
        used_cutoff = butterworth_cutoff(float(cutoff), sample_time)
        settings = {
            "method": method,
            "cutoff_hz": used_cutoff,
            "design_cutoff_hz": float(cutoff),
            "order": BUTTERWORTH_ORDER,
            "zero_phase": "sosfiltfilt",
            "derivative": "central differences",
        }
    else:
        if not (isinstance(polyorder, int) and 2 <= polyorder <= 6):
            raise ParameterError(f"--polyorder must be an integer in [2, 6]; got {polyorder!r}")
        if window is None:
            window = savgol_window_for(cutoff, sample_time, polyorder, longest=n)
        if not (isinstance(window, int) and window % 2 == 1 and polyorder < window):
            raise ParameterError(
                f"--window must be an odd integer greater than --polyorder {polyorder}; "
                f"got {window!r}"
            )
        if window > n:
            raise ParameterError(f"--window {window} is longer than the log ({n} samples)")
        used_cutoff = savgol_cutoff(window, polyorder, sample_time)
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
