"""The mechanical plant ``J w' = -F(w) + u``, ``theta' = w`` of the paper's eq. (1)."""

from __future__ import annotations

from pydantic import Field

from frictionlab._params import Params

__all__ = ["Plant"]


class Plant(Params):
    """Rigid rotary axis with inertia ``J`` driven by torque ``u`` against friction ``F``.

    Parameters
    ----------
    J : float
        Total moment of inertia, kg·m², ``J > 0``. Table 2 of the paper: 3.8623e-4.
    theta0 : float
        Initial position, rad.
    w0 : float
        Initial angular velocity, rad/s.

    References
    ----------
    Paper eq. (1): ``J w' = -F(w) + u``.
    """

    J: float = Field(gt=0, description="moment of inertia, kg·m² (> 0)")
    theta0: float = Field(default=0.0, description="initial position, rad")
    w0: float = Field(default=0.0, description="initial angular velocity, rad/s")
