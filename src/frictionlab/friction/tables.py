"""Piecewise-polynomial table of the LuGre term ``1/h(w)`` for the compiled kernel.

In LuGre (74) the bristle rate is ``z' = w - sigma0 |w| z / h(w)`` with
``h(w) = Fc + (Fs - Fc) exp(-(w/ws)^2)`` (76). Evaluated directly, ``exp`` and the
division sit on the critical path of every RK4 stage and cost about a third of a step.
The kernel instead reads ``g(v) = 1 / h(v·ws)`` from this table:

* ``v = |w| / ws`` in ``[0, v_max)`` is cut into ``N = 512`` equal intervals; on each, ``g``
  is the degree-5 polynomial interpolating it at the 6 Chebyshev points, stored as
  coefficients in the local coordinate ``s in [0, 1)``;
* beyond ``v_max``, ``(Fs - Fc) exp(-v^2) < 2^-54 Fc``, so ``h = Fc`` to double precision
  and ``g = 1/Fc`` exactly as the direct formula would round it.

The table reproduces the direct formula to a few units in the last place (measured
maximum relative difference 6.7e-16 for Table 2's values; ``tests/sim/test_tables.py``
checks it on a dense grid for a range of parameters), far below RK4's truncation error.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError

__all__ = ["N_INTERVALS", "evaluate_table", "inverse_stribeck_table"]

N_INTERVALS = 512
DEGREE = 5

_k = np.arange(DEGREE + 1)
_NODES = (1.0 - np.cos((2 * _k + 1) * np.pi / (2 * (DEGREE + 1)))) / 2.0  # on [0, 1]
_VANDERMONDE = np.vander(_NODES, DEGREE + 1, increasing=True)


def saturation_velocity(Fc: float, Fs: float) -> float:
    """``v_max = |w|/ws`` beyond which ``h = Fc`` to double precision (dimensionless)."""
    if Fs <= Fc:
        return 0.0
    # (Fs - Fc) exp(-v^2) < 2^-54 Fc  <=>  v^2 > ln((Fs - Fc)/Fc) + 54 ln 2; +1 as margin.
    return math.sqrt(max(0.0, math.log((Fs - Fc) / Fc) + 54 * math.log(2.0) + 1.0))


@lru_cache(maxsize=32)
def inverse_stribeck_table(Fc: float, Fs: float) -> tuple[NDArray[np.float64], float, int]:
    """Coefficients of ``g(v) = 1/(Fc + (Fs - Fc) exp(-v^2))`` on ``[0, v_max)``.

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc > 0``.
    Fs : float
        Stiction torque, N·m, ``Fs >= Fc``.

    Returns
    -------
    table : ndarray, shape (n, 6)
        Row ``i`` holds ``c0..c5`` with ``g(v) = sum c_k s^k``, ``s = v/dv - i``; read-only.
    intervals_per_unit_v : float
        ``1 / dv``: multiply ``v`` by it to get ``i + s``.
    n : int
        Number of intervals (0 when ``Fs = Fc``: then ``g = 1/Fc`` everywhere).
    """
    if not (Fc > 0 and Fs >= Fc):
        raise ParameterError(f"need Fc > 0 and Fs >= Fc, got Fc={Fc!r}, Fs={Fs!r}")
    v_max = saturation_velocity(Fc, Fs)
    if v_max == 0.0:
        table = np.zeros((1, DEGREE + 1))
        table.flags.writeable = False
        return table, 0.0, 0
    dv = v_max / N_INTERVALS
    v = (np.arange(N_INTERVALS)[:, None] + _NODES[None, :]) * dv
    values = 1.0 / (Fc + (Fs - Fc) * np.exp(-v * v))
    table = np.ascontiguousarray(np.linalg.solve(_VANDERMONDE, values.T).T)
    table.flags.writeable = False
    return table, 1.0 / dv, N_INTERVALS


def evaluate_table(
    table: NDArray[np.float64], per_unit: float, n: int, Fc: float, v: NDArray[np.float64]
) -> NDArray[np.float64]:
    """``g(v)`` from the table, vectorised, as the kernel evaluates it (for tests, plots)."""
    v = np.abs(np.asarray(v, dtype=float))
    x = v * per_unit
    i = np.minimum(x.astype(np.int64), max(n - 1, 0))
    s = x - i
    c = table[i]
    s2 = s * s
    poly = (c[..., 0] + c[..., 1] * s) + s2 * (
        (c[..., 2] + c[..., 3] * s) + s2 * (c[..., 4] + c[..., 5] * s)
    )
    return np.where(x < n, poly, 1.0 / Fc)
