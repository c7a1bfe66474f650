"""The functions a sampled layout's generated module adds (``docs/sampled-control.md``).

:func:`sampled_glue` writes them for :func:`frictionlab.sim._codegen.loop_source`; the
discrete observer's step is imported from :mod:`frictionlab.observers._streaming_kernels`
(the function the streaming observers and the generated C share), not copied, and the
module names a hash of that source so an edit to it never meets a stale numba cache.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from frictionlab.errors import BlockCompositionError
from frictionlab.observers._streaming_kernels import S_U_PREV
from frictionlab.sim._codegen import LoopLayout
from frictionlab.sim._glue import unpack

__all__ = ["OBSERVER_SOURCE_HASH", "sampled_glue"]


def _source_hash(*modules: str) -> str:
    """A hash of the source files of ``modules`` (in the package): a generated module that
    calls their compiled functions names it, so an edit to them is a new module and never
    meets a stale numba cache (numba checks only the caller's file)."""
    digest = hashlib.sha256()
    for module in modules:
        digest.update((Path(__file__).parents[1] / module).read_bytes())
    return digest.hexdigest()[:20]


OBSERVER_SOURCE_HASH = _source_hash(
    "observers/_streaming_kernels.py", "observers/regressor.py", "sim/_sensor_kernels.py"
)


def sampled_glue(layout: LoopLayout, k: dict, c: dict, r: dict) -> str:
    """The sample-instant functions of a sampled layout (``docs/sampled-control.md``).

    ``controller_sample``: the controller's law at the measured ``(theta, w)``, its states
    advanced to the next sample by the explicit Euler step of their derivatives;
    ``observer_sample_ok`` / ``observer_step``: the discrete observer's own limit check and
    step (:mod:`frictionlab.observers._streaming_kernels`, imported, not copied), its
    stored previous input set to the held torque it is fed (the input of the whole
    interval under the zero-order hold), or a compensator without states evaluated at
    the sample; ``with_observer_states``: the
    compensator's states from the observer's state array, for the roles and the trace.
    """
    step, n_args, states = layout.sampled
    nf, nk, nc, nx = layout.n_friction, layout.n_controller, layout.n_compensator, layout.n_states
    i_k = 2 + nf
    i_c = i_k + nk
    if len(states) != nc:
        raise BlockCompositionError(
            f"compensator block: its discrete form gives {len(states)} states for {nc}"
        )
    kept = [f"x[{i}]" for i in range(i_k)]
    advanced = [f"x[{i_k + j}] + Ts * dk[{j}]" for j in range(nk)]
    rest = [f"x[{i}]" for i in range(i_c, nx)]
    if step:
        args = ", ".join(f"D[{i}]" for i in range(n_args))
        ok = "_c_sample_ok(w, u, limit)"
        observe = f"_c_step(z, {args}, w, u)"
        head = f"from frictionlab.observers._streaming_kernels import {step} as _c_step\n"
        head += "from frictionlab.observers._streaming_kernels import _sample_ok as _c_sample_ok\n"
        # The held torque is the input at both ends of the interval: the previous one too.
        prime = f"    z[{S_U_PREV}] = u\n"
    else:
        ok = "True"
        prime = ""
        observe = f"{c['output']}(P[4], P[5], (), w)"
        head = ""
    # The sensors' step (docs/sensor-effects.md), imported as the observer's is.
    head += "from frictionlab.sim._sensor_kernels import sensor_sample as _s_sample\n"
    with_states = ", ".join([*(f"x[{i}]" for i in range(i_c)), *states])
    from frictionlab.sim._sampled import H_TS

    return f'''
# the discrete observers' and the sensors' source: {OBSERVER_SOURCE_HASH}; their steps are
# compiled with their own options before this module's functions are (sim._sampled), and
# linked here
{head}

@njit(**_INLINE)
def controller_sample(x, t, t_mid, P, Ts, theta, w):
    r, r_dot = {r["value"]}(P[6], P[7], t, t_mid)
    u_p, e, r_f, dk = {k["control"]}(P[3], {unpack(i_k, nk)}, r, r_dot, theta, w)
    return u_p, ({", ".join([*kept, *advanced, *rest])},)


@njit(**_INLINE)
def next_instant(hold, t):
    """The first sample instant after ``t`` (s): ``n Ts``, ``Ts = hold[{H_TS}]``."""
    Ts = hold[{H_TS}]
    n = math.floor(t / Ts) + 1.0
    if n * Ts <= t:
        n += 1.0
    return n * Ts


@njit(**_INLINE)
def observer_sample_ok(w, u, limit):
    return {ok}


@njit(**_INLINE)
def observer_step(P, w, u):
    D = P[9]
    z = P[10]
{prime}    return {observe}


@njit(**_INLINE)
def observer_prime(P, u):
{prime.replace("z[", "P[10][") if prime else "    return None"}


@njit(**_INLINE)
def with_observer_states(x, P):
    D = P[9]
    z = P[10]
    return ({with_states},)
'''
