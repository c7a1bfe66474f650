"""Inverse-model least squares: the batch identification baseline (IDIM-LS).

The inverse dynamic model of the axis, linear in its parameters,

    u = J q'' + Fv q' + Fc sgn(q') + offset,

optionally with a Coulomb level per direction, ``Fc+ [q' > 0] − Fc− [q' < 0]`` in place
of ``Fc sgn(q')``, is solved for the parameters by ordinary least squares over the
samples of a log, as the EMPS authors do (Janot, Gautier, Brunot 2019; M. Gautier,
"Dynamic identification of robots with power model", ICRA 1997, for the "parallel
decimation"): every column of the observation matrix and the measured input are
low-pass filtered and decimated alike (Chebyshev type I of order 8 at 0.8 of the new
Nyquist frequency, run forwards and backwards, as MATLAB's ``decimate``), which
removes the high-frequency content that the model does not explain without shifting
the samples in time. A fixed ``J`` moves ``J q''`` to the left-hand side.

The standard deviation of each parameter is ``σ sqrt(diag((XᵀX)⁻¹))`` with the residual
variance ``σ² = ‖e‖² / (m − p)`` (m samples, p parameters): the textbook value, which
assumes independent residuals and so is optimistic for filtered data; the EMPS authors
report the same quantity. The condition number is that of the (decimated) observation
matrix, as theirs.

Sign convention: ``sgn(0) = 0``; ``coulomb_negative`` is the magnitude of the Coulomb
level for negative speeds (friction ``−Fc−`` there), so both levels are positive on a
dissipative axis.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError
from frictionlab.errors import FrictionLabWarning
from frictionlab.observers.regressor import REGRESSOR_TERMS

__all__ = [
    "FRICTION_TERMS",
    "ExcitationWarning",
    "LeastSquaresResult",
    "friction_model",
    "friction_regressor",
    "identify_least_squares",
    "relative_rms",
]

FRICTION_TERMS = REGRESSOR_TERMS
"""Friction terms of the models: the observers' regressor terms, the same names and order."""

ONE_DIRECTION_FRACTION = 0.01
"""A direction with fewer than this fraction of the moving samples is "not moved"."""
SINGLE_SPEED_SPREAD = 0.05
"""Relative spread ``std|v| / mean|v|`` below which the log has "a single speed"."""
INDEPENDENCE_FLOOR = 0.01
"""A scaled column whose part independent of the others is below this is "not excited"."""


class ExcitationWarning(FrictionLabWarning):
    """The log does not excite a term of the model: its estimate is not determined by the
    data (e.g. motion in one direction only: offset and symmetric Coulomb level are not
    separable; a single speed: viscous and Coulomb are not)."""


def friction_regressor(velocity: NDArray[np.float64], term: str) -> NDArray[np.float64]:
    """Column of the friction regressor ``φ(v)`` for ``term`` (see module docs).

    Parameters
    ----------
    velocity : ndarray, shape (n,)
    term : str
        One of :data:`FRICTION_TERMS`.

    Returns
    -------
    ndarray, shape (n,)
        ``sgn(v)``, ``[v > 0]``, ``−[v < 0]``, ``v`` or ``1``.
    """
    v = np.asarray(velocity, dtype=np.float64)
    if term == "coulomb":
        return np.sign(v)
    if term == "coulomb_positive":
        return (v > 0).astype(np.float64)
    if term == "coulomb_negative":
        return -(v < 0).astype(np.float64)
    if term == "viscous":
        return v.copy()
    if term == "offset":
        return np.ones_like(v)
    raise ParameterError(f"unknown friction term {term!r}; allowed: {', '.join(FRICTION_TERMS)}")


def check_terms(terms: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """Validate a friction model's terms; returns them as a tuple in canonical order."""
    terms = tuple(terms)
    unknown = [t for t in terms if t not in FRICTION_TERMS]
    if unknown:
        raise ParameterError(
            f"--terms: unknown term(s) {', '.join(unknown)}; allowed: {', '.join(FRICTION_TERMS)}"
        )
    if not terms or len(set(terms)) != len(terms):
        raise ParameterError(f"--terms: give each term once, at least one; got {terms}")
    directional = {"coulomb_positive", "coulomb_negative"} & set(terms)
    if "coulomb" in terms and directional:
        raise ParameterError("--terms: coulomb and coulomb_positive/negative exclude each other")
    if len(directional) == 1:
        raise ParameterError("--terms: coulomb_positive and coulomb_negative go together")
    if directional and "offset" in terms:
        # While moving, [v > 0] + [v < 0] = 1: the offset is φ₊ − φ₋ and no log of motion
        # separates the three (the observers refuse the same set).
        raise ParameterError(
            "--terms: offset with coulomb_positive and coulomb_negative is not identifiable "
            "(while moving, [v > 0] + [v < 0] = 1); use coulomb with offset, or the two "
            "levels without offset"
        )
    return tuple(t for t in FRICTION_TERMS if t in terms)


@dataclass(frozen=True, eq=False)
class LeastSquaresResult:
    """Identified parameters of the inverse model and their statistics.

    Attributes
    ----------
    values, std : dict
        Term -> estimate and its standard deviation (``inertia`` in kg·m² or kg, forces
        in N·m or N, ``viscous`` per unit speed). ``std`` is ``math.inf`` for a term the
        data do not determine at all. A fixed inertia is in ``values`` with std 0.
    inertia_fixed : bool
    condition_number : float
        Of the observation matrix that was solved.
    relative_error : float
        ``‖y − Xβ‖ / ‖y‖`` on the decimated samples (the authors' relative error).
    residual_std : float
        σ, in force units.
    samples : int
        Rows of the (decimated) observation matrix.
    decimation : int
    warnings : tuple of str
        The :class:`ExcitationWarning` messages (also issued as warnings).
    """

    values: dict[str, float]
    std: dict[str, float]
    inertia_fixed: bool
    condition_number: float
    relative_error: float
    residual_std: float
    samples: int
    decimation: int
    warnings: tuple[str, ...] = field(default_factory=tuple)

    @property
    def terms(self) -> tuple[str, ...]:
        """The friction terms of the model."""
        return tuple(k for k in self.values if k != "inertia")

    def friction(self, velocity: NDArray[np.float64]) -> NDArray[np.float64]:
        """Friction force of the identified model at ``velocity``, shape as the input."""
        return friction_model(self.values, velocity)

    def predict(
        self, velocity: NDArray[np.float64], acceleration: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Input force of the model, ``J q'' + F(q')``."""
        return self.values["inertia"] * np.asarray(acceleration) + self.friction(velocity)


def friction_model(values: dict[str, float], velocity: NDArray[np.float64]) -> NDArray[np.float64]:
    """Friction force ``Σ values[term] · φ_term(velocity)`` of a model's terms (an
    ``"inertia"`` entry is not a friction term and is skipped), shape as ``velocity``."""
    v = np.asarray(velocity, dtype=np.float64)
    out = np.zeros_like(v)
    for term, value in values.items():
        if term != "inertia":
            out += value * friction_regressor(v, term)
    return out


def relative_rms(residual: NDArray[np.float64], reference: NDArray[np.float64]) -> float:
    """``rms(residual) / rms(reference)``: the relative force reconstruction error."""
    return float(np.sqrt(np.mean(residual**2)) / np.sqrt(np.mean(reference**2)))


def _decimation_filter(q: int) -> NDArray[np.float64]:
    """The anti-alias filter of :func:`_decimate` (MATLAB ``decimate``'s): Chebyshev I,
    order 8, 0.05 dB ripple, cut-off at 0.8 of the new Nyquist frequency; sos form."""
    from scipy import signal as sps

    return sps.cheby1(8, 0.05, 0.8 / q, output="sos")


def _decimate(x: NDArray[np.float64], q: int) -> NDArray[np.float64]:
    """Zero-phase anti-alias filter and every ``q``-th sample (MATLAB ``decimate``)."""
    if q == 1:
        return x
    from scipy import signal as sps

    return sps.sosfiltfilt(_decimation_filter(q), x)[::q].copy()


def _dc_gain(q: int) -> float:
    """Gain at 0 Hz of :func:`_decimate`'s filter run forwards and backwards: an even-order
    Chebyshev I is ``1/sqrt(1 + ε²)`` at DC (0.05 dB below 1), squared by the two passes."""
    if q == 1:
        return 1.0
    sos = _decimation_filter(q)
    return float(np.prod(sos[:, :3].sum(axis=1) / sos[:, 3:].sum(axis=1)) ** 2)


def identify_least_squares(
    velocity: NDArray[np.float64],
    acceleration: NDArray[np.float64],
    u: NDArray[np.float64],
    *,
    terms: tuple[str, ...] = ("coulomb", "viscous", "offset"),
    inertia: float | None = None,
    decimation: int = 1,
    border: int = 0,
    deadband: float = 0.0,
) -> LeastSquaresResult:
    """Identify ``J`` (unless fixed) and the friction terms by least squares.

    Parameters
    ----------
    velocity, acceleration, u : ndarray, shape (n,)
        ``q'``, ``q''`` and the input force (N·m or N), at the log's samples.
    terms : tuple of str, optional
        Friction terms, from :data:`FRICTION_TERMS`; default Coulomb, viscous, offset.
    inertia : float, optional
        A known ``J`` (> 0); ``None`` identifies it.
    decimation : int, optional
        Parallel decimation factor, >= 1 (1: none).
    border : int, optional
        Samples left out at each end (filter transients), >= 0.
    deadband : float, optional
        Rows whose (decimated) ``|q'|`` is at most this are left out: at rest friction
        is static, not the Coulomb level. Default 0 (none, as the EMPS authors).

    Returns
    -------
    LeastSquaresResult

    Raises
    ------
    ParameterError
        Unknown or conflicting terms, a non-positive or non-finite inertia, decimation
        < 1, too few samples for the parameters.

    Warns
    -----
    ExcitationWarning
        For each term the data do not excite (see :class:`ExcitationWarning`).
    """
    terms = check_terms(terms)
    if inertia is not None and not (math.isfinite(inertia) and inertia > 0):
        raise ParameterError(f"--inertia must be a finite number > 0; got {inertia!r}")
    if not (isinstance(decimation, int) and decimation >= 1):
        raise ParameterError(f"--decimation must be an integer >= 1; got {decimation!r}")
    if not (math.isfinite(deadband) and deadband >= 0):
        raise ParameterError(f"--deadband must be a finite number >= 0; got {deadband!r}")
    n = len(u)
    window = slice(border, n - border)
    v = np.asarray(velocity, dtype=np.float64)[window]
    a = np.asarray(acceleration, dtype=np.float64)[window]
    y = np.asarray(u, dtype=np.float64)[window]
    names = ([] if inertia is not None else ["inertia"]) + list(terms)
    if inertia is not None:
        y = y - inertia * a
    columns = []
    for name in names:
        if name == "offset":  # a constant comes out of the filter pair times its DC gain
            columns.append(np.full(len(range(0, v.size, decimation)), _dc_gain(decimation)))
            continue
        columns.append(
            _decimate(a if name == "inertia" else friction_regressor(v, name), decimation)
        )
    y_d = _decimate(y, decimation)
    # The speed at the kept samples, for the deadband and the excitation checks (plain
    # samples: these only classify rows, they enter no column).
    v_d = v[::decimation] if decimation > 1 else v
    X = np.column_stack(columns)
    del columns
    rows = np.abs(v_d) > deadband if deadband > 0 else np.ones(y_d.size, dtype=bool)
    X, y_d, v_d = X[rows], y_d[rows], v_d[rows]
    m, p = X.shape
    if m <= p + 1:
        raise ParameterError(
            f"too few samples for least squares: {m} rows for {p} parameters after "
            f"border {border}, decimation {decimation} and deadband; need at least {p + 2}"
        )
    messages = _excitation(X, names, v_d, deadband)
    for message in messages:
        warnings.warn(message, ExcitationWarning, stacklevel=2)

    U, s, Vt = np.linalg.svd(X, full_matrices=False)
    tol = s[0] * max(m, p) * np.finfo(float).eps
    inv_s = np.where(s > tol, 1.0 / np.where(s > tol, s, 1.0), 0.0)
    beta = Vt.T @ (inv_s * (U.T @ y_d))
    residual = y_d - X @ beta
    sigma = float(np.linalg.norm(residual) / math.sqrt(m - p))
    # (XᵀX)⁻¹ = V S⁻² Vᵀ over the determined directions; a parameter with a component
    # along an undetermined direction (a zero singular value) has no finite std.
    cov_diag = np.sum((Vt.T * inv_s) ** 2, axis=1)
    null = Vt[s <= tol]
    undetermined = np.any(np.abs(null) > 1e-8, axis=0) if null.size else np.zeros(p, bool)
    std = np.where(undetermined, math.inf, sigma * np.sqrt(cov_diag))
    values = {"inertia": float(inertia)} if inertia is not None else {}
    stds = {"inertia": 0.0} if inertia is not None else {}
    for name, b, d in zip(names, beta, std, strict=True):
        values[name] = float(b)
        stds[name] = float(d)
    if "inertia" in names:  # keep the key order inertia, terms...
        values = {"inertia": values.pop("inertia"), **values}
        stds = {"inertia": stds.pop("inertia"), **stds}
    cond = float(s[0] / s[-1]) if s[-1] > 0 else math.inf
    norm_y = float(np.linalg.norm(y_d))
    return LeastSquaresResult(
        values=values,
        std=stds,
        inertia_fixed=inertia is not None,
        condition_number=cond,
        relative_error=float(np.linalg.norm(residual)) / norm_y if norm_y > 0 else math.inf,
        residual_std=sigma,
        samples=m,
        decimation=decimation,
        warnings=tuple(messages),
    )


def _excitation(
    X: NDArray[np.float64], names: list[str], v: NDArray[np.float64], deadband: float
) -> list[str]:
    """Messages for the terms that the rows of ``X`` do not excite (see module docs)."""
    found: dict[str, str] = {}
    speed = np.abs(v)
    threshold = max(deadband, 1e-6 * float(speed.max(initial=0.0)))
    moving = speed > threshold
    n_moving = int(moving.sum())
    if n_moving == 0:
        return [
            "the log does not move (|q'| never above the deadband): no friction term is excited"
        ]
    negative = float(np.mean(v[moving] < 0))
    one_way = min(negative, 1 - negative) < ONE_DIRECTION_FRACTION
    direction = "positive" if negative < 0.5 else "negative"
    share = f"{100 * min(negative, 1 - negative):.2g} % of the moving samples go the other way"
    if one_way and "coulomb" in names and "offset" in names:
        for term in ("coulomb", "offset"):
            found[term] = (
                f"{term} is not excited: the log moves in the {direction} direction only "
                f"({share}), so the offset and a symmetric Coulomb level are not separable; "
                "record motion both ways or drop one of them (--terms)"
            )
    if one_way and "coulomb_positive" in names:
        other = "coulomb_negative" if direction == "positive" else "coulomb_positive"
        found[other] = (
            f"{other} is not excited: the log moves in the {direction} direction only ({share})"
        )
    coulomb_like = {"coulomb", "coulomb_positive", "coulomb_negative", "offset"} & set(names)
    spread = float(np.std(speed[moving]) / np.mean(speed[moving]))
    if "viscous" in names and coulomb_like and spread < SINGLE_SPEED_SPREAD:
        found["viscous"] = (
            f"viscous is not excited: the log runs at a single speed (std|v|/mean|v| = "
            f"{spread:.2g} < {SINGLE_SPEED_SPREAD}), so viscous and Coulomb friction are not "
            "separable; record several speeds"
        )
    # Anything else: a column (scaled to unit norm) that is almost a combination of the
    # others; its independent part is sin of the angle to their span.
    norms = np.linalg.norm(X, axis=0)
    scaled = X / np.where(norms > 0, norms, 1.0)
    for j, name in enumerate(names):
        if name in found:
            continue
        if norms[j] == 0:
            found[name] = f"{name} is not excited: its regressor column is zero on this log"
            continue
        others = np.delete(scaled, j, axis=1)
        if others.shape[1]:
            coef, *_ = np.linalg.lstsq(others, scaled[:, j], rcond=None)
            independent = float(np.linalg.norm(scaled[:, j] - others @ coef))
        else:
            independent = 1.0
        if independent < INDEPENDENCE_FLOOR:
            found[name] = (
                f"{name} is not excited: its regressor is nearly a combination of the other "
                f"terms' (independent part {independent:.2g} < {INDEPENDENCE_FLOOR}); its "
                "estimate is not determined by this log"
            )
    return [found[name] for name in names if name in found]
