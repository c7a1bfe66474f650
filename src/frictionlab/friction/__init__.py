"""Friction models (Coulomb, static Stribeck + viscous, LuGre) and their registry."""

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
    "FrictionModel",
    "LuGre",
    "StaticFriction",
    "StribeckViscous",
]
