# ruff: noqa: F821
"""The paper's fixed-step RK4 run loop, in chunks (a template: see ``__init__.py``).

``run_rk4`` integrates steps ``n_begin .. n_end - 1`` of a run of ``n_steps`` steps from
the state ``x0`` and carries everything else a run accumulates in ``acc`` (the metrics on
the step grid, the trace row, the stick mode, the dwell clock; indices ``M_*`` and ``C_*``
of :mod:`frictionlab.sim.kernel`), so a run cut into chunks gives the numbers of one call
to the bit. An exact-stick friction model's events (breakaway, stopping) are located in
the step by bisection of the step fraction and the step is restarted there; a stop is
any step in which ``w`` leaves its sign at a stage or at the end (an RK4 step across the
switch of ``sgn(w)`` can end on the same side, averaging the two frictions, and never
reach zero). The blocks' declared switching functions (role ``switch``) are stepped
across, first order there, and their sign changes on the step grid counted
(``acc[C_SWITCHES]``, :attr:`DwellHistogram.switch_crossings`); a switch with a jump
(role ``jump``: GMS's element modes) jumps at the end of the step where it changed sign.
"""

import math

import numpy as np

# The stick mode as typed integers, not literals: numba compiles a function called with
# a literal argument (``rk4_step(..., 1)``) once per literal value, and the loop's
# functions are compiled apart and inlined by LLVM (``sim/_codegen.py``), so one type
# for the mode, the row and the state means one compile of each (docs/performance.md).
STUCK = np.int64(1)
SLIDING = np.int64(0)


def leave_rest(x, t, tm, P):
    """``x`` with ``w`` the smallest double the way the net torque pushes.

    So every block's ``sgn(w)`` sees the direction of the motion that begins (at
    ``w = 0`` exactly, ``sgn(0) = 0`` would drop the friction from the step's first stage
    and overstate the acceleration by ``Fc/J`` there); the nudge, 5e-324 rad/s, changes
    nothing else.
    """
    u = rhs(x, t, tm, P, STUCK)[5]
    return with_velocity(x, 5e-324 if u > 0.0 else -5e-324)


def stick_step(x, t, dt, P, stuck):
    """One RK4 step with the exact-stick events located inside it; ``(x_new, stuck)``."""
    level = stick_level(P)
    tm = t + 0.5 * dt
    if stuck == 1:
        x_new = rk4_step(x, t, dt, P, STUCK)
        if abs(rhs(x_new, t + dt, tm, P, STUCK)[5]) <= level:
            return x_new, 1
        # Breakaway in this step: the first fraction at which |u| exceeds the level.
        lo = 0.0
        hi = 1.0
        for _ in range(STICK_BISECTIONS):
            mid = 0.5 * (lo + hi)
            xm = rk4_step(x, t, mid * dt, P, STUCK)
            if abs(rhs(xm, t + mid * dt, tm, P, STUCK)[5]) <= level:
                lo = mid
            else:
                hi = mid
        h1 = hi * dt
        x_b = rk4_step(x, t, h1, P, STUCK)
        return rk4_step(leave_rest(x_b, t + h1, tm, P), t + h1, dt - h1, P, SLIDING), 0
    if x[1] == 0.0:  # at rest and not stuck (|u| above the level at the start)
        return rk4_step(leave_rest(x, t, tm, P), t, dt, P, SLIDING), 0
    sign0 = 1.0 if x[1] > 0.0 else -1.0
    x_new, crossed = rk4_step_crossing(x, t, dt, P, SLIDING, sign0)
    if not crossed:
        return x_new, 0
    # w reaches zero in this step (at its end, or at a stage, where RK4 would average the
    # two signs of the friction): the longest fraction with no crossing, then stick or
    # reverse there.
    lo = 0.0
    hi = 1.0
    for _ in range(STICK_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if rk4_step_crossing(x, t, mid * dt, P, SLIDING, sign0)[1]:
            hi = mid
        else:
            lo = mid
    h1 = lo * dt
    x_s = with_velocity(rk4_step(x, t, h1, P, SLIDING), 0.0)
    if abs(rhs(x_s, t + h1, tm, P, STUCK)[5]) <= level:
        return rk4_step(x_s, t + h1, dt - h1, P, STUCK), 1
    return rk4_step(x_s, t + h1, dt - h1, P, SLIDING), 0


def run_rk4(x0, P, dt, n_begin, n_end, n_steps, decimation, out, acc, dwell, last_state):
    """Steps ``n_begin .. n_end - 1`` of a run; ``(status, step)`` as ``kernel`` documents."""
    x = as_tuple(x0)
    half = 0.5 * dt
    target = acc[M_AC_TARGET]
    track = target == target  # not NaN
    if n_begin == 0:
        e0 = tracking_error(x, 0.0, half, P)
        acc[C_E_START] = e0
        acc[M_MAXABS] = abs(e0)
        acc[M_MAXW] = abs(x[1])
        a0 = coulomb_estimate(x, P)
        distance = target - a0
        if abs(distance) <= AC_START_TOLERANCE * abs(target):
            distance = 0.0  # starts on the target up to rounding (metrics.initial_distance)
        acc[C_DISTANCE] = distance
        acc[C_TOWARD] = 1.0 if distance > 0 else -1.0 if distance < 0 else 0.0
        band = AC_SETTLING_BAND * (abs(distance) if distance != 0 else abs(target))
        acc[C_BAND] = band
        acc[C_BEYOND] = 0.0
        acc[M_AC_LAST_OUT] = 0.0 if track and abs(a0 - target) > band else -1.0
        stuck0 = SLIDING
        if HAS_STICK and x[1] == 0.0:
            if abs(rhs(x, 0.0, half, P, STUCK)[5]) <= stick_level(P):
                stuck0 = STUCK
        acc[C_STUCK] = stuck0
        acc[C_LAST_SIGN] = 1.0 if x[1] > 0.0 else -1.0 if x[1] < 0.0 else 0.0
        acc[C_LAST_SWITCH] = 0.0
        acc[C_ROW] = 0.0
        acc[C_COUNTDOWN] = decimation
        record(out, np.int64(0), x, 0.0, half, P, stuck0)  # row 0, typed as the later rows
    itae = acc[M_ITAE]
    iae = acc[M_IAE]
    ise = acc[M_ISE]
    maxabs = acc[M_MAXABS]
    maxw = acc[M_MAXW]
    e_start = acc[C_E_START]
    toward = acc[C_TOWARD]
    band = acc[C_BAND]
    beyond = acc[C_BEYOND]
    last_out = int(acc[M_AC_LAST_OUT])
    row = int(acc[C_ROW])
    countdown = int(acc[C_COUNTDOWN])
    stuck = int(acc[C_STUCK])
    last_sign = acc[C_LAST_SIGN]
    last_switch = int(acc[C_LAST_SWITCH])
    reversals = int(acc[C_REVERSALS])
    switches = int(acc[C_SWITCHES])
    g_last = np.zeros(max(N_SWITCH, 1))
    g_new = np.zeros(max(N_SWITCH, 1))
    xa = np.empty(NX)  # the state as an array, for a jump
    if N_SWITCH > 0:
        switches_into(x, P, g_last)
    status = STATUS_OK
    n_done = n_end
    for n in range(n_begin, n_end):
        t = n * dt
        if HAS_STICK:
            x_new, stuck = stick_step(x, t, dt, P, stuck)
        else:
            x_new = rk4_step(x, t, dt, P, SLIDING)
        if not math.isfinite(nonfinite_probe(x_new)):  # a component is inf or NaN
            status = STATUS_NONFINITE
            n_done = n
            break
        x = x_new
        t_next = (n + 1) * dt
        # Trapezoid over this step with the reference it held (left limit at t_next).
        e_end = tracking_error(x, t_next, t + half, P)
        a0 = abs(e_start)
        a1 = abs(e_end)
        iae += half * (a0 + a1)
        itae += half * (t * a0 + t_next * a1)
        ise += half * (e_start * e_start + e_end * e_end)
        if a1 > maxabs:
            maxabs = a1
        if abs(x[1]) > maxw:
            maxw = abs(x[1])
        if track:
            a = coulomb_estimate(x, P)
            if (a - target) * toward > beyond:
                beyond = (a - target) * toward
            if abs(a - target) > band:
                last_out = n + 1
        # Dwell of sgn(w) between reversals, on the step grid.
        s_new = 1.0 if x[1] > 0.0 else -1.0 if x[1] < 0.0 else 0.0
        if s_new != 0.0 and s_new != last_sign:
            if last_sign != 0.0:
                b = int(DWELL_PER_OCTAVE * math.log2(n + 1 - last_switch))
                dwell[min(b, DWELL_BINS - 1)] += 1.0
                reversals += 1
            last_sign = s_new
            last_switch = n + 1
        if N_SWITCH > 0:
            # Sign changes of the declared switching functions, which RK4 steps across;
            # a switch with a jump jumps here, at the end of the step.
            switches_into(x, P, g_new)
            jumped = False
            for k in range(N_SWITCH):
                if g_new[k] != 0.0:
                    if g_last[k] != 0.0 and (g_new[k] > 0.0) != (g_last[k] > 0.0):
                        switches += 1
                        if HAS_JUMP and switch_jumps(k):
                            if not jumped:
                                for i in range(NX):
                                    xa[i] = x[i]
                            jump_into(xa, P, k)
                            jumped = True
                    g_last[k] = g_new[k]
            if jumped:
                x = as_tuple(xa)
                switches_into(x, P, g_new)
                for k in range(N_SWITCH):
                    g_last[k] = g_new[k]
        # The next step starts with the reference it will hold; after the last step
        # there is none, and the samples at t_end keep the last step's reference.
        t_mid_next = t_next + half if n + 1 < n_steps else t_next - half
        e_start = tracking_error(x, t_next, t_mid_next, P)
        if abs(e_start) > maxabs:
            maxabs = abs(e_start)
        countdown -= 1
        if countdown == 0:
            countdown = decimation
            row += 1
            record(out, row, x, t_next, t_mid_next, P, stuck)
    for i in range(NX):
        last_state[i] = x[i]
    acc[M_ITAE] = itae
    acc[M_IAE] = iae
    acc[M_ISE] = ise
    acc[M_MAXABS] = maxabs
    acc[M_MAXW] = maxw
    acc[C_E_START] = e_start
    acc[C_BEYOND] = beyond
    acc[M_AC_LAST_OUT] = last_out
    acc[C_ROW] = row
    acc[C_COUNTDOWN] = countdown
    acc[C_STUCK] = stuck
    acc[C_LAST_SIGN] = last_sign
    acc[C_LAST_SWITCH] = last_switch
    acc[C_REVERSALS] = reversals
    acc[C_SWITCHES] = switches
    if status == STATUS_OK and n_end == n_steps:
        if n_steps % decimation != 0:
            # The final state, with the reference of the last step (no step follows it).
            row += 1
            t_end = n_steps * dt
            record(out, row, x, t_end, t_end - half, P, stuck)
            acc[C_ROW] = row
        if track:
            distance = acc[C_DISTANCE]
            acc[M_AC_OVERSHOOT] = beyond / abs(distance) * 100.0 if distance != 0 else 0.0
    return status, n_done
