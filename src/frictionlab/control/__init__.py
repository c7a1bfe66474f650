"""ITAE prototypes (Graham–Lathrop), PID design (72) and the reference pre-filter (73)."""

from frictionlab.control.itae import GRAHAM_LATHROP_STEP, itae_pid_gains, itae_polynomial
from frictionlab.control.pid import ITAEPID, PID, AnyController

__all__ = [
    "GRAHAM_LATHROP_STEP",
    "ITAEPID",
    "PID",
    "AnyController",
    "itae_pid_gains",
    "itae_polynomial",
]
