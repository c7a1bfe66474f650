"""The LuGre-based friction observer of Canudas de Wit, Olsson, Åström & Lischinsky (1995).

The observer copies the LuGre bristle dynamics with its own (possibly misidentified)
parameters and drives the copy with the position error:

``z_hat' = w - sigma0 |w| z_hat / h(w) + k e``, ``h(w) = Fc + (Fs - Fc) exp(-(w/ws)²)``,
``F_hat = sigma0 z_hat + sigma1 (w - sigma0 |w| z_hat / h(w)) + Fv w``,

with ``e = r_f - theta`` the loop's tracking error.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal, NamedTuple

from pydantic import Field

from frictionlab._block import BlockKernel, Capabilities, State, block_function
from frictionlab.friction.models import LuGre
from frictionlab.friction.tables import exp_neg
from frictionlab.observers.compensators import COMPENSATORS, Compensator
from frictionlab.plant import Plant

__all__ = [
    "LuGreObserver",
    "lugre_observer_bristle_rate",
    "lugre_observer_derivative",
    "lugre_observer_output",
]


class LuGreObserverParams(NamedTuple):
    """The numbers of the observer's LuGre model and its gain."""

    sigma0: float  # N·m/rad
    sigma1: float  # N·m·s/rad
    Fv: float  # N·m·s/rad
    Fc: float  # N·m
    dF: float  # Fs - Fc, N·m
    inv_ws: float  # s/rad
    k: float  # 1/s


@block_function
def lugre_observer_bristle_rate_batch(sigma0, Fc, dF, inv_ws, z_hat, w):
    """:func:`lugre_observer_bristle_rate` with ``exp_neg`` (its batch form).

    ``math.exp`` is a call per run in the batch kernel's vectorised loop;
    :func:`~frictionlab.friction.tables.exp_neg` is arithmetic, within 2 ulp of it.
    """
    v = w * inv_ws
    h = Fc + dF * exp_neg(v * v)
    return w - sigma0 * abs(w) * z_hat / h


@block_function(batch=lugre_observer_bristle_rate_batch)
def lugre_observer_bristle_rate(sigma0, Fc, dF, inv_ws, z_hat, w):
    """The model's bristle rate ``w - sigma0 |w| z_hat / h(w)`` at ``z_hat``, rad/s."""
    v = w * inv_ws
    h = Fc + dF * math.exp(-v * v)
    return w - sigma0 * abs(w) * z_hat / h


@block_function
def lugre_observer_output(p, a, s, w):
    """``F_hat = sigma0 z_hat + sigma1 z_hat'_model + Fv w``, N·m (role ``output``)."""
    (z_hat,) = s
    rate = lugre_observer_bristle_rate(p.sigma0, p.Fc, p.dF, p.inv_ws, z_hat, w)
    return p.sigma0 * z_hat + p.sigma1 * rate + p.Fv * w


@block_function
def lugre_observer_derivative(p, a, s, w, u, e):
    """``(z_hat',)`` with ``z_hat' = bristle rate + k e`` (role ``derivative``)."""
    (z_hat,) = s
    return (lugre_observer_bristle_rate(p.sigma0, p.Fc, p.dF, p.inv_ws, z_hat, w) + p.k * e,)


@COMPENSATORS.register("lugre-observer")
class LuGreObserver(Compensator):
    """LuGre observer-based friction compensation, Canudas de Wit et al. (1995).

    ``z_hat' = w - sigma0 |w| z_hat / h(w) - k e_x``, ``e_x = theta - r_f``, and
    ``F_hat = sigma0 z_hat + sigma1 z_hat' + Fv w`` with the observer's own LuGre
    parameters (``h``, ``sigma0``, ``sigma1``, ``Fv = sigma2``).

    The error signal is the **position** tracking error: the 1995 paper's observer is
    ``dz_hat/dt = v - (|v|/g(v)) z_hat - k e`` with ``e = x - x_d`` the position error of
    its position-control law ``u = -H(p) e + F_hat``; the observation error
    ``z_tilde = z - z_hat`` then obeys ``z_tilde' = -sigma0 |v|/h(v) z_tilde + k e``, a
    passive map from ``e`` to ``z_tilde``, and the loop converges when the linear part
    is strictly positive real. This project's error is ``e = r_f - theta = -e_x``, so
    the compiled derivative adds ``+ k e``.

    One difference from the paper: the loop's ``output`` role receives no tracking error
    (``docs/blocks.md``), so ``F_hat`` uses the model's bristle rate at ``z_hat``
    without the ``- k e_x`` of the observer's own derivative: the paper's ``F_hat``
    is this one plus ``sigma1 k e``, a proportional term of gain ``sigma1 k`` N·m/rad
    (1e-4 N·m/rad for ``sigma1 = 0.1``, ``k = 1e-3``: 3e-5 of the paper's ITAE PID
    ``Kp = 3.27`` N·m/rad at 62.8 rad/s).

    Parameters
    ----------
    friction : LuGre
        The observer's model, ``Fc``, ``Fs``, ``ws``, ``Fv``, ``sigma0``, ``sigma1``
        (its ``z0`` is not used; see ``z_hat0``).
    k : float
        Gain of the position error in ``z_hat'``, 1/s, ``k >= 0`` (0: the model runs
        open loop, driven by the measured velocity only).
    z_hat0 : float
        Initial bristle-state estimate, rad.

    References
    ----------
    Canudas de Wit, C., Olsson, H., Åström, K. J. & Lischinsky, P. (1995), "A new model
    for control of systems with friction", IEEE Trans. Automatic Control 40(3),
    419–425, section on observer-based friction compensation.

    Examples
    --------
    >>> from frictionlab.friction.models import LuGre
    >>> obs = LuGreObserver(friction=LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018,
    ...                                    sigma0=3.5e4, sigma1=0.1), k=1e-3)
    >>> obs.block_params(None)[-1]
    0.001
    """

    kind: Literal["lugre-observer"] = "lugre-observer"
    friction: LuGre
    k: float = Field(ge=0, description="gain of the position error in z_hat', 1/s (>= 0)")
    z_hat0: float = Field(default=0.0, description="initial bristle-state estimate, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        module=__name__,
        functions={
            "output": "lugre_observer_output",
            "derivative": "lugre_observer_derivative",
        },
    )
    capabilities: ClassVar[Capabilities] = Capabilities(friction_state="z")

    def block_states(self) -> tuple[State, ...]:
        """The bristle-state estimate ``z_hat``."""
        return (State("z_hat", "rad", "LuGre bristle-state estimate"),)

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """``(z_hat0,)``."""
        return (float(self.z_hat0),)

    def block_params(self, plant: Plant | None) -> LuGreObserverParams:
        """``(sigma0, sigma1, Fv, Fc, Fs - Fc, 1/ws, k)``; the plant is not read."""
        f = self.friction
        return LuGreObserverParams(
            f.sigma0, f.sigma1, f.Fv, f.Fc, f.Fs - f.Fc, 1.0 / f.ws, float(self.k)
        )

    def block_arrays(self) -> tuple:
        """None."""
        return ()
