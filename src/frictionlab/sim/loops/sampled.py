# ruff: noqa: F821
"""The sampled-data run loop around the RK4 loop (a template: see ``__init__.py``).

Copied only into the module of a sampled layout (``controller.sample_time``), whose
``rhs`` reads the torque ``u`` and the compensation ``F_hat`` from the held values
``P[8]`` (zero-order hold) and keeps the controller's and the compensator's states
constant between samples. ``run_sampled`` integrates steps ``n_begin .. n_end - 1`` as
``run_rk4`` does, in segments between sample instants, and at each instant (every
``per_sample`` steps; ``docs/sampled-control.md``):

1. ``measure``: the measured position and velocity from the true state (the sensors,
   ``docs/sensor-effects.md``);
2. every ``per_observer``-th instant, the discrete observer: its own limit check and step
   (``observer_sample_ok``, ``observer_step``) fed the measured velocity and the mean
   torque held since its last instant, as the input at both ends of the interval's
   trapezoid (so the scheme's midpoint input is the held torque itself); its states
   copied into the compensator's;
3. the controller's law at the measurement, its states advanced by one explicit Euler
   step of the sample time;
4. ``u = u_p + F_hat`` held until the next instant.

Everything else (the metrics on the step grid, the trace, the exact-stick events, the
dwell times) is ``run_rk4``'s, so a sampled run cut into chunks is one call to the bit. A
trace row at a sample instant is recorded again after the sample: it shows the values
from that instant on (the torque then held, the observer's new estimate).
"""


def measure(x, t, sensor, hold):
    """The measured ``(theta, w)`` at a sample instant ``t`` from the true state ``x``.

    The one place where the sensors act (``docs/sensor-effects.md``): ``sensor`` is the
    sensors' numbers and memory (``sim._sensor_kernels.memory``, ``P[11]``, carried
    across chunks), a single 0.0 without a ``[sensor]`` table (the identity); ``hold``
    holds the torque applied over the last interval and the compensation in it, which
    the predictor reads.
    """
    if sensor.shape[0] == 1:
        return x[0], x[1]
    return _s_sample(sensor, x[0], x[1], hold[0], hold[1])


def take_sample(x, t, t_mid, P, Ts, observe, per_observer, first):
    """The sample instant ``t``: ``(x, status)`` with the held values ``P[8]`` updated.

    The observer (at ``observe`` instants) is fed the measured velocity and the mean of
    the torques held over the controller intervals since its last instant
    (``P[8][H_U_SUM]`` sums them): under the zero-order hold that mean is the interval's
    input, exact.
    ``STATUS_SAMPLE_LIMIT`` where the measured sample is beyond the discrete observer's
    limit (``P[8][H_LIMIT]``, its largest speed; NaN or infinite too). With an observer
    outside the loop (``P[8][H_EXTERNAL]``, the engine's ``observer=``),
    ``STATUS_OBSERVE`` hands the instant to the caller (the sample in ``P[8][H_W:]``,
    the state ``z`` primed); called again at the same instant it goes on with the caller's ``F_hat``
    (``P[8][H_F_HAT]``) and state.
    """
    hold = P[8]
    pending = hold[H_PENDING] != 0.0
    if pending:
        theta_m = hold[H_THETA]
        w_m = hold[H_W]
    else:
        theta_m, w_m = measure(x, t, P[11], hold)
        if not first:
            # The torque held over the controller interval that ended at t.
            hold[H_U_SUM] += hold[H_U]
    F_hat = hold[H_F_HAT]
    if observe:
        if pending:
            hold[H_PENDING] = 0.0  # the caller has stepped its observer
        else:
            u_bar = hold[H_U_SUM] / per_observer
            if not observer_sample_ok(w_m, u_bar, hold[H_LIMIT]):
                hold[H_W] = w_m  # the sample refused, for the message
                return x, STATUS_SAMPLE_LIMIT
            if hold[H_EXTERNAL] != 0.0:
                observer_prime(P, u_bar)
                hold[H_PENDING] = 1.0
                hold[H_W] = w_m
                hold[H_THETA] = theta_m
                hold[H_U_BAR] = u_bar
                return x, STATUS_OBSERVE
            F_hat = observer_step(P, w_m, u_bar)
        x = with_observer_states(x, P)
        hold[H_U_SUM] = 0.0
    u_p, x = controller_sample(x, t, t_mid, P, Ts, theta_m, w_m)
    hold[H_U] = u_p + F_hat
    hold[H_F_HAT] = F_hat
    return x, STATUS_OK


def run_sampled(
    x0,
    P,
    dt,
    n_begin,
    n_end,
    n_steps,
    per_sample,
    per_observer,
    decimation,
    out,
    acc,
    dwell,
    last_state,
):
    """Steps ``n_begin .. n_end - 1`` of a sampled run; ``(status, step)`` as ``run_rk4``.

    ``x0`` and ``last_state`` may be one array (the engine passes one). The status
    ``STATUS_SAMPLE_LIMIT`` stops the run at the sample instant ``step`` whose measured
    velocity the discrete observer refuses; ``STATUS_OBSERVE`` returns the instant
    ``step`` to an observer outside the loop, and a call from ``step`` goes on.
    """
    half = 0.5 * dt
    Ts = per_sample * dt
    n = n_begin
    while n < n_end:
        if n % per_sample == 0:
            x = as_tuple(x0)
            t = n * dt
            observe = (n // per_sample) % per_observer == 0
            x, status = take_sample(x, t, t + half, P, Ts, observe, per_observer, n == 0)
            if status != STATUS_OK:
                for i in range(NX):
                    last_state[i] = x[i]
                return status, n
            for i in range(NX):
                x0[i] = x[i]
            if n > 0:
                # The step from t starts with the new controller state (the pre-filter's
                # r_f has moved): the error the trapezoid takes at its start.
                e_start = tracking_error(x, t, t + half, P)
                acc[C_E_START] = e_start
                if abs(e_start) > acc[M_MAXABS]:
                    acc[M_MAXABS] = abs(e_start)
                if acc[C_COUNTDOWN] == decimation:
                    # A trace row at this instant: it shows the sample's values (the
                    # torque held from t on, the observer's new estimate), as row 0 does.
                    record(out, int(acc[C_ROW]), x, t, t + half, P, int(acc[C_STUCK]))
        n_stop = min(n_end, (n // per_sample + 1) * per_sample)
        status, n_done = run_rk4(
            x0, P, dt, n, n_stop, n_steps, decimation, out, acc, dwell, last_state
        )
        if status != STATUS_OK:
            return status, n_done
        for i in range(NX):
            x0[i] = last_state[i]
        n = n_stop
    return STATUS_OK, n_end


def run_dopri5_sampled(work, P, t_stop, t_end, rtol, atol, h_max, h_init, t_grid, out,
                       metrics, stats, events, dwell, dwell_dt):
    """``run_dopri5`` of a sampled loop: the same arguments and status.

    The sample instants are hard stops of dopri5 (the glue's ``next_jump`` holds them),
    so each call of ``run_dopri5`` here ends on the next instant, where ``take_sample``
    acts on the state in ``work``; ``P[8]`` counts the instants taken, so a run cut into
    chunks takes each once. A sample the discrete observer refuses stops the run with
    ``P[8][H_STATUS] = STATUS_SAMPLE_LIMIT`` and dopri5's status of a failed step.
    """
    hold = P[8]
    Ts = hold[H_TS]
    per_observer = int(hold[H_PER_OBSERVER])
    t = work[NX + D5_W_T]
    status = D5_STATUS_OK
    while t < t_end and t < t_stop:
        k = int(hold[H_NEXT])
        t_k = k * Ts
        if t >= t_k:  # on instant k (dopri5 lands on it exactly)
            x = as_tuple(work)
            tm = 0.5 * (t + min(next_jump(P, t), t_end))
            x, sampled = take_sample(x, t, tm, P, Ts, k % per_observer == 0, per_observer,
                                     k == 0)
            if sampled != STATUS_OK:
                hold[H_STATUS] = sampled
                return D5_STATUS_STEP_UNDERFLOW
            for i in range(NX):
                work[i] = x[i]
            hold[H_NEXT] = k + 1
            row = int(work[NX + D5_W_ROW])
            if row > 0 and t - t_grid[row - 1] <= 1e-9 * Ts:
                # A trace row at this instant (k Ts and the row's k' / rate may differ in
                # the last bit) shows the sample's values, as with RK4.
                # (d5_record may write into the state it is given: a copy.)
                d5_record(out, row - 1, work[:NX].copy(), t, tm, P, int(work[NX + D5_W_STUCK]),
                          int(work[NX + D5_W_MODE]))
            t_k = (k + 1) * Ts
        status = run_dopri5(work, P, min(t_k, t_stop), t_end, rtol, atol, h_max, h_init,
                            t_grid, out, metrics, stats, events, dwell, dwell_dt)
        if status != D5_STATUS_OK:
            return status
        t = work[NX + D5_W_T]
    return status
