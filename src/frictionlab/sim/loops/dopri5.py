# ruff: noqa: F821
"""Dormand–Prince 5(4) with step control, dense output and located switching events.

Over 500 lines: one integrator, its tableau and its event logic, which the code
generator copies whole into each loop module; split, its parts would not read alone.

A loop template (``docs/generated.md``): never imported; the engine's code generator
copies its top-level functions and constants into each generated loop module, where the
names ``NX``, ``rhs``, ``as_tuple``, ``next_jump``, ``stick_level``, ``coulomb_estimate``,
``record``, ``N_SWITCH`` and ``switches_into`` (the blocks' declared switching functions),
``HAS_JUMP``, ``switch_jumps`` and ``jump_into`` (their jumps) are defined, and decorates
every function with ``njit``.

The method (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed.,
II.4–II.6): the 7-stage FSAL pair, the error of the 4th-order embedded solution in the
RMS norm scaled by ``atol + rtol max(|y_n|, |y_n+1|)``, Hairer's PI step controller
(``beta = 0.04``, safety 0.9, factor in [0.2, 10]), and Shampine's free 4th-order
continuous extension (the ``P`` matrix of scipy's ``RK45``) for the trace and events.

The right-hand side of the closed loop is only piecewise smooth. Each discontinuity is
an event located inside the step, and the step is redone to end exactly there, so no
step integrates across one (which would cut the method to first order), but for a
declared surface both sides push onto (below). Every switching function is sampled on
the dense solution at the step's ends and quarter points; a part whose samples come as
close to zero as the function's change nearby is bisected (:func:`d5_scan`), so a double
crossing between two samples is found; the first sign change is located by the one root
finder :func:`d5_root`:

* **declared switches** (``switches_into``: Karnopp's band edges, GMS element stick/slip,
  the chatter-free observer's layer). Each has a side (``gside``); after its crossing
  the run steps over it by the shortest Euler step of rounding size
  (:func:`d5_cross`), so the next step's stages see the new side. A switch with a jump
  (``switch_jumps``: GMS's element modes) has its block's state jump at the located
  root instead (:func:`d5_jump`), and one found on its other side after another event
  (a slipping GMS element at the reversal of ``w``) jumps at that event
  (:func:`d5_settle`). One that changes sign again at once (both sides push onto it: a
  sliding mode) is *free*, left to the error control, until it keeps one sign over a
  whole step. A step rejected by the error control with a declared switch inside is
  retried up to the switch.

* **sign of w.** Each step carries a *branch* ``mode`` = +1 / -1: every stage state's
  ``w`` is held on that side of zero (``±D5_TINY`` where a stage overshoots), so every
  ``sgn(w)`` the blocks evaluate is the branch's. When the dense solution's ``w``
  changes sign inside an accepted step, the crossing is found on the continuous
  extension, the step is redone to end there, and the branch flips.
* **sliding** (Filippov 1988, *Differential equations with discontinuous right-hand
  sides*, §2.4). If at a zero of ``w`` both branches drive ``w`` back to it (a Coulomb
  plant below breakaway, a relay compensator weaker than the friction), the loop slides
  on ``w = 0``: ``mode`` 2, ``w`` held at exactly 0 and each stage's derivative the
  convex combination ``a f+ + (1 - a) f-`` of the two branches with the ``a`` in [0, 1]
  that makes ``w' = 0``. The slide ends where one branch stops pointing back
  (``max(w'+, -w'-)`` reaching 0, located on the dense solution); the run leaves on
  that branch. ``mode`` 0 (*free*: true ``sgn(w)``, nothing located, the error control
  alone) is kept for the degenerate cases, a start at rest with ``w' = 0`` on both
  branches or a zero of ``w`` that cannot be reached by a step.
* **stick / slip** (a friction model with ``stick_level(P) < inf``): in slip, ``w``
  reaching 0 with ``|u| <= stick_level`` sets ``stuck = 1`` and ``w = 0`` exactly; in
  stick, ``|u|`` rising above the level is located on the dense solution and the run
  slips from there on the branch ``sgn(u)``.
* **reference jumps**: no step crosses ``next_jump(P, t)``; a step lands on it exactly
  and the next one starts there with ``t_mid`` inside the new segment.

Metrics are integrated on each accepted step with Simpson's rule from the step's two
ends and its dense midpoint (the integrand ``|e|`` is smooth between events up to the
zeros of ``e``); maxima and the ``a_c_hat`` band are sampled at the ends and midpoint.

Entry point: :func:`run_dopri5`. It is resumable: the whole integrator state lives in
``work``, so the engine can call it in chunks (``t_stop``) for progress and Ctrl-C, and
the result does not depend on the chunk boundaries.
"""

import math

import numpy as np

# Butcher tableau of Dormand & Prince (1980), HNW Table II.5.2.
D5_C2 = 0.2
D5_C3 = 0.3
D5_C4 = 0.8
D5_C5 = 8.0 / 9.0
D5_A21 = 0.2
D5_A31 = 3.0 / 40.0
D5_A32 = 9.0 / 40.0
D5_A41 = 44.0 / 45.0
D5_A42 = -56.0 / 15.0
D5_A43 = 32.0 / 9.0
D5_A51 = 19372.0 / 6561.0
D5_A52 = -25360.0 / 2187.0
D5_A53 = 64448.0 / 6561.0
D5_A54 = -212.0 / 729.0
D5_A61 = 9017.0 / 3168.0
D5_A62 = -355.0 / 33.0
D5_A63 = 46732.0 / 5247.0
D5_A64 = 49.0 / 176.0
D5_A65 = -5103.0 / 18656.0
D5_B1 = 35.0 / 384.0
D5_B3 = 500.0 / 1113.0
D5_B4 = 125.0 / 192.0
D5_B5 = -2187.0 / 6784.0
D5_B6 = 11.0 / 84.0
D5_C = np.array([0.0, D5_C2, D5_C3, D5_C4, D5_C5, 1.0, 1.0])
D5_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [D5_A21, 0.0, 0.0, 0.0, 0.0, 0.0],
        [D5_A31, D5_A32, 0.0, 0.0, 0.0, 0.0],
        [D5_A41, D5_A42, D5_A43, 0.0, 0.0, 0.0],
        [D5_A51, D5_A52, D5_A53, D5_A54, 0.0, 0.0],
        [D5_A61, D5_A62, D5_A63, D5_A64, D5_A65, 0.0],
        [D5_B1, 0.0, D5_B3, D5_B4, D5_B5, D5_B6],
    ]
)
"""Rows 2..7 of the tableau; row 7 is the 5th-order solution ``b`` (FSAL)."""
# Error coefficients b - b_hat of the embedded 4th-order solution.
D5_E1 = 71.0 / 57600.0
D5_E3 = -71.0 / 16695.0
D5_E4 = 71.0 / 1920.0
D5_E5 = -17253.0 / 339200.0
D5_E6 = 22.0 / 525.0
D5_E7 = -1.0 / 40.0
# Shampine's continuous extension: b_i(s) = s (P_i1 + s (P_i2 + s (P_i3 + s P_i4))).
D5_P12 = -8048581381.0 / 2820520608.0
D5_P13 = 8663915743.0 / 2820520608.0
D5_P14 = -12715105075.0 / 11282082432.0
D5_P32 = 131558114200.0 / 32700410799.0
D5_P33 = -68118460800.0 / 10900136933.0
D5_P34 = 87487479700.0 / 32700410799.0
D5_P42 = -1754552775.0 / 470086768.0
D5_P43 = 14199869525.0 / 1410260304.0
D5_P44 = -10690763975.0 / 1880347072.0
D5_P52 = 127303824393.0 / 49829197408.0
D5_P53 = -318862633887.0 / 49829197408.0
D5_P54 = 701980252875.0 / 199316789632.0
D5_P62 = -282668133.0 / 205662961.0
D5_P63 = 2019193451.0 / 616988883.0
D5_P64 = -1453857185.0 / 822651844.0
D5_P72 = 40617522.0 / 29380423.0
D5_P73 = -110615467.0 / 29380423.0
D5_P74 = 69997945.0 / 29380423.0
# Hairer's PI controller (dopri5.f): exponents and limits of the step factor.
D5_BETA = 0.04
D5_EXPO = 0.2 - 0.04 * 0.75
D5_SAFETY = 0.9
D5_FAC_MIN = 0.2
D5_FAC_MAX = 10.0
D5_SAMPLES = 4
"""Equal parts of each accepted step at whose ends every switching function is sampled."""
D5_SLOPE_SAFETY = 2.0
"""A part whose two samples ``f_a, f_b`` (same sign) have ``|f_a| + |f_b|`` at most this
times the largest change of ``f`` over it and its neighbours is bisected (the function
could reach zero and turn back inside it)."""
D5_MAX_DEPTH = 8
"""Bisections of a part at most (``1 / (D5_SAMPLES 2^D5_MAX_DEPTH)`` of the step)."""
D5_ROUNDING = 16.0 * 2.220446049250313e-16
"""Steps shorter than this times ``max(|t|, 1)`` are rounding (16 machine epsilons)."""
D5_CROSS_NORM = 100.0
"""Longest Euler step across a located declared switch, in units of the error norm of
the state change (:func:`d5_cross`); measured gaps were up to 4 units (the toy band loop
of ``tests/sim/test_switch_surfaces.py``). The step's own error is second order in its
length, which is of rounding size (1e-13 s there)."""
D5_TINY = 1e-300
"""|w| of a stage state held on its branch's side of zero (sgn sees the branch)."""
D5_SLIDE_MIN = 1e-280
"""Least |w'| on each side of ``w = 0`` read as a sliding condition: a smooth dependence
on the ``±D5_TINY`` offset (Lipschitz constant below 1e20) stays under it."""

# Layout of ``work`` after the NX states.
D5_W_T = 0
D5_W_H = 1
D5_W_MODE = 2
D5_W_STUCK = 3
D5_W_ROW = 4
D5_W_FACOLD = 5
D5_W_STARTED = 6
D5_W_LAST_SIGN = 7
D5_W_LAST_SWITCH = 8
D5_W_REVERSALS = 9
D5_N_WORK = 10
"""``work`` holds ``NX + D5_N_WORK + N_SWITCH`` numbers: the last, each declared switch's
side (+1, -1; 0: free, stepped across under error control until it keeps one sign over
a whole step)."""
# Layout of ``metrics`` (the first five as the RK4 kernel's).
D5_M_ITAE = 0
D5_M_IAE = 1
D5_M_ISE = 2
D5_M_MAXABS = 3
D5_M_MAXW = 4
D5_M_AC_TARGET = 5
D5_M_AC_OVERSHOOT = 6
D5_M_AC_LAST_OUT = 7
D5_M_AC_TOWARD = 8
D5_M_AC_BAND = 9
D5_M_AC_DISTANCE = 10
D5_N_METRICS = 11
# Layout of ``stats`` (int64 counters).
D5_S_ACCEPTED = 0
D5_S_REJECTED = 1
D5_S_RHS = 2
D5_S_SIGN = 3
D5_S_STICK = 4
D5_S_SLIP = 5
D5_S_JUMPS = 6
D5_S_FREE = 7
D5_S_FORCED = 8
D5_S_SLIDE = 9
D5_S_UNSLIDE = 10
D5_S_SWITCH = 11
D5_S_SWITCH_FREE = 12
D5_N_STATS = 13
# Kinds of logged events (``events[i] = (t, kind, mode after)``).
D5_EV_SIGN = 1.0
D5_EV_STICK = 2.0
D5_EV_SLIP = 3.0
D5_EV_FREE = 5.0
D5_EV_SLIDE = 6.0
D5_EV_UNSLIDE = 7.0
D5_EV_SWITCH = 8.0
D5_EV_SWITCH_FREE = 9.0
D5_STATUS_OK = 0
D5_STATUS_STEP_UNDERFLOW = 2


def d5_rhs_into(ys, t, t_mid, P, stuck, K, i):
    """``K[i] = f(ys, t)``; returns ``(u, e)`` there."""
    res = rhs(as_tuple(ys), t, t_mid, P, stuck)
    dx = res[0]
    for j in range(NX):
        K[i, j] = dx[j]
    return res[5], res[6]


def d5_signals(ys, t, t_mid, P, stuck):
    """``(w', u, e, F, F_hat)`` at state ``ys``."""
    res = rhs(as_tuple(ys), t, t_mid, P, stuck)
    return res[0][1], res[5], res[6], res[3], res[4]


def d5_filippov(dp, dm):
    """Weight ``a`` of the ``w > 0`` branch with ``a dp + (1 - a) dm = 0``, in [0, 1]."""
    if dm - dp <= 0.0:
        return 0.5
    return min(max(dm / (dm - dp), 0.0), 1.0)


def d5_stage(ys, t, t_mid, P, stuck, mode, K, i, S):
    """``K[i] = f(ys, t)`` on branch ``mode`` (``ys`` is scratch, ``S`` a (2, NX) one).

    Returns ``(u, e, w'+, w'-)``: on a branch both ``w'`` are its own; sliding, the two
    branches' (and ``K[i]`` their Filippov combination).
    """
    if mode == 2:
        ys[1] = D5_TINY
        up, e = d5_rhs_into(ys, t, t_mid, P, stuck, S, 0)
        ys[1] = -D5_TINY
        um, e = d5_rhs_into(ys, t, t_mid, P, stuck, S, 1)
        dp = S[0, 1]
        dm = S[1, 1]
        a = d5_filippov(dp, dm)
        for j in range(NX):
            K[i, j] = a * S[0, j] + (1.0 - a) * S[1, j]
        K[i, 0] = 0.0  # theta' = w = 0 (the branches' +-D5_TINY would creep)
        K[i, 1] = 0.0
        return a * up + (1.0 - a) * um, e, dp, dm
    if mode == 1 and ys[1] <= 0.0:
        ys[1] = D5_TINY
    elif mode == -1 and ys[1] >= 0.0:
        ys[1] = -D5_TINY
    # rhs itself here, not through d5_rhs_into: the hot path keeps one call level.
    res = rhs(as_tuple(ys), t, t_mid, P, stuck)
    dx = res[0]
    for j in range(NX):
        K[i, j] = dx[j]
    return res[5], res[6], dx[1], dx[1]


def d5_weights(s, bw):
    """Weights ``b_i(s)`` of the continuous extension at ``s`` in [0, 1], into ``bw``."""
    bw[0] = s * (1.0 + s * (D5_P12 + s * (D5_P13 + s * D5_P14)))
    bw[2] = s * s * (D5_P32 + s * (D5_P33 + s * D5_P34))
    bw[3] = s * s * (D5_P42 + s * (D5_P43 + s * D5_P44))
    bw[4] = s * s * (D5_P52 + s * (D5_P53 + s * D5_P54))
    bw[5] = s * s * (D5_P62 + s * (D5_P63 + s * D5_P64))
    bw[6] = s * s * (D5_P72 + s * (D5_P73 + s * D5_P74))


def d5_dense(y, K, h, bw, out, j0, j1):
    """States ``j0 .. j1 - 1`` of the dense solution at the weights ``bw`` into ``out``.

    The one dense-output routine: :func:`d5_weights` gives ``bw`` for ``s``.
    """
    for j in range(j0, j1):
        out[j] = y[j] + h * (
            bw[0] * K[0, j] + bw[2] * K[2, j] + bw[3] * K[3, j]
            + bw[4] * K[4, j] + bw[5] * K[5, j] + bw[6] * K[6, j]
        )  # fmt: skip


def d5_branch_state(y, mode, ys):
    """``ys = y`` with ``w`` on the branch ``mode``'s side of zero (as every stage)."""
    for j in range(NX):
        ys[j] = y[j]
    if mode == 1 and ys[1] <= 0.0:
        ys[1] = D5_TINY
    elif mode == -1 and ys[1] >= 0.0:
        ys[1] = -D5_TINY


def d5_sides(y, mode, P, gside, gs, ys, rearm):
    """Each armed switch's side at ``y`` on branch ``mode`` (``rearm``: the free ones too)."""
    d5_branch_state(y, mode, ys)
    switches_into(as_tuple(ys), P, gs)
    for k in range(N_SWITCH):
        if gside[k] != 0.0 or rearm:
            gside[k] = 1.0 if gs[k] > 0.0 else -1.0 if gs[k] < 0.0 else 0.0


def d5_funcs(kind, y, K, h, s, bw, yd, t, t_mid, P, lev, mode, gside, gs, vals, stats):
    """Every switching function on the dense solution at ``t + s h``; an event where < 0.

    ``vals[0]`` is the phase's: ``kind`` 0 (branch ``mode``) ``mode w``; 1 (stick)
    ``level - |u|``; 2 (sliding) ``-max(w'+, -w'-)``; 3 (free) 1. ``vals[1 + k]`` is the
    declared switch ``k`` times its side (1 while it is free), ``gs`` the raw values.
    """
    d5_weights(s, bw)
    if N_SWITCH > 0 or kind == 1 or kind == 2:
        d5_dense(y, K, h, bw, yd, 0, NX)
    elif kind == 0:
        d5_dense(y, K, h, bw, yd, 1, 2)
    ts = t + s * h
    if kind == 0:
        vals[0] = mode * yd[1]
    elif kind == 1:
        vals[0] = lev - abs(d5_signals(yd, ts, t_mid, P, 1)[1])
        stats[D5_S_RHS] += 1
    elif kind == 2:
        w = yd[1]
        yd[1] = D5_TINY
        dp = d5_signals(yd, ts, t_mid, P, 0)[0]
        yd[1] = -D5_TINY
        dm = d5_signals(yd, ts, t_mid, P, 0)[0]
        yd[1] = w
        vals[0] = -max(dp, -dm)
        stats[D5_S_RHS] += 2
    else:
        vals[0] = 1.0
    if N_SWITCH > 0:
        switches_into(as_tuple(yd), P, gs)
        for k in range(N_SWITCH):
            vals[1 + k] = gside[k] * gs[k] if gside[k] != 0.0 else 1.0


def d5_root(f, kind, y, K, h, lo, flo, hi, fhi, bw, yd, t, t_mid, P, lev, mode, gside, gs,
            vals, stats):  # fmt: skip
    """First ``s`` in ``[lo, hi]`` where ``vals[f] < 0`` (``flo >= 0 > fhi``): the one root
    finder (Illinois regula falsi on the dense solution, to 4e-16 of the step)."""
    side = 0
    for _ in range(200):
        if hi - lo <= 4e-16:
            break
        s = hi - fhi * (hi - lo) / (fhi - flo)
        if not (lo < s < hi):
            s = 0.5 * (lo + hi)
        d5_funcs(kind, y, K, h, s, bw, yd, t, t_mid, P, lev, mode, gside, gs, vals, stats)
        v = vals[f]
        if v < 0.0:
            hi, fhi = s, v
            if side == 1:
                flo *= 0.5
            side = 1
        else:
            lo, flo = s, v
            if side == -1:
                fhi *= 0.5
            side = -1
    return hi


def d5_refine(f, slope, lo, flo, hi, fhi, R, kind, y, K, h, bw, yd, t, t_mid, P, lev, mode,
              gside, gs, vals, stats):  # fmt: skip
    """Bisect ``[lo, hi]`` (``flo, fhi >= 0``) where ``vals[f]`` could reach zero at the
    slope ``slope`` per unit ``s``; the first root found (:func:`d5_root`), else -1."""
    R[0, 0] = lo
    R[0, 1] = flo
    R[0, 2] = hi
    R[0, 3] = fhi
    R[0, 4] = 0.0
    n = 1
    while n > 0:
        n -= 1
        a = R[n, 0]
        fa = R[n, 1]
        b = R[n, 2]
        fb = R[n, 3]
        depth = R[n, 4]
        if fa + fb > slope * (b - a) or depth >= D5_MAX_DEPTH:
            continue
        m = 0.5 * (a + b)
        d5_funcs(kind, y, K, h, m, bw, yd, t, t_mid, P, lev, mode, gside, gs, vals, stats)
        fm = vals[f]
        if fm < 0.0:
            return d5_root(f, kind, y, K, h, a, fa, m, fm, bw, yd, t, t_mid, P, lev, mode,
                           gside, gs, vals, stats)  # fmt: skip
        # The right half below the left, so that the left (earlier) one is searched first.
        R[n, 0] = m
        R[n, 1] = fm
        R[n, 2] = b
        R[n, 3] = fb
        R[n, 4] = depth + 1.0
        R[n + 1, 0] = a
        R[n + 1, 1] = fa
        R[n + 1, 2] = m
        R[n + 1, 3] = fm
        R[n + 1, 4] = depth + 1.0
        n += 2
    return -1.0


def d5_scan(kind, y, K, h, bw, yd, t, t_mid, P, lev, mode, gside, gs, vals, V, G, R, stats):
    """The earliest sign change of any switching function in the step: ``(s, f)`` or -1.

    ``V[0]``, ``V[D5_SAMPLES]`` (and ``G``'s, the raw declared values) hold the step's
    ends; the parts between are sampled here. A part whose ends differ in sign holds a
    root; one whose ends are as small as the function's change nearby is bisected
    (:func:`d5_refine`), so a double crossing between two samples is found too.
    """
    nf = 1 + N_SWITCH
    M = D5_SAMPLES
    for i in range(1, M):
        d5_funcs(kind, y, K, h, i / M, bw, yd, t, t_mid, P, lev, mode, gside, gs, vals, stats)
        for f in range(nf):
            V[i, f] = vals[f]
        for k in range(N_SWITCH):
            G[i, k] = gs[k]
    delta = 1.0 / M
    for i in range(M):
        best = 2.0
        best_f = -1
        lo = i * delta
        hi = (i + 1) * delta if i < M - 1 else 1.0
        for f in range(nf):
            a = V[i, f]
            b = V[i + 1, f]
            if a < 0.0:
                continue
            if b < 0.0:
                s = d5_root(f, kind, y, K, h, lo, a, hi, b, bw, yd, t, t_mid, P, lev, mode,
                            gside, gs, vals, stats)  # fmt: skip
            else:
                change = abs(b - a)
                if i > 0:
                    change = max(change, abs(a - V[i - 1, f]))
                if i < M - 1:
                    change = max(change, abs(V[i + 2, f] - b))
                if a + b > D5_SLOPE_SAFETY * change:
                    continue
                slope = D5_SLOPE_SAFETY * change / delta
                s = d5_refine(f, slope, lo, a, hi, b, R, kind, y, K, h, bw, yd, t, t_mid, P,
                              lev, mode, gside, gs, vals, stats)  # fmt: skip
            if 0.0 <= s < best:
                best = s
                best_f = f
        if best_f >= 0:
            return best, best_f
    return -1.0, -1


def d5_switched(y, t, tol, P, stuck, mode, k, gside, gs, ys, K, S, stats, events):
    """Declared switch ``k`` changes sign at ``t``: cross it, count it; the new time.

    Returns -1 where the state cannot be stepped across it within rounding (the flow
    only touches the surface, or the sign change was on a rejected step's dense solution
    alone); nothing is changed then.
    """
    t_new = d5_cross(y, t, tol, P, stuck, mode, k, -gside[k], gs, ys, K, S)
    if t_new < 0.0:
        return -1.0
    gside[k] = -gside[k]
    stats[D5_S_SWITCH] += 1
    d5_log(events, stats, t, D5_EV_SWITCH, float(k))
    return t_new


def d5_cross(y, t, tol, P, stuck, mode, k, side, gs, ys, K, S):
    """Step ``y`` across declared switch ``k`` (located at ``t``) onto the side ``side``.

    The step that ends on the root ends within its tolerance of it, on either side; the
    next step's first stage must see the new side. The shortest Euler step along the old
    side's flow that puts ``y`` there is taken, ``16 eps t`` doubled while it moves the
    state by at most :data:`D5_CROSS_NORM` units of the error norm (``tol = (rtol,
    atol)``: the gap it crosses is the error of the dense solution the root was located
    on, a few such units); returns the new time, or -1 (``y`` unchanged) if none does:
    the flow does not reach the other side.

    (Bounded by ``1e-6`` of the last step instead, a step redone to a root just past its
    start, 1e-12 s long, allowed no Euler step across the gap of 2e-12 rad/s a step at
    rtol 1e-10 leaves: 2 of the 6 transversal crossings of the toy band loop of
    ``tests/sim/test_switch_surfaces.py`` were left to the error control.)
    """
    switches_into(as_tuple(y), P, gs)
    if side * gs[k] > 0.0:
        return t
    for j in range(NX):
        ys[j] = y[j]
    d5_stage(ys, t, t, P, stuck, mode, K, 0, S)
    rate = 0.0  # the error norm of the Euler step per unit of its length
    for j in range(NX):
        rate += (K[0, j] / (tol[1] + tol[0] * abs(y[j]))) ** 2
    rate = math.sqrt(rate / NX)
    tau = D5_ROUNDING * max(abs(t), 1.0)
    tau_max = 64.0 * tau
    if rate * tau_max < D5_CROSS_NORM:
        tau_max = D5_CROSS_NORM / rate
    while tau <= tau_max:
        for j in range(NX):
            ys[j] = y[j] + tau * K[0, j]
        switches_into(as_tuple(ys), P, gs)
        if side * gs[k] > 0.0:
            for j in range(NX):
                y[j] = ys[j]
            return t + tau
        tau *= 2.0
    return -1.0


def d5_switch_ends(y, ynew, mode, P, gside, gs, yd, V, G):
    """The declared switches at a step's two ends into ``V`` (times their sides) and ``G``.

    A switch found on the other side at the start was crossed by a step redone to another
    event; its side is turned there.
    """
    if N_SWITCH == 0:
        return
    d5_branch_state(y, mode, yd)
    switches_into(as_tuple(yd), P, gs)
    for k in range(N_SWITCH):
        G[0, k] = gs[k]
        if gside[k] * gs[k] < 0.0:
            gside[k] = -gside[k]
        V[0, 1 + k] = gside[k] * gs[k] if gside[k] != 0.0 else 1.0
    switches_into(as_tuple(ynew), P, gs)
    for k in range(N_SWITCH):
        G[D5_SAMPLES, k] = gs[k]
        V[D5_SAMPLES, 1 + k] = gside[k] * gs[k] if gside[k] != 0.0 else 1.0


def d5_jump(y, t, mode, P, k, gside, gs, ys, stats, events):
    """Declared switch ``k``, one with a jump, changed sign at ``t``: its block's state
    jumps there (``jump_into``, ``w`` on the branch's side as every stage sees it), the
    crossing is counted and the switch's side is its new function's."""
    d5_branch_state(y, mode, ys)
    jump_into(ys, P, k)
    for j in range(NX):
        if j != 1:
            y[j] = ys[j]
    stats[D5_S_SWITCH] += 1
    d5_log(events, stats, t, D5_EV_SWITCH, float(k))
    switches_into(as_tuple(ys), P, gs)
    gside[k] = 1.0 if gs[k] > 0.0 else -1.0 if gs[k] < 0.0 else 0.0


def d5_settle(y, t, mode, P, gside, gs, ys, stats, events):
    """The switches' sides after an event at ``t``: a switch with a jump found on its
    other side changed sign at the event and jumps (a slipping GMS element sticks where
    ``w`` reverses); the other armed switches' sides are turned (:func:`d5_sides`)."""
    if HAS_JUMP:
        for _ in range(N_SWITCH):
            d5_branch_state(y, mode, ys)
            switches_into(as_tuple(ys), P, gs)
            k_jump = -1
            for k in range(N_SWITCH):
                if gside[k] * gs[k] < 0.0 and switch_jumps(k):
                    k_jump = k
                    break
            if k_jump < 0:
                break
            d5_jump(y, t, mode, P, k_jump, gside, gs, ys, stats, events)
    d5_sides(y, mode, P, gside, gs, ys, False)


def d5_log(events, stats, t, kind, mode):
    """Append ``(t, kind, mode)`` to ``events`` while it has room (counted anyway)."""
    n = (
        stats[D5_S_SIGN] + stats[D5_S_STICK] + stats[D5_S_SLIP] + stats[D5_S_FREE]
        + stats[D5_S_SLIDE] + stats[D5_S_UNSLIDE] + stats[D5_S_SWITCH]
        + stats[D5_S_SWITCH_FREE] - 1
    )  # fmt: skip
    if 0 <= n < events.shape[0]:
        events[n, 0] = t
        events[n, 1] = kind
        events[n, 2] = mode


def d5_at_zero(y, t, t_mid, P, lev, ys, stats, events, came_from):
    """``(mode, stuck)`` at ``w = 0``: stick, slide, or the branch ``w`` leaves on.

    ``came_from`` is the branch that reached zero (0 at the start of a run); ``y[1]`` is
    set to exactly 0 when the run sticks or slides.
    """
    for j in range(NX):
        ys[j] = y[j]
    ys[1] = 0.0
    stats[D5_S_RHS] += 3
    if abs(d5_signals(ys, t, t_mid, P, 1)[1]) <= lev:  # lev < 0: no stick phase
        y[1] = 0.0
        stats[D5_S_STICK] += 1
        d5_log(events, stats, t, D5_EV_STICK, 0.0)
        return 0, 1
    ys[1] = D5_TINY
    dp = d5_signals(ys, t, t_mid, P, 0)[0]
    ys[1] = -D5_TINY
    dm = d5_signals(ys, t, t_mid, P, 0)[0]
    if dp < -D5_SLIDE_MIN and dm > D5_SLIDE_MIN:  # both branches drive w back: a slide
        y[1] = 0.0
        stats[D5_S_SLIDE] += 1
        d5_log(events, stats, t, D5_EV_SLIDE, 2.0)
        return 2, 0
    # Leave on the side both branches push to; a crossing goes on the way it came (a
    # touch, the branch it came on pushing back, turns back without a sign change).
    if dp > 0.0 and dm >= 0.0:
        new = 1
    elif dm < 0.0 and dp <= 0.0:
        new = -1
    elif came_from != 0:
        new = -came_from
    else:
        ys[1] = 0.0
        d0 = d5_signals(ys, t, t_mid, P, 0)[0]  # repelled both ways: sgn(0) = 0 decides
        new = 1 if d0 > 0.0 else -1 if d0 < 0.0 else 0
    if came_from != 0:
        # The step ended on the zero to within its tolerance; w = 0 exactly there, so
        # that the branch's dense w starts on its own side (not on the residual).
        y[1] = 0.0
        if new != came_from:
            stats[D5_S_SIGN] += 1
            d5_log(events, stats, t, D5_EV_SIGN, float(new))
    return new, 0


def d5_initial_step(y, t, t_mid, P, stuck, mode, rtol, atol, h_max, K, ys, S):
    """Starting step of Hairer's ``hinit`` (HNW II.4): two right-hand sides."""
    for j in range(NX):
        ys[j] = y[j]
    d5_stage(ys, t, t_mid, P, stuck, mode, K, 0, S)
    d0 = 0.0
    d1 = 0.0
    for j in range(NX):
        sk = atol + rtol * abs(y[j])
        d0 += (y[j] / sk) ** 2
        d1 += (K[0, j] / sk) ** 2
    d0 = math.sqrt(d0 / NX)
    d1 = math.sqrt(d1 / NX)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, h_max)
    for j in range(NX):
        ys[j] = y[j] + h0 * K[0, j]
    d5_stage(ys, t + h0, t_mid, P, stuck, mode, K, 1, S)
    d2 = 0.0
    for j in range(NX):
        sk = atol + rtol * abs(y[j])
        d2 += ((K[1, j] - K[0, j]) / sk) ** 2
    d2 = math.sqrt(d2 / NX) / h0
    big = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if big <= 1e-15 else (0.01 / big) ** 0.2
    return min(100.0 * h0, h1, h_max)


def d5_segment_mid(P, t, t_end):
    """A time strictly inside the reference segment that starts at ``t``."""
    return t + 0.5 * (min(next_jump(P, t), t_end) - t)


def d5_start(work, P, t_end, rtol, atol, h_max, h_init, metrics, stats, events, K, ys, S):
    """First call: branch and phase at the start, first step, the metrics' start values."""
    y = work[:NX]
    t = work[NX + D5_W_T]
    level = stick_level(P)
    lev = level if level < math.inf else -1.0
    tm = d5_segment_mid(P, t, t_end)
    if y[1] > 0.0:
        mode, stuck = 1, 0
    elif y[1] < 0.0:
        mode, stuck = -1, 0
    else:
        mode, stuck = d5_at_zero(y, t, tm, P, lev, ys, stats, events, 0)
    if h_init > 0.0:
        h = min(h_init, h_max)
    else:
        h = d5_initial_step(y, t, tm, P, stuck, mode, rtol, atol, h_max, K, ys, S)
    for j in range(NX):
        ys[j] = y[j]
    e = d5_signals(ys, t, tm, P, stuck)[2]
    metrics[D5_M_MAXABS] = abs(e)
    metrics[D5_M_MAXW] = abs(y[1])
    target = metrics[D5_M_AC_TARGET]
    metrics[D5_M_AC_OVERSHOOT] = 0.0
    metrics[D5_M_AC_LAST_OUT] = -1.0
    if target == target:
        a0 = coulomb_estimate(as_tuple(ys), P)
        distance = target - a0
        if abs(distance) <= AC_START_TOLERANCE * abs(target):
            distance = 0.0  # starts on its target up to rounding (sim.metrics rule)
        metrics[D5_M_AC_DISTANCE] = distance
        metrics[D5_M_AC_TOWARD] = 1.0 if distance > 0 else -1.0 if distance < 0 else 0.0
        band = AC_SETTLING_BAND * (abs(distance) if distance != 0 else abs(target))
        metrics[D5_M_AC_BAND] = band
        if abs(a0 - target) > band:
            metrics[D5_M_AC_LAST_OUT] = t
    work[NX + D5_W_H] = h
    work[NX + D5_W_MODE] = mode
    work[NX + D5_W_STUCK] = stuck
    work[NX + D5_W_ROW] = 0.0
    work[NX + D5_W_FACOLD] = 1e-4
    work[NX + D5_W_STARTED] = 1.0
    work[NX + D5_W_LAST_SIGN] = float(mode) if (mode == 1 or mode == -1) else 0.0
    work[NX + D5_W_LAST_SWITCH] = t
    work[NX + D5_W_REVERSALS] = 0.0
    gside = np.zeros(max(N_SWITCH, 1))
    gs = np.zeros(max(N_SWITCH, 1))
    d5_sides(y, mode, P, gside, gs, ys, True)
    for k in range(N_SWITCH):
        work[NX + D5_N_WORK + k] = gside[k]


def d5_estimate_band(metrics, a, t):
    """Overshoot (raw, towards the target's far side) and last time outside the band."""
    target = metrics[D5_M_AC_TARGET]
    if target != target:
        return
    beyond = (a - target) * metrics[D5_M_AC_TOWARD]
    if beyond > metrics[D5_M_AC_OVERSHOOT]:
        metrics[D5_M_AC_OVERSHOOT] = beyond
    if abs(a - target) > metrics[D5_M_AC_BAND]:
        metrics[D5_M_AC_LAST_OUT] = t


def d5_motion(work, dwell, dwell_dt, t, sign):
    """The motion goes the way ``sign`` from ``t``: count a reversal and its dwell.

    As the RK4 loop counts them (``DwellHistogram``): a reversal is a new sign of ``w``
    opposite to its last non-zero one (a stop between two motions the same way is none,
    the first motion from rest is none); its dwell, the time since the previous sign
    change in units of ``dwell_dt``, goes to bin ``floor(DWELL_PER_OCTAVE log2 n)``.
    """
    last = work[NX + D5_W_LAST_SIGN]
    if sign == last:
        return
    if last != 0.0:
        n = (t - work[NX + D5_W_LAST_SWITCH]) / dwell_dt
        b = int(DWELL_PER_OCTAVE * math.log2(n)) if n > 1.0 else 0
        dwell[min(b, DWELL_BINS - 1)] += 1.0
        work[NX + D5_W_REVERSALS] += 1.0
    work[NX + D5_W_LAST_SIGN] = sign
    work[NX + D5_W_LAST_SWITCH] = t


def d5_record(out, row, yd, t, t_mid, P, stuck, mode):
    """``record`` a trace row; sliding, its friction, compensation and ``u`` Filippov's."""
    record(out, row, as_tuple(yd), t, t_mid, P, stuck)
    if mode == 2:
        yd[1] = D5_TINY
        dp, up, e, Fp, Hp = d5_signals(yd, t, t_mid, P, 0)
        yd[1] = -D5_TINY
        dm, um, e, Fm, Hm = d5_signals(yd, t, t_mid, P, 0)
        a = d5_filippov(dp, dm)
        out[row, 7] = a * Fp + (1.0 - a) * Fm
        out[row, 8] = a * Hp + (1.0 - a) * Hm
        out[row, 9] = a * up + (1.0 - a) * um


def run_dopri5(
    work, P, t_stop, t_end, rtol, atol, h_max, h_init, t_grid, out, metrics, stats, events,
    dwell, dwell_dt,
):  # fmt: skip
    """Integrate from ``work``'s time until ``t_stop`` (or ``t_end``), resumably.

    Parameters
    ----------
    work : ndarray, shape (NX + D5_N_WORK,)
        The states, then time, step, branch, stick flag, next trace row, the PI
        controller's last error and a started flag (0 on the first call: the states and
        time are the initial ones). Read on entry, written on return.
    P : tuple
        The loop's parameters (opaque).
    t_stop, t_end : float
        End of this call (the last step ends at or after it) and of the run, s.
    rtol, atol : float
        Tolerances of the local error of each step (RMS norm).
    h_max, h_init : float
        Largest step, s; first step (<= 0: Hairer's starting-step heuristic).
    t_grid : ndarray, shape (n,)
        Trace times, increasing, within ``[t0, t_end]``.
    out : ndarray, shape (n, n_columns)
        Trace, ``record`` at each ``t_grid`` time from the dense solution.
    metrics : ndarray, shape (D5_N_METRICS,)
        Integrals and extrema (``D5_M_*``); ``metrics[D5_M_AC_TARGET]`` is an input.
        ``D5_M_AC_OVERSHOOT`` holds the raw excess past the target, to divide by
        ``|D5_M_AC_DISTANCE|``; ``D5_M_AC_LAST_OUT`` the last time outside the band.
    stats : ndarray of int64, shape (D5_N_STATS,)
        Counters ``D5_S_*`` (steps, rejections, right-hand sides, events).
    events : ndarray, shape (m, 3)
        Log of switching events ``(t, kind D5_EV_*, branch after)``, the first ``m``.
    dwell : ndarray, shape (DWELL_BINS,)
        Histogram of the dwells of ``sgn(w)`` between reversals (:func:`d5_motion`);
        the reversals are counted in ``work``.
    dwell_dt : float
        The dwell histogram's time unit, s (the scenario's ``dt``, as RK4's steps).

    Returns
    -------
    status : int
        ``D5_STATUS_OK``, or ``D5_STATUS_STEP_UNDERFLOW`` (the step fell below rounding
        at ``work``'s time: a non-finite state or a stiff blow-up).

    References
    ----------
    Dormand & Prince (1980), J. Comput. Appl. Math. 6, 19-26; Hairer, Nørsett & Wanner,
    Solving ODEs I (1993), II.4-II.6; Shampine (1986), Math. Comp. 46, 135-150.
    """
    K = np.empty((7, NX))
    S = np.empty((2, NX))
    ys = np.empty(NX)
    yd = np.empty(NX)
    ynew = np.empty(NX)
    bw = np.zeros(7)
    bm = np.zeros(7)
    d5_weights(0.5, bm)  # the dense midpoint's weights, used on every step
    nsw = max(N_SWITCH, 1)
    V = np.empty((D5_SAMPLES + 1, 1 + N_SWITCH))
    G = np.empty((D5_SAMPLES + 1, nsw))
    R = np.empty((D5_MAX_DEPTH + 2, 5))
    gs = np.empty(nsw)
    vals = np.empty(1 + N_SWITCH)
    BQ = np.zeros((D5_SAMPLES + 1, 7))  # the dense weights at the sample points
    for i in range(1, D5_SAMPLES):
        d5_weights(i / D5_SAMPLES, BQ[i])
    if work[NX + D5_W_STARTED] == 0.0:
        d5_start(work, P, t_end, rtol, atol, h_max, h_init, metrics, stats, events, K, ys, S)
    y = np.empty(NX)
    for j in range(NX):
        y[j] = work[j]
    t = work[NX + D5_W_T]
    h = work[NX + D5_W_H]
    mode = int(work[NX + D5_W_MODE])
    stuck = int(work[NX + D5_W_STUCK])
    row = int(work[NX + D5_W_ROW])
    facold = work[NX + D5_W_FACOLD]
    gside = np.zeros(nsw)
    for k in range(N_SWITCH):
        gside[k] = work[NX + D5_N_WORK + k]
    redo_k = 0
    t_crossed = -math.inf  # where declared switch k_crossed was last crossed
    k_crossed = -1
    t_retried = -math.inf  # the step start whose retry ended at a switch's estimate
    level = stick_level(P)
    lev = level if level < math.inf else -1.0
    tol = (rtol, atol)
    n_rows = t_grid.shape[0]
    status = D5_STATUS_OK
    fsal = False
    rejected = False
    redo = 0  # 1: redo to a zero of w, 2: to a breakaway, 3: to the end of a slide
    h_event = 0.0
    u0 = 0.0
    e0 = 0.0
    dp0 = 0.0
    dm0 = 0.0
    sign_seen = work[NX + D5_W_LAST_SIGN]
    while t < t_end and t < t_stop:
        if (mode == 1 or mode == -1) and mode != sign_seen:
            d5_motion(work, dwell, dwell_dt, t, float(mode))
            sign_seen = float(mode)
        h_min = D5_ROUNDING * max(abs(t), 1.0)
        t_jump = next_jump(P, t)
        if t_jump <= t:  # t on a jump up to rounding: the one after it
            t_jump = next_jump(P, t + h_min)
        t_lim = min(t_jump, t_end)
        hh = h_event if redo != 0 else min(h, h_max)
        land = t + hh >= t_lim or t_lim - (t + hh) <= h_min
        if land:
            hh = t_lim - t
        t_new = t_lim if land else t + hh
        tm = t + 0.5 * hh
        if not fsal:
            for j in range(NX):
                ys[j] = y[j]
            u0, e0, dp0, dm0 = d5_stage(ys, t, tm, P, stuck, mode, K, 0, S)
            stats[D5_S_RHS] += 1
            fsal = True
            if stuck == 1 and abs(u0) > lev:  # broke away at the step's start (a jump)
                stuck = 0
                mode = 1 if u0 > 0.0 else -1
                stats[D5_S_SLIP] += 1
                d5_log(events, stats, t, D5_EV_SLIP, float(mode))
                fsal = False
                continue
            if mode == 2 and max(dp0, -dm0) > 0.0:  # the slide ended at a jump
                mode = 1 if dp0 >= -dm0 else -1
                stats[D5_S_UNSLIDE] += 1
                d5_log(events, stats, t, D5_EV_UNSLIDE, float(mode))
                fsal = False
                continue
        # Stages 2..7 in one loop, so that rhs is compiled into this function once and
        # the step makes no call (each call of a compiled function with arrays costs
        # their reference counts); a slide takes the two-branch path of d5_stage.
        u1 = e1 = dp1 = dm1 = 0.0
        for i in range(1, 7):
            for j in range(NX):
                acc = 0.0
                for k in range(i):
                    acc += D5_A[i, k] * K[k, j]
                ys[j] = y[j] + hh * acc
                if i == 6:
                    ynew[j] = ys[j]
            ti = t_new if i == 6 else t + D5_C[i] * hh
            if mode == 2:
                u1, e1, dp1, dm1 = d5_stage(ys, ti, tm, P, stuck, mode, K, i, S)
                continue
            if mode == 1 and ys[1] <= 0.0:
                ys[1] = D5_TINY
            elif mode == -1 and ys[1] >= 0.0:
                ys[1] = -D5_TINY
            res = rhs(as_tuple(ys), ti, tm, P, stuck)
            dx = res[0]
            for j in range(NX):
                K[i, j] = dx[j]
            u1 = res[5]
            e1 = res[6]
            dp1 = dx[1]
            dm1 = dx[1]
        stats[D5_S_RHS] += 6 if mode != 2 else 12
        err = 0.0
        for j in range(NX):
            sk = atol + rtol * max(abs(y[j]), abs(ynew[j]))
            ej = hh * (
                D5_E1 * K[0, j] + D5_E3 * K[2, j] + D5_E4 * K[3, j]
                + D5_E5 * K[4, j] + D5_E6 * K[5, j] + D5_E7 * K[6, j]
            )  # fmt: skip
            err += (ej / sk) ** 2
        err = math.sqrt(err / NX)
        if not math.isfinite(err):
            err = 1e30
        if err > 1.0 and not (mode == 0 and stuck == 0 and hh <= h_min):
            if hh <= h_min:
                status = D5_STATUS_STEP_UNDERFLOW
                break
            stats[D5_S_REJECTED] += 1
            h = hh / min(1.0 / D5_FAC_MIN, err**D5_EXPO / D5_SAFETY)
            if N_SWITCH > 0 and redo == 0:
                # A declared switch inside the rejected step: what the error control saw.
                # The retry ends at its estimate on this step's dense solution (shrinking
                # by the error alone would step across it again, and again).
                d5_switch_ends(y, ynew, mode, P, gside, gs, yd, V, G)
                s_est, f_est = d5_scan(3, y, K, hh, bw, yd, t, tm, P, lev, mode, gside, gs,
                                       vals, V, G, R, stats)  # fmt: skip
                # Once per step start, and only where the step's own end crossed.
                if (s_est * hh > h_min and V[D5_SAMPLES, f_est] < 0.0 and t != t_retried
                        and s_est * hh < h):  # fmt: skip
                    h = s_est * hh
                    t_retried = t
            rejected = True
            redo = 0
            continue
        if err > 1.0:
            stats[D5_S_FORCED] += 1  # free branch at the rounding floor: accepted as is
        if redo == 0:
            # Hairer's PI controller; the proposal survives a redo to an event.
            fac = err**D5_EXPO / facold**D5_BETA
            fac = max(1.0 / D5_FAC_MAX, min(1.0 / D5_FAC_MIN, fac / D5_SAFETY))
            h_next = hh / fac
            if rejected:
                h_next = min(h_next, hh)
            if not (land and hh < min(h, h_max)):
                h = h_next
            facold = max(err, 1e-4)
            rejected = False
            # Every switching function at the step's ends, then scanned in between.
            if stuck == 1:
                kind = 1
                V[0, 0] = lev - abs(u0)
                V[D5_SAMPLES, 0] = lev - abs(u1)
            elif mode == 2:
                kind = 2
                V[0, 0] = -max(dp0, -dm0)
                V[D5_SAMPLES, 0] = -max(dp1, -dm1)
            elif mode == 1 or mode == -1:
                kind = 0
                V[0, 0] = max(mode * y[1], D5_TINY)
                V[D5_SAMPLES, 0] = mode * ynew[1]
            else:
                kind = 3
                V[0, 0] = 1.0
                V[D5_SAMPLES, 0] = 1.0
            if N_SWITCH > 0:
                d5_switch_ends(y, ynew, mode, P, gside, gs, yd, V, G)
            quiet = False
            if N_SWITCH == 0 and kind == 0:
                # The hot path, without a call: w alone, and d5_scan only where w could
                # reach zero (the same samples and test).
                for i in range(1, D5_SAMPLES):
                    V[i, 0] = mode * (y[1] + hh * (
                        BQ[i, 0] * K[0, 1] + BQ[i, 2] * K[2, 1] + BQ[i, 3] * K[3, 1]
                        + BQ[i, 4] * K[4, 1] + BQ[i, 5] * K[5, 1] + BQ[i, 6] * K[6, 1]
                    ))  # fmt: skip
                quiet = True
                for i in range(D5_SAMPLES):
                    a = V[i, 0]
                    b = V[i + 1, 0]
                    change = abs(b - a)
                    if i > 0:
                        change = max(change, abs(a - V[i - 1, 0]))
                    if i < D5_SAMPLES - 1:
                        change = max(change, abs(V[i + 2, 0] - b))
                    if b < 0.0 or a + b <= D5_SLOPE_SAFETY * change:
                        quiet = False
            s_event = -1.0
            f_event = -1
            if not quiet:
                s_event, f_event = d5_scan(kind, y, K, hh, bw, yd, t, tm, P, lev, mode, gside,
                                           gs, vals, V, G, R, stats)  # fmt: skip
            if s_event >= 0.0:
                if f_event == 0:
                    redo = 1 if kind == 0 else kind + 1
                else:
                    redo = 4
                    redo_k = f_event - 1
            if redo != 0:
                h_event = s_event * hh
                if h_event <= h_min:
                    # At the step's start: switch there without a step.
                    if redo == 1:
                        # The zero is where the last step ended, w a rounding short of it.
                        came = mode
                        mode, stuck = d5_at_zero(y, t, d5_segment_mid(P, t, t_end), P, lev,
                                                 ys, stats, events, came)  # fmt: skip
                        if mode == came:  # w would touch zero again at once: free branch
                            mode = 0
                            stats[D5_S_FREE] += 1
                            d5_log(events, stats, t, D5_EV_FREE, 0.0)
                    elif redo == 2:
                        stuck = 0
                        mode = 1 if u0 > 0.0 else -1
                        stats[D5_S_SLIP] += 1
                        d5_log(events, stats, t, D5_EV_SLIP, float(mode))
                    elif redo == 3:
                        mode = 1 if dp0 >= -dm0 else -1
                        stats[D5_S_UNSLIDE] += 1
                        d5_log(events, stats, t, D5_EV_UNSLIDE, float(mode))
                    else:
                        # The last step ended on the root, a rounding short of it: cross it
                        # here. If it was just crossed here, or cannot be, both sides push
                        # onto it (a sliding surface): left to the error control.
                        t_switch = -1.0
                        if t == t_crossed and redo_k == k_crossed:
                            pass
                        elif HAS_JUMP and switch_jumps(redo_k):
                            d5_jump(y, t, mode, P, redo_k, gside, gs, ys, stats, events)
                            d5_settle(y, t, mode, P, gside, gs, ys, stats, events)
                            t_switch = t
                        else:
                            t_switch = d5_switched(y, t, tol, P, stuck, mode, redo_k, gside,
                                                   gs, ys, K, S, stats, events)  # fmt: skip
                        if t_switch >= 0.0:
                            t = t_switch
                            t_crossed = t
                            k_crossed = redo_k
                        else:
                            gside[redo_k] = 0.0
                            stats[D5_S_SWITCH_FREE] += 1
                            d5_log(events, stats, t, D5_EV_SWITCH_FREE, float(redo_k))
                    if redo != 4:
                        d5_settle(y, t, mode, P, gside, gs, ys, stats, events)
                    redo = 0
                    fsal = False
                continue
        # Accepted: metrics by Simpson's rule on the dense midpoint, then the trace.
        stats[D5_S_ACCEPTED] += 1
        d5_dense(y, K, hh, bm, yd, 0, NX)
        em = rhs(as_tuple(yd), tm, tm, P, stuck)[6]
        stats[D5_S_RHS] += 1
        h6 = hh / 6.0
        a0 = abs(e0)
        am = abs(em)
        a1 = abs(e1)
        metrics[D5_M_IAE] += h6 * (a0 + 4.0 * am + a1)
        metrics[D5_M_ITAE] += h6 * (t * a0 + 4.0 * tm * am + t_new * a1)
        metrics[D5_M_ISE] += h6 * (e0 * e0 + 4.0 * em * em + e1 * e1)
        metrics[D5_M_MAXABS] = max(metrics[D5_M_MAXABS], a0, am, a1)
        metrics[D5_M_MAXW] = max(metrics[D5_M_MAXW], abs(yd[1]), abs(ynew[1]))
        d5_estimate_band(metrics, coulomb_estimate(as_tuple(yd), P), tm)
        w_mid = yd[1]
        for j in range(NX):
            ys[j] = ynew[j]
        d5_estimate_band(metrics, coulomb_estimate(as_tuple(ys), P), t_new)
        last = t_new >= t_end
        while row < n_rows and (t_grid[row] < t_new or (last and t_grid[row] <= t_end)):
            s = min(max((t_grid[row] - t) / hh, 0.0), 1.0)
            d5_weights(s, bw)
            d5_dense(y, K, hh, bw, yd, 0, NX)
            d5_record(out, row, yd, t_grid[row], tm, P, stuck, mode)
            row += 1
        w_start = y[1]
        for j in range(NX):
            y[j] = ynew[j]
            K[0, j] = K[6, j]
        u0 = u1
        e0 = e1
        dp0 = dp1
        dm0 = dm1
        t = t_new
        if land and t_new == t_jump:
            stats[D5_S_JUMPS] += 1
            fsal = False  # the next step starts in the new segment
        if redo == 1:
            mode, stuck = d5_at_zero(y, t, d5_segment_mid(P, t, t_end), P, lev, ys, stats,
                                     events, mode)  # fmt: skip
            fsal = False
        elif redo == 2:
            stuck = 0
            mode = 1 if u1 > 0.0 else -1
            stats[D5_S_SLIP] += 1
            d5_log(events, stats, t, D5_EV_SLIP, float(mode))
            fsal = False
        elif redo == 3:
            mode = 1 if dp1 >= -dm1 else -1
            stats[D5_S_UNSLIDE] += 1
            d5_log(events, stats, t, D5_EV_UNSLIDE, float(mode))
            fsal = False
        elif redo == 4 and HAS_JUMP and switch_jumps(redo_k):
            # The step ended on the root: the block's state jumps there.
            d5_jump(y, t, mode, P, redo_k, gside, gs, ys, stats, events)
            d5_settle(y, t, mode, P, gside, gs, ys, stats, events)
            t_crossed = t
            k_crossed = redo_k
            fsal = False
        elif redo == 4:
            t_switch = d5_switched(y, t, tol, P, stuck, mode, redo_k, gside, gs, ys, K,
                                   S, stats, events)  # fmt: skip
            if t_switch >= 0.0:
                t = t_switch
                t_crossed = t
                k_crossed = redo_k
            else:  # the flow only touches it: left to the error control for now
                gside[redo_k] = 0.0
                stats[D5_S_SWITCH_FREE] += 1
                d5_log(events, stats, t, D5_EV_SWITCH_FREE, float(redo_k))
            fsal = False
        elif mode == 0 and stuck == 0:
            # A free branch ends on a step wholly on one side of w = 0.
            if w_start > 0.0 and w_mid > 0.0 and y[1] > 0.0:
                mode = 1
            elif w_start < 0.0 and w_mid < 0.0 and y[1] < 0.0:
                mode = -1
        if redo == 1 or redo == 2 or redo == 3:
            d5_settle(y, t, mode, P, gside, gs, ys, stats, events)
        elif redo == 0:
            # A free switch is armed again after a step over which it kept one sign.
            for k in range(N_SWITCH):
                if gside[k] == 0.0:
                    lo = G[0, k]
                    hi = G[0, k]
                    for i in range(1, D5_SAMPLES + 1):
                        lo = min(lo, G[i, k])
                        hi = max(hi, G[i, k])
                    gside[k] = 1.0 if lo > 0.0 else -1.0 if hi < 0.0 else 0.0
        redo = 0
    for j in range(NX):
        work[j] = y[j]
    for k in range(N_SWITCH):
        work[NX + D5_N_WORK + k] = gside[k]
    work[NX + D5_W_T] = t
    work[NX + D5_W_H] = h
    work[NX + D5_W_MODE] = mode
    work[NX + D5_W_STUCK] = stuck
    work[NX + D5_W_ROW] = row
    work[NX + D5_W_FACOLD] = facold
    return status
