"""The steady-state friction map from constant-velocity plateaus: every static model fitted.

Each point is a plateau (:mod:`frictionlab.estimation.plateaus`): a velocity and the
input that holds the axis there, which in steady sliding is the friction, ``u = F(v)``
(``J v' = 0``). :func:`fit_static_map` fits to the points the steady-state map of every
catalogue model that has one:

* the static models, evaluated through **their own block function** (the plain-Python
  ``force`` the compiled engine inlines, ``kernel.function("force")``), not a re-typed
  formula: ``coulomb`` (Coulomb + viscous), ``stribeck`` (77), ``tanh`` (Simscape's
  smooth Stribeck), ``asymmetric`` (a Coulomb level per direction);
* the dynamic models, whose steady sliding is one of those maps (:data:`STEADY_STATE_OF`):
  LuGre, elasto-plastic and GMS (with its default Gaussian shape ``delta = 2``) settle on
  the Stribeck map (77) with their own ``Fc, Fs, ws, Fv``; Dahl, Karnopp and the
  exact-stick Coulomb model on Coulomb + viscous. They are reported with the parameters
  the map determines (the same fit as their static twin) and never selected: their
  other parameters (``sigma0``, ...) do not show in steady sliding.

Each map may carry a constant ``offset`` (a load such as gravity; ``offset=True``), the
same for both directions; the asymmetric model has none, since in moving data its
``F0`` cannot be told from its two Coulomb levels. The fit is bounded nonlinear least
squares (:func:`scipy.optimize.least_squares`, trust-region reflective, the models'
ranges as bounds, several starts for a Stribeck velocity) on residuals weighted by
``1 / max(force_std, 0.1 · median force_std)``: relative weights, the residual
variance scales the covariance ``s² (JᵀJ)⁻¹`` from which each parameter's std comes.
A parameter the points do not determine (``ws`` when there is no dip) has ``std None``.

Per model: the RMS of the force residuals, AIC ``= n ln(RSS/n) + 2k`` and BIC
``= n ln(RSS/n) + k ln n`` (Gaussian errors of unknown variance, weighted RSS, ``k`` the
fitted parameters), and the leave-one-out RMS (each point predicted by a fit without
it). **Selection**: the lowest BIC among the static models; equal BIC (the same map)
goes to fewer parameters, then catalogue order. The evidence against the runner-up
follows Kass & Raftery (1995): ΔBIC below 2 is *marginal* ("not worth more than a bare
mention"), 2 to 6 positive, 6 to 10 strong, above 10 very strong.

References
----------
Kass, R. E. & Raftery, A. E. (1995), "Bayes factors", Journal of the American
Statistical Association 90(430), 773–795 (the ΔBIC evidence scale). Schwarz, G. (1978),
"Estimating the dimension of a model", Annals of Statistics 6(2), 461–464 (BIC).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError, UnknownNameError
from frictionlab.estimation.map_result import (
    MARGINAL_DELTA_BIC,
    MapFit,
    MapSelection,
    StaticMapFit,
    block_evaluator,
)
from frictionlab.estimation.pipeline import Estimate
from frictionlab.estimation.plateaus import Plateau
from frictionlab.io.logs import AXES, Axis

__all__ = ["STATIC_MAPS", "STEADY_STATE_OF", "fit_static_map"]


STEADY_STATE_OF = {
    "lugre": "stribeck",
    "elasto-plastic": "stribeck",
    "gms": "stribeck",
    "dahl": "coulomb",
    "karnopp": "coulomb",
    "coulomb-stick": "coulomb",
}
"""A dynamic (or stick-band) model -> the static model whose map is its steady sliding."""


@dataclass(frozen=True)
class _Map:
    """A static model's map as a function of a fit vector ``x`` (linear in the fields)."""

    model: str
    x_names: tuple[str, ...]
    fields: Callable[[Sequence[float]], dict[str, float]]
    roles: dict[str, str]  # field -> "force", "velocity" or "viscous" (its unit)
    speeds: tuple[int, ...] = ()  # indices of x that are velocities (multi-start, > 0)


STATIC_MAPS: dict[str, _Map] = {
    "coulomb": _Map(
        "coulomb", ("Fc", "Fv"), lambda x: {"Fc": x[0], "Fv": x[1]},
        {"Fc": "force", "Fv": "viscous"},
    ),
    "stribeck": _Map(
        "stribeck", ("Fc", "Fs - Fc", "ws", "Fv"),
        lambda x: {"Fc": x[0], "Fs": x[0] + x[1], "ws": x[2], "Fv": x[3]},
        {"Fc": "force", "Fs": "force", "ws": "velocity", "Fv": "viscous"}, speeds=(2,),
    ),
    "tanh": _Map(
        "tanh", ("Fc", "Fbrk - Fc", "w_brk", "Fv"),
        lambda x: {"Fc": x[0], "Fbrk": x[0] + x[1], "w_brk": x[2], "Fv": x[3]},
        {"Fc": "force", "Fbrk": "force", "w_brk": "velocity", "Fv": "viscous"}, speeds=(2,),
    ),
    "asymmetric": _Map(
        "asymmetric", ("Fc_pos", "Fc_neg", "Fv"),
        lambda x: {"Fc_pos": x[0], "Fc_neg": x[1], "Fv": x[2]},
        {"Fc_pos": "force", "Fc_neg": "force", "Fv": "viscous"},
    ),
}  # fmt: skip
"""The static models fitted directly, by catalogue name, in catalogue order."""


def _starts(spec: _Map, v, F, offset: bool) -> list[NDArray[np.float64]]:
    """Initial fit vectors: the linear Coulomb + viscous fit, with several speeds."""
    a = np.abs(v)
    if spec.model == "asymmetric":
        X = np.column_stack([(v > 0).astype(float), -(v < 0).astype(float), v])
    else:
        X = np.column_stack([np.sign(v), v] + ([np.ones_like(v)] if offset else []))
    coef = np.linalg.lstsq(X, F, rcond=None)[0]
    if spec.model == "asymmetric":
        return [np.maximum(coef, 0.0)]
    Fc, Fv = max(coef[0], 0.0), max(coef[1], 0.0)
    o = [float(coef[2])] if offset else []
    if spec.model == "coulomb":
        return [np.array([Fc, Fv, *o])]
    slow = int(np.argmin(a))
    excess = abs(F[slow] - (o[0] if o else 0.0)) - Fc - Fv * a[slow]
    dip = max(excess, 0.1 * Fc, 1e-12)
    speeds = np.geomspace(max(a.min(), 1e-12), max(a.max(), 2e-12), 4)
    return [np.array([Fc, dip, s, Fv, *o]) for s in speeds]


def _bounds(spec: _Map, v, offset: bool) -> tuple[NDArray, NDArray]:
    vmax = float(np.max(np.abs(v)))
    lower = np.zeros(len(spec.x_names))
    upper = np.full(len(spec.x_names), np.inf)
    for i in spec.speeds:
        lower[i], upper[i] = 1e-9 * vmax, 1e3 * vmax
    if offset:
        lower, upper = np.append(lower, -np.inf), np.append(upper, np.inf)
    return lower, upper


def _information(rss_w: float, n: int, k: int, scale: float) -> tuple[float, float]:
    # A noiseless fit (rss 0) would give -inf; floor at 1e-24 of the data's scale.
    ll = n * math.log(max(rss_w / n, 1e-24 * scale))
    return ll + 2 * k, ll + k * math.log(n)


def _covariance(jac: NDArray, rss_w: float, n: int) -> tuple[NDArray, NDArray[np.bool_]]:
    """``s² (JᵀJ)⁺`` over the determined directions, and which of x the points do not
    determine (a component in a direction of zero singular value, or no degrees of
    freedom left)."""
    k = jac.shape[1]
    if n <= k:
        return np.zeros((k, k)), np.ones(k, dtype=bool)
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    keep = s > s[0] * 1e-8 if s.size and s[0] > 0 else np.zeros(s.size, dtype=bool)
    cov = (vt[keep].T / s[keep] ** 2) @ vt[keep] * (rss_w / (n - k))
    return cov, np.sum(vt[~keep] ** 2, axis=0) > 1e-6


def _fit_one(spec: _Map, v, F, weights, offset: bool, axis: Axis) -> MapFit:
    from scipy.optimize import least_squares

    evaluate = block_evaluator(spec.model)
    m = len(spec.x_names)

    def predict(x, vv):
        out = evaluate(spec.fields(x[:m]), vv)
        return out + x[m] if offset else out

    lower, upper = _bounds(spec, v, offset)

    def solve(x0, mask=None):
        vv, ff, ww = (v, F, weights) if mask is None else (v[mask], F[mask], weights[mask])
        x0 = np.clip(x0, lower, upper)
        return least_squares(
            lambda x: (predict(x, vv) - ff) * ww, x0, bounds=(lower, upper), x_scale="jac",
            method="trf",
        )  # fmt: skip

    best = min((solve(x0) for x0 in _starts(spec, v, F, offset)), key=lambda r: r.cost)
    x = best.x
    n, k = v.size, x.size
    rss_w = 2.0 * float(best.cost)
    predicted = predict(x, v)
    parameters = _reported(spec, x, *_covariance(best.jac, rss_w, n), offset, axis)
    rms = float(np.sqrt(np.mean((predicted - F) ** 2)))
    aic, bic = _information(rss_w, n, k, float(np.mean((F * weights) ** 2)) or 1.0)
    cv = None
    if n > k + 1:
        errors = np.empty(n)
        for i in range(n):
            mask = np.arange(n) != i
            xi = solve(x, mask).x
            errors[i] = predict(xi, v[i : i + 1])[0] - F[i]
        cv = float(np.sqrt(np.mean(errors**2)))
    names = (*spec.x_names, "offset")
    bounded = [
        f"{names[j]} = {lower[j] if a < 0 else upper[j]:g}"
        for j, a in enumerate(best.active_mask)
        if a != 0
    ]
    notes = (f"at a bound of the fit (its std ignores the bound): {', '.join(bounded)}",)
    fit = MapFit(
        spec.model, parameters, rms, aic, bic, cv, predicted, k, notes=notes if bounded else ()
    )
    return fit


def _reported(spec, x, cov, undetermined, offset, axis) -> dict[str, Estimate]:
    """The model's fields with their std: linear in x (``Fs = Fc + (Fs − Fc)``), so
    their covariance is ``A cov Aᵀ``; a field that reads an undetermined x has none."""
    m = len(spec.x_names)
    base = spec.fields(x[:m])
    names = list(base)
    A = np.zeros((len(names) + offset, x.size))
    for j in range(m):
        e = np.array(x[:m], dtype=float)
        e[j] += 1.0
        shifted = spec.fields(e)
        A[: len(names), j] = [shifted[nm] - base[nm] for nm in names]
    if offset:
        A[-1, m] = 1.0
    var = np.einsum("ij,jk,ik->i", A, cov, A)
    std = np.where(
        (np.abs(A[:, undetermined]) > 0).any(axis=1), np.inf, np.sqrt(np.clip(var, 0.0, None))
    )
    out = {
        nm: Estimate(float(base[nm]), _finite(std[i]), _unit(axis, spec.roles[nm]))
        for i, nm in enumerate(names)
    }
    if offset:
        out["offset"] = Estimate(float(x[m]), _finite(std[-1]), axis.force)
    return out


def _unit(axis: Axis, role: str) -> str:
    return axis.velocity if role == "velocity" else axis.unit(role)


def _finite(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _evidence(delta: float) -> str:
    if delta < MARGINAL_DELTA_BIC:
        return "marginal"
    if delta < 6.0:
        return "positive"
    if delta < 10.0:
        return "strong"
    return "very strong"


def _alias(name: str, base: MapFit) -> MapFit:
    from frictionlab.friction import FRICTION_MODELS

    cls = FRICTION_MODELS.get(name)
    fields = [f for f in cls.model_fields if f not in ("model", "z0")]
    shared = {k: e for k, e in base.parameters.items() if k in fields or k == "offset"}
    others = [f for f in fields if f not in shared]
    notes = [f"steady sliding is the {base.name!r} map (the same fit)"]
    if name == "gms":
        notes.append("with GMS's default Gaussian Stribeck shape, delta = 2")
    if others:
        notes.append(f"not seen in steady sliding: {', '.join(others)}")
    return MapFit(
        name, shared, base.rms, base.aic, base.bic, base.cv_rms, base.predicted,
        base.n_parameters, steady_state_of=base.name, notes=tuple(notes),
    )  # fmt: skip


def fit_static_map(
    points: Sequence[Plateau],
    *,
    models: Sequence[str] | None = None,
    offset: bool = False,
    axis: str | Axis = "rotary",
    skipped: Sequence[str] = (),
    settle: float | None = None,
) -> StaticMapFit:
    """Fit the steady-state map of every static-capable model to plateau points.

    Parameters
    ----------
    points : sequence of Plateau
        At least 2; velocities non-zero. Points in both directions determine the
        asymmetric model and an offset.
    models : sequence of str, optional
        Catalogue names (``frictionlab models``); default all of :data:`STATIC_MAPS`
        and :data:`STEADY_STATE_OF`. A dynamic model brings its static twin in.
    offset : bool, optional
        Fit a constant offset (a load) with each map. Default False. Not fitted (and
        said so in ``not_fitted``) when every point moves the same way, nor is the
        asymmetric model.
    axis : {"rotary", "linear"} or Axis
        Units of the parameters.
    skipped, settle
        Passed through to the result (what the plateau search set aside; its cut).

    Returns
    -------
    StaticMapFit

    Raises
    ------
    UnknownNameError
        A model name the catalogue does not know.
    ParameterError
        A model without a steady-state map, fewer than 2 points, or too few for every
        model asked for (a model with more parameters than points is left out and
        listed in ``not_fitted``).

    Examples
    --------
    >>> import numpy as np
    >>> from pathlib import Path
    >>> from frictionlab.estimation.plateaus import Plateau
    >>> from frictionlab.estimation.static_map import fit_static_map
    >>> v = np.array([-2.0, -1.0, -0.5, 0.5, 1.0, 2.0])
    >>> F = 0.3 * np.sign(v) + 0.02 * v
    >>> pts = [Plateau(Path("run.csv"), 0, 1, a, 0, b, 0.001, 100, 0, (), 0)
    ...        for a, b in zip(v, F)]
    >>> fit = fit_static_map(pts, models=["coulomb", "asymmetric"])
    >>> fit.selected, round(fit.models["coulomb"].parameters["Fc"].value, 6)
    ('coulomb', 0.3)
    """
    from frictionlab.friction import FRICTION_MODELS

    axis_obj = AXES[axis] if isinstance(axis, str) else axis
    names = list(STATIC_MAPS) + list(STEADY_STATE_OF) if models is None else list(models)
    capable = ", ".join([*STATIC_MAPS, *STEADY_STATE_OF])
    if not names:
        raise ParameterError(f"--models: no model given; static-capable: {capable}")
    for name in names:
        if name not in FRICTION_MODELS:
            raise UnknownNameError(
                f"--models: unknown model {name!r}; known: {', '.join(FRICTION_MODELS)}"
            )
        if name not in STATIC_MAPS and name not in STEADY_STATE_OF:
            raise ParameterError(
                f"--models: {name!r} has no steady-state map to fit; static-capable: {capable}"
            )
    wanted_static = [
        s for s in STATIC_MAPS if s in names or any(STEADY_STATE_OF.get(n) == s for n in names)
    ]
    if len(points) < 2:
        raise ParameterError(
            f"a static map needs at least 2 plateaus; found {len(points)} (see the skipped "
            "stretches, or pass --settle)"
        )
    v = np.array([p.velocity for p in points])
    F = np.array([p.force for p in points])
    spread = np.array([p.force_std for p in points])
    positive = spread[spread > 0]
    floor = 0.1 * float(np.median(positive)) if positive.size else 1.0
    weights = 1.0 / np.maximum(spread, floor)
    fits: dict[str, MapFit] = {}
    not_fitted: dict[str, str] = {}
    if np.all(v > 0) or np.all(v < 0):
        # sgn(v) is one constant: an offset is the Coulomb level, Fc_neg (or Fc_pos) unseen
        one_way = "the plateaus are all in one direction"
        if offset:
            offset = False
            not_fitted["offset"] = f"{one_way}: it cannot be told from the Coulomb level"
        if "asymmetric" in wanted_static:
            wanted_static.remove("asymmetric")
            not_fitted["asymmetric"] = f"{one_way}: the other direction's level is not seen"
    for name in wanted_static:
        spec = STATIC_MAPS[name]
        k = len(spec.x_names) + (offset and name != "asymmetric")
        if v.size < k:
            not_fitted[name] = f"{k} parameters, {v.size} plateau(s)"
            continue
        fits[name] = _fit_one(spec, v, F, weights, offset and name != "asymmetric", axis_obj)
    if not fits:
        raise ParameterError(
            f"{v.size} plateau(s) cannot determine any of the maps asked for "
            f"({'; '.join(f'{n}: {why}' for n, why in not_fitted.items())})"
        )
    wanted_static = [s for s in wanted_static if s in fits]
    if offset and "asymmetric" in fits:
        asym = fits["asymmetric"]
        fits["asymmetric"] = dataclasses.replace(
            asym,
            notes=(
                *asym.notes,
                "no offset: F0 cannot be told from Fc_pos and Fc_neg in moving data",
            ),
        )
    for name in names:
        if name in STEADY_STATE_OF:
            if STEADY_STATE_OF[name] in fits:
                fits[name] = _alias(name, fits[STEADY_STATE_OF[name]])
            else:
                not_fitted[name] = f"its map, {STEADY_STATE_OF[name]!r}, was not fitted"
    # Equal BIC to 1e-6 (the same map fitted twice, to the optimiser's tolerance) is a tie.
    ranked = sorted(
        wanted_static,
        key=lambda s: (round(fits[s].bic, 6), fits[s].n_parameters, wanted_static.index(s)),
    )
    if len(ranked) == 1:
        selection = MapSelection(ranked[0], None, None, "only model")
    else:
        delta = max(0.0, fits[ranked[1]].bic - fits[ranked[0]].bic)  # >= 0 but for a tie
        selection = MapSelection(ranked[0], ranked[1], float(delta), _evidence(delta))
    sources = tuple({"file": f} for f in dict.fromkeys(str(p.file) for p in points))
    return StaticMapFit(
        tuple(points), fits, selection, axis_obj, offset, tuple(skipped), settle, sources,
        not_fitted,
    )  # fmt: skip
