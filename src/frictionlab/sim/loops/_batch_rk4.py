# ruff: noqa: F821
"""The batch kernel's RK4 loop: many runs of one layout side by side (a template).

Not one of the single loop's templates (the leading underscore keeps
:func:`frictionlab.sim._codegen.loop_source` from copying it): :mod:`frictionlab.sim.
_batch` appends it to the generated module of a layout, after the glue it reads
(``rhs``, ``rk4_step``, ``tracking_error``, ``coulomb_estimate``, ``record``,
``stick_step``) and the batch glue it writes per layout (``run_params``, ``load_state``,
``store_state``, ``pick``). Each run's step is the single loop's (``rk4.py``'s
``run_rk4``) statement for statement, so its numbers are the same; what differs is the
layout of the loop:

* the state of run ``j`` is column ``j`` of ``X`` (shape ``(NX, n_runs)``), its
  accumulators column ``j`` of ``ACC`` (``(N_BACC, n_runs)``: the single loop's ``acc``
  indices, then ``B_*``), its numbers column ``j`` of the parameter arrays of ``Q``;
* the loop over runs is innermost (``run_step`` inlined into it, nothing called), so
  LLVM vectorises it across runs, 8 runs per AVX-512 register;
* a run is branch-free: a step that becomes non-finite is not taken (the state's
  stores select the old value), the step's index goes into ``ACC[B_FAIL_STEP]`` and the
  run stays where it was, as the single loop stops there; the other runs go on (the
  failed run's accumulators, never read, go on too);
* that test costs a twentieth of a step, so :func:`batch_steps_lazy` leaves it out (in
  loops without exact stick): a component of the state that is inf or NaN stays so
  through every later RK4 step (``x + h * k``), so whether a run failed in a time chunk
  is read from its state at the chunk's end, and such a run alone is integrated again
  from the chunk's start by :func:`batch_steps`, which tests each step
  (:func:`frictionlab.sim._batch._replay_failures`);
* what is the same for every run (the step's times, the trace's row countdown) is
  outside the loop over runs. The dwell record and the switch count, which are no
  metric, are left out.

``INLINE`` names the functions compiled ``inline="always"``, ``ENTRY`` those the Python
side calls (``nogil``: one thread per chunk of runs).
"""

import math

import numpy as np

INLINE = ("run_step", "note_row", "steps")
ENTRY = ("batch_begin", "batch_steps", "batch_steps_lazy", "batch_end")


def batch_begin(X, Q, dt, ACC, out, keep, j0, j1):
    """Runs ``j0 .. j1 - 1`` at ``t = 0``: the accumulators' start, trace row 0."""
    half = 0.5 * dt
    for j in range(j0, j1):
        P = run_params(Q, j)
        x = load_state(X, j)
        target = ACC[M_AC_TARGET, j]
        track = target == target  # not NaN
        e0 = tracking_error(x, 0.0, half, P)
        ACC[C_E_START, j] = e0
        ACC[M_MAXABS, j] = abs(e0)
        ACC[M_MAXW, j] = abs(x[1])
        a0 = coulomb_estimate(x, P)
        distance = target - a0
        if abs(distance) <= AC_START_TOLERANCE * abs(target):
            distance = 0.0  # starts on the target up to rounding (metrics.initial_distance)
        ACC[C_DISTANCE, j] = distance
        ACC[C_TOWARD, j] = 1.0 if distance > 0 else -1.0 if distance < 0 else 0.0
        band = AC_SETTLING_BAND * (abs(distance) if distance != 0 else abs(target))
        ACC[C_BAND, j] = band
        ACC[C_BEYOND, j] = 0.0
        ACC[M_AC_LAST_OUT, j] = 0.0 if track and abs(a0 - target) > band else -1.0
        stuck0 = 0
        if HAS_STICK and x[1] == 0.0:
            if abs(rhs(x, 0.0, half, P, 1)[5]) <= stick_level(P):
                stuck0 = 1
        ACC[C_STUCK, j] = stuck0
        ACC[B_FAIL_STEP, j] = -1.0
        ACC[B_MAX_THETA, j] = abs(x[0])
        if keep:
            record(out[j], 0, x, 0.0, half, P, stuck0)


def run_step(X, Q, ACC, j, n, t, dt, half, t_next, t_mid_next, check):
    """Step ``n`` of run ``j`` and its metrics, as ``run_rk4``'s loop body, branch-free
    (``check``, a constant: test the step for a non-finite state)."""
    P = run_params(Q, j)
    x = load_state(X, j)
    stuck = 0
    if HAS_STICK:
        x_new, stuck = stick_step(x, t, dt, P, int(ACC[C_STUCK, j]))
    else:
        x_new = rk4_step(x, t, dt, P, 0)
    if check:
        fail_step = ACC[B_FAIL_STEP, j]
        alive = fail_step < 0.0
        ok = alive & math.isfinite(nonfinite_probe(x_new))
        # A run that fails here stays at the state it had at this step's start (the
        # single loop's message names it). Its accumulators go on from that state: a
        # failed run's metrics are never read (simulate_many reports them null), so they
        # are stored as they come, without a select each.
        ACC[B_FAIL_STEP, j] = n if alive and not ok else fail_step
        x = pick(ok, x_new, x)
    else:
        ok = True
        x = x_new
    store_state(X, j, x)
    if HAS_STICK:
        ACC[C_STUCK, j] = stuck if ok else ACC[C_STUCK, j]
    # Trapezoid over this step with the reference it held (left limit at t_next).
    e_start = ACC[C_E_START, j]
    e_end = tracking_error(x, t_next, t + half, P)
    a0 = abs(e_start)
    a1 = abs(e_end)
    iae = ACC[M_IAE, j] + half * (a0 + a1)
    itae = ACC[M_ITAE, j] + half * (t * a0 + t_next * a1)
    ise = ACC[M_ISE, j] + half * (e_start * e_start + e_end * e_end)
    maxabs = ACC[M_MAXABS, j]
    if a1 > maxabs:
        maxabs = a1
    maxw = ACC[M_MAXW, j]
    if abs(x[1]) > maxw:
        maxw = abs(x[1])
    # The estimate's overshoot and settling, against a NaN target (none tracked) never
    # updated: every comparison with NaN is false, as the single loop's `if track`.
    target = ACC[M_AC_TARGET, j]
    a = coulomb_estimate(x, P)
    beyond = ACC[C_BEYOND, j]
    if (a - target) * ACC[C_TOWARD, j] > beyond:
        beyond = (a - target) * ACC[C_TOWARD, j]
    last_out = ACC[M_AC_LAST_OUT, j]
    if abs(a - target) > ACC[C_BAND, j]:
        last_out = n + 1.0
    # The next step starts with the reference it will hold.
    e_next = tracking_error(x, t_next, t_mid_next, P)
    if abs(e_next) > maxabs:
        maxabs = abs(e_next)
    ACC[M_IAE, j] = iae
    ACC[M_ITAE, j] = itae
    ACC[M_ISE, j] = ise
    ACC[M_MAXABS, j] = maxabs
    ACC[M_MAXW, j] = maxw
    ACC[C_BEYOND, j] = beyond
    ACC[M_AC_LAST_OUT, j] = last_out
    ACC[C_E_START, j] = e_next


def note_row(X, Q, ACC, out, keep, j, row, t, t_mid):
    """Trace row ``row`` of run ``j`` (if kept) and the largest ``|theta|`` of the rows."""
    x = load_state(X, j)
    if abs(x[0]) > ACC[B_MAX_THETA, j]:
        ACC[B_MAX_THETA, j] = abs(x[0])
    if keep:
        record(out[j], row, x, t, t_mid, run_params(Q, j), int(ACC[C_STUCK, j]))


def batch_steps(X, Q, dt, n_begin, n_end, n_steps, decimation, ACC, out, keep, j0, j1, row,
                countdown):  # fmt: skip
    """Steps ``n_begin .. n_end - 1`` of runs ``j0 .. j1 - 1``, each step tested for a
    non-finite state; ``(row, countdown)`` after."""
    return steps(X, Q, dt, n_begin, n_end, n_steps, decimation, ACC, out, keep, j0, j1, row,
                 countdown, True)  # fmt: skip


def batch_steps_lazy(X, Q, dt, n_begin, n_end, n_steps, decimation, ACC, out, keep, j0, j1,
                     row, countdown):  # fmt: skip
    """:func:`batch_steps` without the test: the state is then read for a non-finite
    component (``HAS_STICK`` loops excepted: a stick sets ``w`` to 0, whatever it was)."""
    return steps(X, Q, dt, n_begin, n_end, n_steps, decimation, ACC, out, keep, j0, j1, row,
                 countdown, False)  # fmt: skip


def steps(X, Q, dt, n_begin, n_end, n_steps, decimation, ACC, out, keep, j0, j1, row,
          countdown, check):  # fmt: skip
    """The loop of :func:`batch_steps` (``check``: a constant, so each entry compiles its own)."""
    half = 0.5 * dt
    for n in range(n_begin, n_end):
        t = n * dt
        t_next = (n + 1) * dt
        # After the last step there is none: the samples at t_end keep its reference.
        t_mid_next = t_next + half if n + 1 < n_steps else t_next - half
        for j in range(np.uint64(j0), np.uint64(j1)):
            run_step(X, Q, ACC, j, n, t, dt, half, t_next, t_mid_next, check)
        countdown -= 1
        if countdown == 0:
            countdown = decimation
            row += 1
            for j in range(j0, j1):
                note_row(X, Q, ACC, out, keep, j, row, t_next, t_mid_next)
    return row, countdown


def batch_end(X, Q, dt, n_steps, decimation, ACC, out, keep, j0, j1, row):
    """After the last step: the final trace row, the overshoot, the final estimate."""
    t_end = n_steps * dt
    for j in range(j0, j1):
        if n_steps % decimation != 0:
            # The final state, with the reference of the last step (no step follows it).
            note_row(X, Q, ACC, out, keep, j, row + 1, t_end, t_end - 0.5 * dt)
        target = ACC[M_AC_TARGET, j]
        if target == target:
            distance = ACC[C_DISTANCE, j]
            ACC[M_AC_OVERSHOOT, j] = (
                ACC[C_BEYOND, j] / abs(distance) * 100.0 if distance != 0 else 0.0
            )
        ACC[B_FINAL_AC, j] = coulomb_estimate(load_state(X, j), run_params(Q, j))
