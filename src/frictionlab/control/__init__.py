"""ITAE prototypes (Graham–Lathrop), PID design (72), the reference pre-filter (73), the
open loop that drives a simulated axis by a measured input, and a drive's cascade
position loop (P position, P or PI velocity)."""

from frictionlab.control.cascade import Cascade
from frictionlab.control.itae import GRAHAM_LATHROP_STEP, itae_pid_gains, itae_polynomial
from frictionlab.control.open_loop import OpenLoop
from frictionlab.control.pid import ITAEPID, PID, AnyController

__all__ = [
    "GRAHAM_LATHROP_STEP",
    "ITAEPID",
    "PID",
    "AnyController",
    "Cascade",
    "OpenLoop",
    "itae_pid_gains",
    "itae_polynomial",
]
