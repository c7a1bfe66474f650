"""ITAE prototypes (Graham–Lathrop), PID design (72), the reference pre-filter (73), the
open loop that drives a simulated axis by a measured input, and a drive's cascade
position loop (P position, P or PI velocity)."""

from frictionlab._lazy import imported_names
from frictionlab.control.cascade import Cascade
from frictionlab.control.itae import GRAHAM_LATHROP_STEP, itae_pid_gains, itae_polynomial
from frictionlab.control.open_loop import OpenLoop
from frictionlab.control.pid import ITAEPID, PID, AnyController

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
