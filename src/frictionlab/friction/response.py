"""A friction model driven by a prescribed velocity, outside the closed loop.

The model's own block function (``docs/blocks.md``, the plain-Python twin of what the
engine compiles) gives the torque and the state derivatives; :func:`scipy.integrate.
solve_ivp` with a stiff-capable method (LSODA by default: bristle stiffnesses make
these models stiff) integrates the states together with the displacement ``x' = w``
and the dissipated energy ``E' = F w``. A model with discrete modes (roles ``switch``
and ``jump``: GMS) is integrated from one located sign change of a switching function
to the next (terminal events), its state jumping at each. Used for the force–velocity
and pre-sliding figures and for the passivity tests.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.errors import ParameterError, SimulationError
from frictionlab.friction.models import FrictionModel
from frictionlab.plant import Plant

__all__ = ["FrictionResponse", "block_force_function", "friction_response"]

_METHODS = ("LSODA", "Radau", "BDF", "RK45", "DOP853")


@dataclass(frozen=True)
class FrictionResponse:
    """A friction model's response to a prescribed velocity.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Time, s.
    w, u : ndarray, shape (n,)
        Prescribed velocity (rad/s) and applied torque (N·m).
    x : ndarray, shape (n,)
        Displacement ``∫ w dt``, rad.
    F : ndarray, shape (n,)
        Friction torque, N·m.
    states : ndarray, shape (m, n)
        The model's states (``m = 0`` for a static model).
    state_names : tuple of str
        Their names, as ``block_states()`` gives them.
    energy : ndarray, shape (n,)
        Energy taken by the friction, ``∫ F w dt``, J.

    References
    ----------
    ``docs/friction-models.md``.
    """

    t: NDArray[np.float64]
    w: NDArray[np.float64]
    u: NDArray[np.float64]
    x: NDArray[np.float64]
    F: NDArray[np.float64]
    states: NDArray[np.float64]
    state_names: tuple[str, ...]
    energy: NDArray[np.float64]


def block_force_function(model: FrictionModel) -> Callable:
    """The plain-Python ``force(p, a, s, w, u)`` block function of ``model``.

    Parameters
    ----------
    model : FrictionModel
        A model with a ``kernel`` (``docs/blocks.md``).

    Returns
    -------
    callable
        ``force(p, a, s, w, u) -> (F, ds)``.

    References
    ----------
    ``docs/blocks.md``, role ``force``.
    """
    kernel = getattr(model, "kernel", None)
    if kernel is None or not kernel.has("force"):
        raise ParameterError(f"friction model {type(model).__name__} has no block function")
    return kernel.function("force")


def friction_response(
    model: FrictionModel,
    t: ArrayLike,
    w: Callable[[float], float],
    *,
    u: Callable[[float], float] | None = None,
    initial: ArrayLike | None = None,
    method: str = "LSODA",
    rtol: float = 1e-8,
    atol: float = 1e-13,
    max_step: float | None = None,
) -> FrictionResponse:
    """Integrate ``model``'s states under the velocity ``w(t)``, no plant or loop.

    Parameters
    ----------
    model : FrictionModel
        Any registered friction model with a block function.
    t : array_like, shape (n,)
        Output times, s: finite, strictly increasing, ``n >= 2``; the integration runs
        from ``t[0]`` to ``t[-1]``.
    w : callable
        ``w(t)``: the prescribed velocity, rad/s.
    u : callable, optional
        ``u(t)``: the torque applied apart from friction, N·m (read by Karnopp's stick
        band); 0 by default.
    initial : array_like, shape (m,), optional
        Initial states; the model's ``block_initial`` by default.
    method : str
        A :func:`scipy.integrate.solve_ivp` method: LSODA (default), Radau, BDF (stiff),
        RK45, DOP853.
    rtol, atol : float
        Tolerances of the integrator (``atol`` on every state, rad, and on ``x`` and
        the energy).
    max_step : float, optional
        Largest step, s; by default the output spacing's smallest interval, so that no
        velocity reversal between outputs is stepped over.

    Returns
    -------
    FrictionResponse

    Examples
    --------
    >>> import numpy as np
    >>> from frictionlab.friction import Dahl, friction_response
    >>> m = Dahl(Fc=0.285, sigma0=3.5e4)
    >>> r = friction_response(m, np.linspace(0.0, 1.0, 201), lambda t: 0.1)
    >>> round(float(r.F[-1]), 6)  # slid 0.1 rad = 12000 Fc/sigma0: at Fc
    0.285
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ParameterError("t must be finite, strictly increasing, with at least 2 samples")
    if method not in _METHODS:
        raise ParameterError(f"method must be one of {', '.join(_METHODS)}, got {method!r}")
    for name, value in (("rtol", rtol), ("atol", atol)):
        if not (np.isfinite(value) and value > 0):
            raise ParameterError(f"{name} must be a finite number > 0, got {value!r}")
    force = block_force_function(model)
    plant = Plant(J=1.0)  # friction blocks read nothing of the plant but its initial state
    p = model.block_params(plant)
    a = model.block_arrays()
    names = tuple(state.name for state in model.block_states())
    m = len(names)
    s0 = np.asarray(model.block_initial(plant) if initial is None else initial, dtype=float)
    if s0.shape != (m,) or not np.all(np.isfinite(s0)):
        raise ParameterError(f"initial must hold {m} finite states ({', '.join(names)})")
    u_of = (lambda _t: 0.0) if u is None else u

    def rhs(time: float, y: NDArray[np.float64]) -> list[float]:
        wt = float(w(time))
        F, ds = force(p, a, tuple(y[:m]), wt, float(u_of(time)))
        return [*ds, wt, F * wt]

    step = float(np.min(np.diff(t))) if max_step is None else max_step
    options = {"method": method, "rtol": rtol, "atol": atol, "max_step": step}
    y0 = np.concatenate([s0, [0.0, 0.0]])
    kernel = model.kernel
    if kernel.has("switch") and kernel.has("jump"):
        y = _with_jumps(rhs, kernel, p, a, m, w, t, y0, options)
    else:
        y = _solve(rhs, (t[0], t[-1]), y0, options, t_eval=t).y
    states = y[:m]
    w_t = np.array([float(w(ti)) for ti in t])
    u_t = np.array([float(u_of(ti)) for ti in t])
    F = np.array(
        [force(p, a, tuple(states[:, i]), w_t[i], u_t[i])[0] for i in range(t.size)], dtype=float
    )
    return FrictionResponse(
        t=t, w=w_t, u=u_t, x=y[m], F=F, states=states, state_names=names, energy=y[m + 1]
    )


def _solve(rhs: Callable, span: tuple, y0: NDArray[np.float64], options: dict, **more):
    from scipy.integrate import solve_ivp  # here: importing the models needs no scipy

    sol = solve_ivp(rhs, span, y0, **options, **more)
    if not sol.success:
        raise SimulationError(f"friction_response: {options['method']} failed: {sol.message}")
    return sol


MAX_JUMPS = 100_000
"""Jumps of a model's modes in one :func:`friction_response` at most."""


def _with_jumps(
    rhs: Callable, kernel, p, a, m: int, w: Callable, t: NDArray[np.float64],
    y0: NDArray[np.float64], options: dict,
) -> NDArray[np.float64]:
    """The states at ``t``, integrated from one sign change of the model's switching
    functions to the next; at each, its ``jump`` maps the state to its new value."""
    switch = kernel.function("switch")
    jump = kernel.function("jump")
    n_switch = len(switch(p, a, tuple(y0[:m]), float(w(t[0]))))

    def event(k: int) -> Callable:
        def g(time: float, y: NDArray[np.float64]) -> float:
            return float(switch(p, a, tuple(y[:m]), float(w(time)))[k])

        g.terminal = True
        return g

    events = [event(k) for k in range(n_switch)]
    out = np.empty((y0.size, t.size))
    t0, y, done = float(t[0]), y0, 0
    before = np.sign(switch(p, a, tuple(y0[:m]), float(w(t0))))
    for _ in range(MAX_JUMPS):
        sol = _solve(rhs, (t0, t[-1]), y, options, events=events, dense_output=True)
        t1 = float(sol.t[-1])
        last = sol.status == 0
        upto = t.size if last else int(np.searchsorted(t, t1, side="left"))
        if upto > done:
            out[:, done:upto] = sol.sol(t[done:upto])
            done = upto
        if last:
            return out
        y = sol.y[:, -1].copy()
        # Every switch that changed sign over the piece jumps at t1: the one located and
        # any that shares its root to rounding (GMS's slipping elements, all m_i w, at a
        # reversal), found on its other side there.
        now = np.sign(switch(p, a, tuple(y[:m]), float(w(t1))))
        for k in range(n_switch):
            if sol.t_events[k].size or now[k] * before[k] < 0.0:
                y[:m] = jump(p, a, tuple(y[:m]), float(w(t1)), k)
        t0 = t1
        before = np.sign(switch(p, a, tuple(y[:m]), float(w(t0))))
    raise SimulationError(
        f"friction_response: more than {MAX_JUMPS} mode jumps; the switching functions "
        "change sign at every restart"
    )
