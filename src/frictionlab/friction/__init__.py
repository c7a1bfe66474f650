"""Friction models and their registry; each model in its own module registers itself."""

from frictionlab.friction.coulomb_stick import CoulombStick
from frictionlab.friction.models import (
    FRICTION_MODELS,
    AnyFriction,
    Coulomb,
    FrictionModel,
    LuGre,
    StaticFriction,
    StribeckViscous,
)

__all__ = [
    "FRICTION_MODELS",
    "AnyFriction",
    "Coulomb",
    "CoulombStick",
    "FrictionModel",
    "LuGre",
    "StaticFriction",
    "StribeckViscous",
]
