"""The paper's simulation set-up (section 4, Table 2) and its built-in scenarios.

Values are Table 2's; the PID gains are derived by (72) from ``J`` and ``wn``, not
copied from the printed (78)/(80), which carry the paper's rounding.

Choices where the paper is silent (see ``docs/paper-notes.md``):

* the misidentified static map of the LuGre case keeps the true ``Fv = 0.018`` and
  ``ws = 0.01``; only ``Fc`` and ``Fs`` are 5 % high (0.299, 0.352), as the paper prints;
* the Friedland–Park observer uses ``g(w) = k|w|`` (``mu = 1``) with ``k = 36``, so that
  its error decays at 36 1/s, the natural frequency of the paper's adaptive design
  (K = 72, L = 1296 give ``wn = 36`` rad/s by (62)).
"""

from __future__ import annotations

from frictionlab._registry import Registry
from frictionlab.control.pid import ITAEPID
from frictionlab.errors import UnknownNameError, bounded_repr
from frictionlab.friction.models import Coulomb, LuGre, StribeckViscous
from frictionlab.observers.compensators import (
    AdaptiveObserver,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
)
from frictionlab.plant import Plant
from frictionlab.sim.scenario import PAPER_REFERENCE, Scenario, SimulationSettings

__all__ = [
    "PAPER_ADAPTIVE",
    "PAPER_COULOMB",
    "PAPER_FRIEDLAND_PARK",
    "PAPER_LUGRE",
    "PAPER_PLANT",
    "SCENARIOS",
    "get_scenario",
    "paper_scenario",
]

PAPER_PLANT = Plant(J=3.8623e-4)
PAPER_LUGRE = LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1)
PAPER_COULOMB = Coulomb(Fc=0.285)
PAPER_ADAPTIVE = AdaptiveObserver(K=72.0, L=1296.0)
PAPER_FRIEDLAND_PARK = FriedlandPark(k=36.0, mu=1.0)
# 5 % misidentified fixed compensation (section 4).
PAPER_FIXED_COULOMB = FixedCompensation(friction=Coulomb(Fc=0.299))
PAPER_FIXED_LUGRE = FixedCompensation(
    friction=StribeckViscous(Fc=0.299, Fs=0.352, ws=0.01, Fv=0.018)
)

PAPER_CASES = {
    "coulomb-62.8": (PAPER_COULOMB, 62.8),
    "lugre-62.8": (PAPER_LUGRE, 62.8),
    "lugre-220": (PAPER_LUGRE, 220.0),
}
MODES = ("none", "fixed", "adaptive", "friedland-park")
_PLANT_MODELS = {
    "coulomb": ("Coulomb", PAPER_FIXED_COULOMB),
    "lugre": ("LuGre", PAPER_FIXED_LUGRE),
}
"""Per plant friction model (its registered name): its name in the description and the
misidentified fixed compensation of section 4."""

SCENARIOS: Registry[Scenario] = Registry("scenario")
"""The built-in scenarios by name (``frictionlab scenarios`` lists them)."""


def paper_scenario(case: str, mode: str) -> Scenario:
    """The paper's closed loop for ``case`` (coulomb-62.8, lugre-62.8, lugre-220) and ``mode``.

    Parameters
    ----------
    case : str
        Friction model and PID bandwidth.
    mode : str
        ``none``, ``fixed``, ``adaptive`` or ``friedland-park``.

    References
    ----------
    Paper section 4 and Table 2.
    """
    if case not in PAPER_CASES:
        raise UnknownNameError(
            f"unknown paper case {bounded_repr(case)}; known: {', '.join(PAPER_CASES)}"
        )
    friction, wn = PAPER_CASES[case]
    model, fixed = _PLANT_MODELS[friction.model]
    compensators = {
        "none": NoCompensation(),
        "fixed": fixed,
        "adaptive": PAPER_ADAPTIVE,
        "friedland-park": PAPER_FRIEDLAND_PARK,
    }
    if mode not in compensators:
        raise UnknownNameError(f"unknown mode {bounded_repr(mode)}; known: {', '.join(MODES)}")
    return Scenario(
        name=f"paper-{case}-{mode}",
        description=(
            f"Paper section 4: {model} plant (Table 2), ITAE PID wn = {wn:g} rad/s with "
            f"pre-filter (72)-(73), square wave 0.02 rad at 0.1 Hz, compensation: {mode}."
        ),
        plant=PAPER_PLANT,
        friction=friction,
        controller=ITAEPID(wn=wn),
        compensator=compensators[mode],
        reference=PAPER_REFERENCE,
        settings=SimulationSettings(t_end=20.0, dt=1e-6),
    )


for _case in PAPER_CASES:
    for _mode in MODES:
        _s = paper_scenario(_case, _mode)
        SCENARIOS.add(_s.name, _s)


def get_scenario(name: str) -> Scenario:
    """The built-in scenario ``name`` (see ``frictionlab scenarios``).

    References
    ----------
    Paper section 4 and Table 2 (the built-in scenarios).
    """
    return SCENARIOS.get(name)
