"""Friction models and their registry: Coulomb, static Stribeck + viscous, LuGre, and the
catalogue of ``docs/friction-models.md`` (Karnopp, Dahl, elasto-plastic, generalised
Maxwell-slip, Simscape's smooth Stribeck, asymmetric Coulomb, Coulomb with exact stick),
each one file.

Importing a model's module registers it in :data:`FRICTION_MODELS`.
"""

from frictionlab._lazy import imported_names
from frictionlab.friction.asymmetric import AsymmetricCoulomb
from frictionlab.friction.coulomb_stick import CoulombStick
from frictionlab.friction.dahl import Dahl
from frictionlab.friction.elasto_plastic import ElastoPlastic
from frictionlab.friction.gms import GMS_MAX_ELEMENTS, GeneralizedMaxwellSlip
from frictionlab.friction.karnopp import Karnopp
from frictionlab.friction.models import (
    FRICTION_MODELS,
    Coulomb,
    FrictionModel,
    LuGre,
    StaticFriction,
    StribeckViscous,
)
from frictionlab.friction.response import FrictionResponse, friction_response
from frictionlab.friction.tanh import SmoothStribeck

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
