"""The result of a static-map fit: each model's fit, the selection, map.json, the TOML table.

Built by :func:`frictionlab.estimation.static_map.fit_static_map`; see that module for
the method. :func:`block_evaluator` is the one place a static model's map is evaluated:
through the block's own ``force`` function (what the compiled engine inlines).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.errors import ParameterError
from frictionlab.estimation.pipeline import Estimate
from frictionlab.estimation.plateaus import Plateau
from frictionlab.io.logs import Axis

__all__ = [
    "MARGINAL_DELTA_BIC",
    "SELECTION_RULE",
    "MapFit",
    "MapSelection",
    "StaticMapFit",
    "block_evaluator",
]

MARGINAL_DELTA_BIC = 2.0
"""ΔBIC below this is marginal evidence (Kass & Raftery 1995)."""

SELECTION_RULE = (
    "lowest BIC among the static maps; equal BIC: fewer parameters, then catalogue order; "
    "evidence against the runner-up by ΔBIC (Kass & Raftery 1995): < 2 marginal, 2-6 "
    "positive, 6-10 strong, > 10 very strong"
)


@dataclass(frozen=True, eq=False)
class MapFit:
    """One model's fit of the steady-state map.

    Attributes
    ----------
    name : str
        Catalogue name (``frictionlab models``).
    parameters : dict of str to Estimate
        The model's fields the map determines (and ``offset`` when fitted), SI units.
    rms : float
        RMS of ``u − F(v)`` over the points, N·m or N.
    aic, bic : float
        Akaike and Bayesian information criteria (weighted residuals).
    cv_rms : float or None
        Leave-one-out RMS (``None`` with too few points to refit).
    predicted : ndarray, shape (n_points,)
        ``F(v)`` at each point, in the points' order.
    n_parameters : int
        Fitted parameters ``k``.
    steady_state_of : str or None
        The static model whose map this model's steady sliding is (``None``: static).
    notes : tuple of str
    """

    name: str
    parameters: dict[str, Estimate]
    rms: float
    aic: float
    bic: float
    cv_rms: float | None
    predicted: NDArray[np.float64]
    n_parameters: int
    steady_state_of: str | None = None
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """The model's entry of map.json."""
        out: dict[str, Any] = {
            "parameters": {k: e.as_dict() for k, e in self.parameters.items()},
            "rms": self.rms,
            "aic": self.aic,
            "bic": self.bic,
            "cv_rms": self.cv_rms,
            "predicted": [float(f) for f in self.predicted],
            "n_parameters": self.n_parameters,
        }
        if self.steady_state_of is not None:
            out["steady_state_of"] = self.steady_state_of
        if self.notes:
            out["notes"] = list(self.notes)
        return out


@dataclass(frozen=True)
class MapSelection:
    """The selected model and the evidence for it.

    Attributes
    ----------
    selected : str
    runner_up : str or None
        The static model with the next-lowest BIC (``None``: only one was fitted).
    delta_bic : float or None
        BIC(runner-up) − BIC(selected), ``>= 0``.
    evidence : str
        ``"marginal"``, ``"positive"``, ``"strong"``, ``"very strong"`` (Kass & Raftery
        1995) or ``"only model"``.
    rule : str
    """

    selected: str
    runner_up: str | None
    delta_bic: float | None
    evidence: str
    rule: str = SELECTION_RULE

    @property
    def marginal(self) -> bool:
        """Whether the choice is marginal (ΔBIC < :data:`MARGINAL_DELTA_BIC`)."""
        return self.evidence == "marginal"

    def to_dict(self) -> dict[str, Any]:
        return {
            "selected": self.selected,
            "runner_up": self.runner_up,
            "delta_bic": self.delta_bic,
            "evidence": self.evidence,
            "marginal": self.marginal,
            "rule": self.rule,
        }


@dataclass(frozen=True, eq=False)
class StaticMapFit:
    """Every model's fit of the steady-state map and the selection.

    Attributes
    ----------
    points : tuple of Plateau
    models : dict of str to MapFit
        By catalogue name, static models first, in catalogue order.
    selection : MapSelection
    axis : Axis
    offset : bool
        Whether each map carried a constant offset.
    skipped : tuple of str
        Steady stretches of the logs that were not used, with the reason.
    settle : float or None
        The transient cut, s (``None``: 20 % of each plateau).
    sources : tuple of dict
        Per log read: ``file``, ``samples``, ``units`` (role -> the unit it was written
        in, converted to SI), ``metadata`` (its ``Key:;value`` lines).
    not_fitted : dict of str to str
        Models asked for but not fitted (more parameters than points), with the reason.
    """

    points: tuple[Plateau, ...]
    models: dict[str, MapFit]
    selection: MapSelection
    axis: Axis
    offset: bool
    skipped: tuple[str, ...] = ()
    settle: float | None = None
    sources: tuple[dict[str, Any], ...] = field(default=())
    not_fitted: dict[str, str] = field(default_factory=dict)

    @property
    def selected(self) -> str:
        """Catalogue name of the selected model."""
        return self.selection.selected

    def to_dict(self) -> dict[str, Any]:
        """The content of ``map.json`` (the schema of ``docs/measured-data.md``)."""
        return {
            "points": [p.to_dict() for p in self.points],
            "models": {name: fit.to_dict() for name, fit in self.models.items()},
            "selected": self.selected,
            "selection": self.selection.to_dict(),
            "settings": {
                "offset": self.offset,
                "settle": self.settle,
                "settle_default": "20 % of each plateau" if self.settle is None else None,
                "axis": self.axis.kind,
            },
            "units": {
                "velocity": self.axis.velocity,
                "force": self.axis.force,
                "viscous": self.axis.viscous,
            },
            "skipped": list(self.skipped),
            "not_fitted": dict(self.not_fitted),
            "sources": [dict(s) for s in self.sources],
        }

    def evaluate(self, name: str, velocity: ArrayLike) -> NDArray[np.float64]:
        """The fitted map of model ``name`` at ``velocity`` (with its offset), N·m or N.

        Evaluated through the static model's block function (:func:`block_evaluator`);
        a dynamic model's through its static twin's.
        """
        fit = self.models[name]
        v = np.atleast_1d(np.asarray(velocity, dtype=np.float64))
        base = fit.steady_state_of or name
        values = {k: e.value for k, e in self.models[base].parameters.items() if k != "offset"}
        F = block_evaluator(base)(values, v)
        off = self.models[base].parameters.get("offset")
        return F + off.value if off is not None else F

    def friction_table(self, name: str | None = None) -> dict[str, Any]:
        """The ``[friction]`` table of a static model (default: the selected one).

        It validates as a scenario's friction (``Scenario.from_dict``); a fitted offset
        is not friction and is left out (no friction field holds a load).
        """
        name = self.selected if name is None else name
        fit = self.models[name]
        if fit.steady_state_of is not None:
            unseen = [n for n in fit.notes if n.startswith("not seen in steady sliding")]
            raise ParameterError(
                f"{name!r}: its steady state fixes only {', '.join(fit.parameters)} "
                f"({'; '.join(unseen) or 'the rest is dynamic'}); a [friction] table needs "
                f"every parameter: use {fit.steady_state_of!r}'s, or fit {name!r} on a log"
            )
        table: dict[str, Any] = {"model": name}
        table.update({k: e.value for k, e in fit.parameters.items() if k != "offset"})
        return table

    def friction_toml(self) -> str:
        """The selected model's ``[friction]`` table as TOML text, with comments."""
        import tomli_w

        fit = self.models[self.selected]
        lines = [
            f"# Friction map fitted by frictionlab estimate-map to {len(self.points)} "
            f"plateau(s); {self.selected!r} selected by BIC ({self.selection.evidence}"
            + (
                f", ΔBIC {self.selection.delta_bic:.3g} to {self.selection.runner_up!r})"
                if self.selection.runner_up
                else ")"
            ),
            f"# units: force {self.axis.force}, velocity {self.axis.velocity}, viscous "
            f"{self.axis.viscous}",
        ]
        if "offset" in fit.parameters:
            off = fit.parameters["offset"]
            lines.append(
                f"# fitted offset {off.value:.6g} {off.unit} (a load, not friction) is not "
                "part of this table"
            )
        return "\n".join(lines) + "\n" + tomli_w.dumps({"friction": self.friction_table()})


def block_evaluator(model: str) -> Callable[[dict[str, float], NDArray], NDArray]:
    """``F(v)`` of a static model through its block's own ``force`` function."""
    from frictionlab.friction import FRICTION_MODELS

    cls = FRICTION_MODELS.get(model)
    force = cls.kernel.function("force")

    def evaluate(fields: dict[str, float], v: NDArray[np.float64]) -> NDArray[np.float64]:
        p = cls.model_construct(**fields).block_params(None)
        return np.fromiter((force(p, (), (), float(w), 0.0)[0] for w in v), float, v.size)

    return evaluate
