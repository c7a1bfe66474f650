"""A derived bound on how far the single-precision C observer may be from the Python one.

The generated ``--precision float`` C evaluates the streaming kernel's update in IEEE
single precision (unit roundoff ``u = 2^-24``), from the samples and constants rounded
to ``float``; the Python observer evaluates it in double. :func:`float_error_bound`
bounds the difference at every sample, to first order in ``u``, in two parts
(``docs/codegen.md``, "The float bound"):

1. **Local error** ``beta_k``: the rounding committed in one step from a given state.
   The kernel's own update function is run on numbers that carry a running error bound
   (Wilkinson's running error analysis): each operation ``z = x op y`` adds
   ``|dz/dx| e_x + |dz/dy| e_y + u |z|`` (``u`` more for ``powf``, whose error is under
   one ulp); a sample or constant that ``float`` does not hold exactly starts with
   ``u |x|``, the state with 0.
2. **Propagation**: the update is affine in the observer's state for given samples
   (``x_{k+1} = A_k x_k + b_k``), so the deviation obeys ``d_{k+1} = A_k d_k + delta_k``
   with ``|delta_k| <= beta_k``, hence ``|d_n| <= sum_j |A_{n-1} ... A_{j+1}| beta_j``.
   The same numbers carry the derivative with respect to the state, which gives ``A_k``
   exactly; ``d_0`` is the rounding of the initial state to ``float``. The products
   are formed signed, not in absolute value: the error system contracts over a dwell
   time but not at every step in any fixed norm (the switching of ``sgn(w)``), so a
   per-step norm bound would grow without limit.

The estimate ``F_hat`` adds its own local error and ``|dF/dx| |d_n|``. Terms of second
order in ``u`` (a rounding error times another) are left out, and the double reference's
own rounding (``2^-29`` of the float one's); :data:`SAFETY` = 2 covers both. The bound
assumes the float sum ``w_prev + w`` has the sign of the double one (it changes only
where ``fl(w_prev) = -fl(w)`` exactly); :func:`float_error_bound` checks it and refuses
a sequence where it fails.
"""

from __future__ import annotations

import math
import types
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from frictionlab._params import ParameterError
from frictionlab.observers import _streaming_kernels as kern

__all__ = ["SAFETY", "UNIT_ROUNDOFF", "FloatBound", "float_error_bound"]

UNIT_ROUNDOFF = 2.0**-24
"""IEEE single precision's unit roundoff (round to nearest)."""
SAFETY = 2.0
"""Factor over the first-order bound, for the second-order terms and the double's rounding."""
_POW_ROUNDING = 2.0 * UNIT_ROUNDOFF
"""``powf``'s error, under one ulp (glibc: 0.82 ulp): at most ``2u`` relative."""


class _Tracked:
    """A real with its derivative by the observer's state and a running error bound."""

    __slots__ = ("d", "e", "v")

    def __init__(self, v: float, d: np.ndarray, e: float) -> None:
        self.v, self.d, self.e = v, d, e

    @staticmethod
    def lift(x: Any, n: int) -> _Tracked:
        if isinstance(x, _Tracked):
            return x
        x = float(x)
        exact = float(np.float32(x)) == x
        return _Tracked(x, np.zeros(n), 0.0 if exact else UNIT_ROUNDOFF * abs(x))

    def _n(self) -> int:
        return self.d.shape[0]

    def __add__(self, other: Any) -> _Tracked:
        o = _Tracked.lift(other, self._n())
        v = self.v + o.v
        return _Tracked(v, self.d + o.d, self.e + o.e + UNIT_ROUNDOFF * abs(v))

    __radd__ = __add__

    def __sub__(self, other: Any) -> _Tracked:
        o = _Tracked.lift(other, self._n())
        v = self.v - o.v
        return _Tracked(v, self.d - o.d, self.e + o.e + UNIT_ROUNDOFF * abs(v))

    def __rsub__(self, other: Any) -> _Tracked:
        return _Tracked.lift(other, self._n()) - self

    def __mul__(self, other: Any) -> _Tracked:
        o = _Tracked.lift(other, self._n())
        v = self.v * o.v
        d = o.v * self.d + self.v * o.d
        return _Tracked(v, d, abs(o.v) * self.e + abs(self.v) * o.e + UNIT_ROUNDOFF * abs(v))

    __rmul__ = __mul__

    def __truediv__(self, other: Any) -> _Tracked:
        o = _Tracked.lift(other, self._n())
        v = self.v / o.v
        d = (self.d - v * o.d) / o.v
        e = self.e / abs(o.v) + abs(self.v) * o.e / o.v**2 + UNIT_ROUNDOFF * abs(v)
        return _Tracked(v, d, e)

    def __rtruediv__(self, other: Any) -> _Tracked:
        return _Tracked.lift(other, self._n()) / self

    def __pow__(self, other: Any) -> _Tracked:
        o = _Tracked.lift(other, self._n())
        if np.any(o.d != 0.0):
            raise ParameterError("float bound: an exponent that depends on the state")
        v = self.v**o.v
        slope = o.v * self.v ** (o.v - 1.0) if self.v != 0.0 or o.v >= 1.0 else math.inf
        e = abs(slope) * self.e + _POW_ROUNDING * abs(v)
        if o.e:
            e += abs(v * math.log(self.v)) * o.e
        return _Tracked(v, slope * self.d, e)

    def __neg__(self) -> _Tracked:
        return _Tracked(-self.v, -self.d, self.e)

    def __abs__(self) -> _Tracked:
        s = 1.0 if self.v > 0.0 else -1.0 if self.v < 0.0 else 0.0
        return _Tracked(abs(self.v), s * self.d, self.e)

    def _value(self, other: Any) -> float:
        return other.v if isinstance(other, _Tracked) else float(other)

    def __gt__(self, other: Any) -> bool:
        return self.v > self._value(other)

    def __lt__(self, other: Any) -> bool:
        return self.v < self._value(other)

    def __ge__(self, other: Any) -> bool:
        return self.v >= self._value(other)

    def __le__(self, other: Any) -> bool:
        return self.v <= self._value(other)

    def __eq__(self, other: Any) -> bool:  # type: ignore[override]
        return self.v == self._value(other)

    __hash__ = None  # type: ignore[assignment]


def _plain_python(function: Callable, memo: dict[Any, Callable] | None = None) -> Callable:
    """The kernel function as plain Python, every numba function it calls replaced by
    its own plain Python (so it runs on :class:`_Tracked` numbers)."""
    memo = {} if memo is None else memo
    py = getattr(function, "py_func", function)
    if py in memo:
        return memo[py]
    namespace = dict(py.__globals__)
    plain = types.FunctionType(py.__code__, namespace, py.__name__, py.__defaults__)
    memo[py] = plain
    for name in py.__code__.co_names:
        value = namespace.get(name)
        if hasattr(value, "py_func") or (
            isinstance(value, types.FunctionType) and value.__module__.startswith("frictionlab")
        ):
            namespace[name] = _plain_python(value, memo)
    return plain


@dataclass(frozen=True)
class FloatBound:
    """Per-sample bounds on ``|C float - Python double|``.

    Attributes
    ----------
    F_hat : ndarray, shape (n,)
        On the friction estimate, N·m or N.
    state : ndarray, shape (n, n_state)
        On each field of the kernel's state (the generated struct's fields, in order),
        after each sample.

    References
    ----------
    ``docs/codegen.md``, "The float bound".
    """

    F_hat: np.ndarray
    state: np.ndarray


def float_error_bound(observer: Any, w: Any, u: Any) -> FloatBound:
    """Bound the single-precision C observer's distance from ``observer`` over ``w, u``.

    Parameters
    ----------
    observer : StreamingAdaptiveObserver, StreamingMultiParameterObserver or StreamingFriedlandPark
        The observer the C was generated from; it is not stepped (a copy of its initial
        state is used).
    w, u : array_like, shape (n,)
        The samples: velocity rad/s or m/s, input N·m or N.

    Returns
    -------
    FloatBound
        :data:`SAFETY` times the first-order bound of the module docstring.

    Raises
    ------
    ParameterError
        A sequence where ``fl(w_prev) + fl(w)`` changes sign or vanishes against
        ``w_prev + w`` (the bound does not cover a branch taken differently).

    References
    ----------
    N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM 2002,
    §3.3 (running error analysis); ``docs/codegen.md``.
    """
    w = np.asarray(w, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    args = observer.kernel_arguments()
    x = np.array(args.pop("state"), dtype=np.float64)
    fp = observer.observer == "friedland-park"
    if fp:
        update = _plain_python(kern.friedland_park_update)
        force = _plain_python(kern._fp_force)
        live = [kern.S_A_C_HAT]
    else:
        update = _plain_python(kern.multi_parameter_update)
        force = _plain_python(kern.multi_parameter_force)
        live = [kern.S_W_HAT] + [kern.S_THETA + i for i, g in enumerate(args["gamma"]) if g]
    m = len(live)

    def const(value: float) -> _Tracked:
        return _Tracked.lift(value, m)

    def state_numbers(x: np.ndarray) -> list[_Tracked]:
        out = [const(v) if i not in live else None for i, v in enumerate(x)]
        for j, i in enumerate(live):
            basis = np.zeros(m)
            basis[j] = 1.0
            out[i] = _Tracked(float(x[i]), basis, 0.0)
        return out

    n = w.shape[0]
    bound_state = np.zeros((n, x.shape[0]))
    bound_F = np.zeros(n)
    # Phi(k, j+1) for every earlier step j, and beta_j; the first entry is the rounding
    # of the initial state to float (zero for the usual zero initial estimates).
    initial = np.array([abs(float(np.float32(x[i])) - x[i]) for i in live])
    stack = np.eye(m)[None]
    local = initial[None]
    dev = initial.copy()  # the propagated bound on the live fields
    started = False
    for k in range(n):
        wk, uk = const(w[k]), const(u[k])
        if started:
            wp, up = const(x[kern.S_W_PREV]), const(x[kern.S_U_PREV])
            if np.sign(np.float32(wp.v) + np.float32(wk.v)) != np.sign(wp.v + wk.v):
                raise ParameterError(
                    f"w: samples {k - 1} and {k} sum to a different sign in float; "
                    "the float bound does not cover the branch taken differently"
                )
            s = state_numbers(x)
            u_m = 0.5 * (up + uk)
            if fp:
                a, _ = update(
                    s[kern.S_A_C_HAT], const(args["k"]), const(args["mu"]),
                    const(args["inv_J"]), const(args["Ts"]), wp, wk, u_m,
                )  # fmt: skip
                new = {kern.S_A_C_HAT: a}
            else:
                th = tuple(s[kern.S_THETA : kern.S_THETA + kern.N_SLOTS])
                g = tuple(const(v) for v in args["gamma"])
                w_m = 0.5 * (wp + wk)
                w_hat, th, _ = update(
                    s[kern.S_W_HAT], th, g, const(args["K"]), const(args["inv_J"]),
                    const(args["Ts"]), w_m, u_m,
                )  # fmt: skip
                new = {kern.S_W_HAT: w_hat}
                new.update({kern.S_THETA + i: t for i, t in enumerate(th)})
            A = np.array([new[i].d for i in live])
            beta = np.array([new[i].e for i in live])
            stack = np.concatenate([np.einsum("ab,jbc->jac", A, stack), np.eye(m)[None]])
            local = np.concatenate([local, beta[None]])
            dev = np.einsum("jac,jc->a", np.abs(stack), local)
            for i, t in new.items():
                x[i] = t.v
        x[kern.S_W_PREV], x[kern.S_U_PREV], x[kern.S_STARTED] = w[k], u[k], 1.0
        started = True
        s = state_numbers(x)
        if fp:
            F = force(s[kern.S_A_C_HAT], const(args["J"]), wk)
        else:
            th = tuple(s[kern.S_THETA : kern.S_THETA + kern.N_SLOTS])
            F = force(th, const(args["J"]), wk)
        F = _Tracked.lift(F, m)
        bound_F[k] = F.e + float(np.abs(F.d) @ dev)
        bound_state[k, live] = dev
        for i, value in ((kern.S_W_PREV, w[k]), (kern.S_U_PREV, u[k])):
            bound_state[k, i] = abs(float(np.float32(value)) - value)
    return FloatBound(SAFETY * bound_F, SAFETY * bound_state)
