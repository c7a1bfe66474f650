"""Every compensator's parameters without hand-given gains: from the paper's design or the plant.

One place for ``frictionlab compare`` (:mod:`frictionlab.sim.comparison`), the tuning
page (:mod:`frictionlab.app.form`) and the Python API (:func:`default_compensator`).
The rules, per kind (``docs/command-line.md`` has them as a table):

* ``adaptive``: the base's own adaptive observer, else the paper's K = 72 1/s,
  L = 1296 1/s² (section 4; ``wn = 36`` rad/s, ``zeta = 1`` by (62)–(63));
  ``friedland-park``: the paper's k = 36, mu = 1 (``frictionlab.sim.paper``).
* ``fixed``: the paper's 5 % misidentified maps on its two plants; on any other plant
  the model's own static map (:func:`static_map`).
* ``adaptive-smooth``: the adaptive observer's K and L (as above) and the boundary layer
  :data:`SMOOTH_EPSILON` = 0.01 rad/s, the measured choice of
  ``docs/chatter-free-compensation.md`` (Table 2's Stribeck velocity).
* ``multi-parameter``: the terms the plant's friction declares (:func:`plant_terms`), or
  those given, ``K`` the adaptive observer's
  and ``Gamma_i = L / max(phi_i(w)²)``, the guidance of
  ``docs/multi-parameter-observer.md`` section 4 (``Gamma_i = wn² / phi_i,typ²``,
  ``wn² = L``) with the regressor's largest value over the design motion
  (:func:`design_velocity`: the scenario's loop with its friction taken away) as its
  typical size: ``L`` for the levels and the offset (``|phi| = 1``), ``L / max(w²)``
  for viscous. The frozen-speed mode ``s² + K s + Gamma_i phi_i²`` is then nowhere
  faster than the adaptive observer's design. The section's RMS suits a log that moves
  all the time; a square wave's motion comes in bursts whose peak speed is several times
  its RMS, and with the RMS the loop diverged (viscous term, paper LuGre plant, 0.09 s).
* ``lugre-observer``: the plant's own LuGre parameters (:func:`lugre_parameters`), else
  a :class:`~frictionlab.errors.ParameterError` that says how to give them; gain
  :data:`LUGRE_OBSERVER_K` = 1e-3 1/s.
* ``dob``: bandwidth ``min(`` :data:`DOB_BANDWIDTH` ``, 0.1 / dt)``: 5000 rad/s, where
  the README's measurements put the DOB's limit cycle at about 1 mrad on both Table 2
  plants, but at least 10 steps per filter time constant ``1/wq``.

The friction model is asked through its declared parameters (their names mean one thing
across the catalogue), never its type.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from frictionlab.errors import ParameterError
from frictionlab.friction.models import LuGre
from frictionlab.observers.compensators import COMPENSATORS
from frictionlab.observers.regressor import REGRESSOR_TERMS
from frictionlab.sim.paper import (
    PAPER_ADAPTIVE,
    PAPER_COULOMB,
    PAPER_FIXED_COULOMB,
    PAPER_FIXED_LUGRE,
    PAPER_FRIEDLAND_PARK,
    PAPER_LUGRE,
)

__all__ = [
    "DESIGN_RATE",
    "DOB_BANDWIDTH",
    "DOB_STEPS_PER_TIME_CONSTANT",
    "LUGRE_OBSERVER_K",
    "SMOOTH_EPSILON",
    "default_compensator",
    "design_velocity",
    "lugre_parameters",
    "plant_terms",
    "static_map",
]

SMOOTH_EPSILON = 0.01
"""``adaptive-smooth``'s boundary layer, rad/s (``docs/chatter-free-compensation.md``)."""
DOB_BANDWIDTH = 5000.0
"""The DOB's Q-filter bandwidth, rad/s: README's table measures its limit cycle at 1.2
and 1.1 mrad max |e| on the Coulomb and LuGre plants (34 and diverging at 200 rad/s)."""
DOB_STEPS_PER_TIME_CONSTANT = 10
"""At least this many steps ``dt`` per Q-filter time constant ``1/wq``."""
LUGRE_OBSERVER_K = 1e-3
"""``lugre-observer``'s position-error gain, 1/s: its ``F_hat`` differs from the 1995
paper's by ``sigma1 k e``, 3e-5 of the ITAE PID's ``Kp`` at 62.8 rad/s (its docstring)."""
DESIGN_RATE = 1e4
"""Trace rate of the design motion, Hz (:func:`design_velocity`)."""

# The LuGre parameters an observer copies from a plant: LuGre's fields but its kind and
# its initial state (the observer starts from its own z_hat0).
_LUGRE_KEYS = tuple(name for name in LuGre.model_fields if name not in ("model", "z0"))
_STRIBECK_KEYS = ("Fc", "Fs", "ws")


def _parameters(friction: object) -> dict[str, Any]:
    """A friction model's declared parameters: its table (a model or a mapping)."""
    if isinstance(friction, Mapping):
        return dict(friction)
    return friction.model_dump()


def static_map(friction: object) -> dict[str, Any] | None:
    """The fixed compensation's static model of a plant's friction, as a table.

    The map (77) with the model's own ``Fc``, ``Fs``, ``ws`` and ``Fv`` where it declares
    the first three (``stribeck``, ``lugre``, ``elasto-plastic``, ``gms``: their
    steady-state curve), else Coulomb at the model's Coulomb level with its ``Fv``.

    Parameters
    ----------
    friction : FrictionModel
        The plant's friction model.

    Returns
    -------
    dict or None
        ``{"model": "stribeck" | "coulomb", ...}``; None when the model has no Coulomb
        level (``asymmetric``).

    Examples
    --------
    >>> from frictionlab.sim.paper import PAPER_LUGRE
    >>> static_map(PAPER_LUGRE)
    {'model': 'stribeck', 'Fc': 0.285, 'Fs': 0.335, 'ws': 0.01, 'Fv': 0.018}
    """
    params = _parameters(friction)
    fv = params.get("Fv", 0.0)
    if all(key in params for key in _STRIBECK_KEYS):
        return {"model": "stribeck", **{k: params[k] for k in _STRIBECK_KEYS}, "Fv": fv}
    try:
        level = friction.coulomb_level
    except (AttributeError, NotImplementedError):
        return None
    return {"model": "coulomb", "Fc": level, "Fv": fv}


def lugre_parameters(friction: object) -> dict[str, Any] | None:
    """The LuGre model of a plant whose friction declares every LuGre parameter.

    Parameters
    ----------
    friction : FrictionModel or mapping
        The plant's friction model, or its scenario table.

    Returns
    -------
    dict or None
        ``{"model": "lugre", "Fc", "Fs", "ws", "Fv", "sigma0", "sigma1"}`` from the
        plant's values (``lugre``, and ``elasto-plastic``, a LuGre with a pre-sliding
        zone); None for a model without them.

    Examples
    --------
    >>> from frictionlab.sim.paper import PAPER_COULOMB, PAPER_LUGRE
    >>> lugre_parameters(PAPER_LUGRE)["sigma0"], lugre_parameters(PAPER_COULOMB)
    (35000.0, None)
    """
    params = _parameters(friction)
    if not all(key in params for key in _LUGRE_KEYS):
        return None
    return {"model": "lugre", **{key: params[key] for key in _LUGRE_KEYS}}


def _no_lugre_message(model: object) -> str:
    keys = ", ".join(_LUGRE_KEYS)
    return (
        f"compensator lugre-observer: the plant's friction model {model!r} has no LuGre "
        f"parameters to copy; give the observer's LuGre model, "
        f'--set lugre-observer.friction="{{Fc = 0.285, Fs = 0.335, ws = 0.01, '
        f'sigma0 = 3.5e4, sigma1 = 0.1}}" (its parameters: {keys})'
    )


def plant_terms(friction: object) -> tuple[str, ...]:
    """The multi-parameter observer's regressor terms that a plant's friction declares.

    ``coulomb_positive`` and ``coulomb_negative`` for a model with ``Fc_pos`` and
    ``Fc_neg`` (``asymmetric``), else ``coulomb``; then, on a static model (no states),
    ``viscous`` where ``Fv > 0`` and ``offset`` where ``F0 != 0`` (not beside both
    per-direction levels, which absorb it while moving). A dynamic model (``lugre``,
    ``dahl``, ...) gets the Coulomb term alone, the paper's observer: the observer has
    no term for its pre-sliding, and on the paper's LuGre plant a viscous or an offset
    term estimated in the holds diverges (measured, RK4 at dt = 1e-5 s within 1 s).

    Examples
    --------
    >>> from frictionlab.friction.models import Coulomb
    >>> plant_terms(Coulomb(Fc=0.285, Fv=0.05))
    ('coulomb', 'viscous')
    """
    params = _parameters(friction)
    both = "Fc_pos" in params and "Fc_neg" in params
    terms = ["coulomb_positive", "coulomb_negative"] if both else ["coulomb"]
    if not friction.block_states():
        if params.get("Fv", 0.0) > 0.0:
            terms.append("viscous")
        if params.get("F0", 0.0) != 0.0 and not both:
            terms.append("offset")
    return tuple(terms)


def design_velocity(scenario) -> tuple[np.ndarray, np.ndarray]:
    """The design motion ``(t, w)``: the scenario's loop with its friction taken away.

    The scenario with friction ``Coulomb(Fc=0)`` and no compensation, simulated by the
    engine at its own step and integrator, the trace at :data:`DESIGN_RATE` (at most one
    sample a step, 1e6 samples a run): the motion the controller's design aims at, the
    friction exactly compensated.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    t, w : ndarray
        Times, s, and the velocity, rad/s.
    """
    from frictionlab.sim.engine import simulate

    free = scenario.with_values(
        {"friction": {"model": "coulomb", "Fc": 0.0}, "compensator": {"kind": "none"}}
    )
    settings = free.settings
    rate = min(DESIGN_RATE, 1.0 / settings.dt, 1e6 / settings.t_end)
    result = simulate(free, output_rate=rate)
    return np.asarray(result.t), np.asarray(result["w"])


def _observer_gains(scenario) -> tuple[float, float]:
    """``(K, L)`` of the scenario's own adaptive observer, else the paper's."""
    own = scenario.compensator
    design = own if own.kind == "adaptive" else PAPER_ADAPTIVE
    return float(design.K), float(design.L)


def default_compensator(
    kind: str, scenario, given: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """Compensator ``kind``'s parameters for ``scenario``'s plant without hand-given gains.

    From the paper's design or the plant, by the rules of :mod:`frictionlab.sim.defaults`
    (``docs/command-line.md`` has them as a table); ``frictionlab compare``, the tuning
    page and this function are one rule.

    Parameters
    ----------
    kind : str
        A registered compensator kind.
    scenario : Scenario
        The plant, friction, controller, reference and settings the compensator is for
        (its own compensator gives ``adaptive``'s gains when it is one).
    given : mapping, optional
        Values the caller sets on the table afterwards (``{"terms": [...]}``): a rule
        that depends on one of them reads it (``multi-parameter``'s gains follow its
        terms), and a parameter given is not derived (no error for a LuGre model the
        caller gives).

    Returns
    -------
    dict
        The compensator's scenario table, with ``kind``; a kind without a rule has only
        its ``kind`` (its class's defaults).

    Raises
    ------
    ParameterError
        ``lugre-observer`` on a plant without LuGre parameters and none given;
        ``multi-parameter`` with a viscous term, a design motion that never moves and
        no ``gamma`` given.

    Examples
    --------
    >>> import frictionlab as fl
    >>> base = fl.get_scenario("paper-lugre-62.8-none")
    >>> default_compensator("adaptive-smooth", base)
    {'kind': 'adaptive-smooth', 'K': 72.0, 'L': 1296.0, 'epsilon': 0.01}
    >>> default_compensator("dob", base)["bandwidth"]
    5000.0
    """
    COMPENSATORS.get(kind)  # an unknown kind: UnknownNameError listing the known ones
    given = dict(given or {})
    friction = scenario.friction
    if kind == "adaptive":
        return PAPER_ADAPTIVE.model_dump()
    if kind == "friedland-park":
        return PAPER_FRIEDLAND_PARK.model_dump()
    if kind == "fixed":
        if friction == PAPER_COULOMB:
            return PAPER_FIXED_COULOMB.model_dump()
        if friction == PAPER_LUGRE:
            return PAPER_FIXED_LUGRE.model_dump()
        static = static_map(friction)
        return {"kind": kind, "friction": static} if static is not None else {"kind": kind}
    if kind == "adaptive-smooth":
        K, L = _observer_gains(scenario)
        return {"kind": kind, "K": K, "L": L, "epsilon": SMOOTH_EPSILON}
    if kind == "multi-parameter":
        K, L = _observer_gains(scenario)
        terms = given.get("terms", plant_terms(friction))
        terms = (terms,) if isinstance(terms, str) else tuple(terms)
        table: dict[str, Any] = {"kind": kind, "terms": list(terms), "K": K}
        if "gamma" in given or any(t not in REGRESSOR_TERMS for t in terms):
            return table  # given, or terms the class's validation will name
        peak = 1.0  # |phi| of the levels and the offset: 1 wherever they act
        if "viscous" in terms:
            peak = float(np.max(design_velocity(scenario)[1] ** 2))
            if not peak > 0.0:
                raise ParameterError(
                    "compensator multi-parameter: the design motion never moves the axis "
                    "(w = 0 throughout), so the viscous gain L / max(w²) has no value; give "
                    "the gains, --set multi-parameter.gamma=[...], one per term"
                )
        table["gamma"] = [L / peak if term == "viscous" else L for term in terms]
        return table
    if kind == "lugre-observer":
        table = {"kind": kind, "k": LUGRE_OBSERVER_K}
        if "friction" in given:
            return table
        model = lugre_parameters(friction)
        if model is None:
            raise ParameterError(_no_lugre_message(getattr(friction, "model", friction)))
        table["friction"] = model
        return table
    if kind == "dob":
        steps = DOB_STEPS_PER_TIME_CONSTANT
        return {"kind": kind, "bandwidth": min(DOB_BANDWIDTH, 1.0 / (steps * scenario.settings.dt))}
    return {"kind": kind}
