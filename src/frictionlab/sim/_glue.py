"""The glue of a generated loop module: the unrolled functions of ``docs/blocks.md``.

:func:`glue_source` writes, for a :class:`~frictionlab.sim._codegen.LoopLayout` and the
generated names of its blocks' roles, the text of ``rhs``, ``rk4_step``, ``record``, the
switch and jump functions and the small helpers the integrator templates call; the one
place that knows where each block's states sit in the loop's state ``x``.
:mod:`frictionlab.sim._codegen` puts it into the module it writes (and
:mod:`frictionlab.sim._sampled_source` the sampled loop's part).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from frictionlab.sim._codegen import LoopLayout

__all__ = ["glue_source", "unpack"]


def unpack(first: int, count: int) -> str:
    if count == 0:
        return "()"
    return "(" + ", ".join(f"x[{first + i}]" for i in range(count)) + ",)"


def glue_source(
    layout: LoopLayout, f: dict, k: dict, c: dict, r: dict, step: str, *, rhs_inline: bool
) -> str:
    """The unrolled loop functions of ``docs/blocks.md`` for ``layout``; ``step`` is the
    name of the options ``rk4_step`` is compiled with (``_INLINE`` for the batch kernel,
    whose loop over runs vectorises only with nothing called in it: ``rhs`` is inlined
    there too); ``rhs_inline``: :data:`frictionlab.sim._codegen.RHS_INLINE`."""
    rhs_options = "_INLINE" if rhs_inline or step == "_INLINE" else "_OPTIONS"
    nf, nk, nc, nx = layout.n_friction, layout.n_controller, layout.n_compensator, layout.n_states
    i_f, i_k = 2, 2 + nf
    i_c = i_k + nk
    d_f = [f"df[{i}]" for i in range(nf)]
    d_k = [f"dk[{i}]" for i in range(nk)]
    d_c = [f"dc[{i}]" for i in range(nc)]
    stuck_branch = (
        "    if stuck == 1:\n"
        "        F = u\n"
        "        dw = 0.0\n"
        "        dth = 0.0\n"
        "    else:\n"
        "        dw = (u - F) * pp[1]\n"
        "        dth = w\n"
        if layout.stick
        else "    dw = (u - F) * pp[1]\n    dth = w\n"
    )
    if layout.sampled:  # held between samples: the controller's and observer's states too
        d_k = ["0.0"] * nk
        d_c = ["0.0"] * nc
    dx = ", ".join(["dth", "dw", *d_f, *d_k, *d_c])
    tup = lambda expr: ", ".join(expr.format(i=i) for i in range(nx))  # noqa: E731
    stick_level = f"{f['stick']}(P[1])" if layout.stick else "math.inf"
    switches = _switches_body(layout, f, c)
    jumps, jumping = _jumps_body(layout, f, c)
    sc_ = unpack(i_c, nc)
    # A role the block lacks is absent: the glue stands in (NaN: no such estimate).
    estimate = f"{c['estimate']}(P[4], P[5], {sc_}, x[1])" if "estimate" in c else "math.nan"
    velocity = f"{c['velocity']}(P[4], P[5], {sc_})" if "velocity" in c else "math.nan"
    next_jump = f"{r['next_jump']}(P[6], P[7], t)" if "next_jump" in r else "math.inf"
    if layout.sampled:  # the sample instants are hard stops of dopri5 too
        next_jump = f"min({next_jump}, next_instant(P[8], t))"
    if layout.sampled:
        unpacking = "pp, pf, af, pk, pc, ac, pr, ar, hold, D, z, sensor = P"
        torque = "    F_hat = hold[1]\n    u = hold[0]\n"
        compensator_derivative = ""
    else:
        unpacking = "pp, pf, af, pk, pc, ac, pr, ar = P"
        torque = f"    F_hat = {c['output']}(pc, ac, sc, w)\n    u = u_p + F_hat\n"
        compensator_derivative = (
            f"    dc = {c['derivative'] + '(pc, ac, sc, w, u, e)' if 'derivative' in c else '()'}\n"
        )
    return f'''
NX = {nx}
I_FRICTION = {i_f}
N_FRICTION = {nf}
I_CONTROLLER = {i_k}
I_COMPENSATOR = {i_c}
HAS_STICK = {layout.stick}
N_SWITCH = {layout.n_switches}
HAS_JUMP = {"jump" in f or "jump" in c}


@njit(**{rhs_options})
def rhs(x, t, t_mid, P, stuck):
    {unpacking}
    theta = x[0]
    w = x[1]
    sf = {unpack(i_f, nf)}
    sk = {unpack(i_k, nk)}
    sc = {unpack(i_c, nc)}
    r, r_dot = {r["value"]}(pr, ar, t, t_mid)
    u_p, e, r_f, dk = {k["control"]}(pk, sk, r, r_dot, theta, w)
{torque}\
    F, df = {f["force"]}(pf, af, sf, w, u)
{compensator_derivative}\
{stuck_branch}    return ({dx},), r, r_f, F, F_hat, u, e


@njit(**_INLINE)
def tracking_error(x, t, t_mid, P):
    r, r_dot = {r["value"]}(P[6], P[7], t, t_mid)
    return {k["error"]}(P[3], {unpack(i_k, nk)}, r, x[0])


@njit(**_INLINE)
def coulomb_estimate(x, P):
    return {estimate}


@njit(**_INLINE)
def velocity_estimate(x, P):
    return {velocity}


@njit(**_INLINE)
def stick_level(P):
    return {stick_level}


@njit(**_INLINE)
def switches_into(x, P, g):
    """The declared switching functions at state ``x`` into ``g[:N_SWITCH]``."""
{switches}

@njit(**_INLINE)
def switch_jumps(k):
    """Whether declared switch ``k`` has a jump (its block's role ``jump``)."""
    return {jumping}


@njit(**_INLINE)
def jump_into(x, P, k):
    """The jump of declared switch ``k`` applied to the state array ``x`` (in place)."""
{jumps}

@njit(**_INLINE)
def next_jump(P, t):
    return {next_jump}


@njit(**_INLINE)
def as_tuple(a):
    return ({tup("a[{i}]")},)


@njit(**_INLINE)
def nonfinite_probe(x):
    """0.0 when every component of ``x`` is finite, NaN when one is not (``v * 0.0`` is
    NaN for an infinite or NaN ``v``; a sum of zeros cannot overflow, as the state's own
    sum could with every component finite)."""
    return {" + ".join(f"x[{i}] * 0.0" for i in range(nx))}


@njit(**_INLINE)
def axpy(x, k, h):
    return ({tup("x[{i}] + h * k[{i}]")},)


@njit(**_INLINE)
def with_velocity(x, w):
    return ({", ".join(["x[0]", "w", *[f"x[{i}]" for i in range(2, nx)]])},)


@njit(**{step})
def rk4_step(x, t, dt, P, stuck):
    tm = t + 0.5 * dt
    k1 = rhs(x, t, tm, P, stuck)[0]
    k2 = rhs(axpy(x, k1, 0.5 * dt), tm, tm, P, stuck)[0]
    k3 = rhs(axpy(x, k2, 0.5 * dt), tm, tm, P, stuck)[0]
    k4 = rhs(axpy(x, k3, dt), t + dt, tm, P, stuck)[0]
    h6 = dt / 6.0
    return ({tup("x[{i}] + h6 * (k1[{i}] + 2.0 * (k2[{i}] + k3[{i}]) + k4[{i}])")},)


@njit(**_OPTIONS)
def rk4_step_crossing(x, t, dt, P, stuck, sign0):
    """``rk4_step`` and whether ``w`` left the sign ``sign0`` at a stage or at the end."""
    tm = t + 0.5 * dt
    k1 = rhs(x, t, tm, P, stuck)[0]
    x2 = axpy(x, k1, 0.5 * dt)
    k2 = rhs(x2, tm, tm, P, stuck)[0]
    x3 = axpy(x, k2, 0.5 * dt)
    k3 = rhs(x3, tm, tm, P, stuck)[0]
    x4 = axpy(x, k3, dt)
    k4 = rhs(x4, t + dt, tm, P, stuck)[0]
    h6 = dt / 6.0
    x_new = ({tup("x[{i}] + h6 * (k1[{i}] + 2.0 * (k2[{i}] + k3[{i}]) + k4[{i}])")},)
    crossed = x2[1] * sign0 <= 0.0 or x3[1] * sign0 <= 0.0 or x4[1] * sign0 <= 0.0
    return x_new, crossed or x_new[1] * sign0 <= 0.0


@njit(**_OPTIONS)
def record(out, row, x, t, t_mid, P, stuck):
    dx, r, r_f, F, F_hat, u, e = rhs(x, t, t_mid, P, stuck)
    out[row, 0] = t
    out[row, 1] = r
    out[row, 2] = r_f
    out[row, 3] = x[0]
    out[row, 4] = x[1]
    out[row, 5] = velocity_estimate(x, P)
    out[row, 6] = coulomb_estimate(x, P)
    out[row, 7] = F
    out[row, 8] = F_hat
    out[row, 9] = u
    out[row, 10] = r_f - x[0]
{"".join(f"    out[row, {11 + i}] = x[{i_f + i}]{chr(10)}" for i in range(nf))}\
{"".join(f"    out[row, {11 + nf + i}] = x[{i_c + i}]{chr(10)}" for i in range(nc))}'''


def _switches_body(layout: LoopLayout, f: dict, c: dict) -> str:
    """Body of ``switches_into``: each block's ``switch`` tuple copied into ``g``."""
    lines = []
    first = 0
    i_c = 2 + layout.n_friction + layout.n_controller
    for role_names, count, i_state, n_state, p, a in (
        (f, layout.n_switch_friction, 2, layout.n_friction, "P[1]", "P[2]"),
        (c, layout.n_switch_compensator, i_c, layout.n_compensator, "P[4]", "P[5]"),
    ):
        if count == 0:
            continue
        name = f"g{first}"
        state = unpack(i_state, n_state)
        lines.append(f"    {name} = {role_names['switch']}({p}, {a}, {state}, x[1])")
        lines += [f"    g[{first + i}] = {name}[{i}]" for i in range(count)]
        first += count
    return "\n".join(lines) + "\n" if lines else "    return None\n"


def _jumps_body(layout: LoopLayout, f: dict, c: dict) -> tuple[str, str]:
    """Body of ``jump_into`` (each block's ``jump`` state written back into ``x``) and the
    condition of ``switch_jumps`` on ``k``."""
    lines, conditions = [], []
    first = 0
    i_c = 2 + layout.n_friction + layout.n_controller
    for role_names, count, i_state, n_state, p, a in (
        (f, layout.n_switch_friction, 2, layout.n_friction, "P[1]", "P[2]"),
        (c, layout.n_switch_compensator, i_c, layout.n_compensator, "P[4]", "P[5]"),
    ):
        if count and "jump" in role_names:
            state = unpack(i_state, n_state)
            lines.append(f"    if {first} <= k < {first + count}:")
            lines.append(f"        s = {role_names['jump']}({p}, {a}, {state}, x[1], k - {first})")
            lines += [f"        x[{i_state + i}] = s[{i}]" for i in range(n_state)]
            conditions.append(f"{first} <= k < {first + count}")
        first += count
    lines.append("    return None")
    return "\n".join(lines) + "\n", " or ".join(conditions) or "False"
