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
maximum relative difference 6.7e-16 for Table 2's values; ``tests/friction/test_tables.py``
checks it on a dense grid for a range of parameters), far below RK4's truncation error.

The batch kernel, which runs 8 runs per AVX-512 instruction, reads no table: there each
run reads its own row, a gather per coefficient (24 per RK4 step), which made the table
cost more than the rest of the step. It computes ``g`` (:func:`inverse_stribeck`) with
:func:`exp_neg`, an ``exp`` of plain arithmetic that LLVM vectorises (numba's ``exp``
is a call per run there). The two agree with the direct formula, and with each other,
to a few units in the last place (the same test).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from frictionlab._block import block_function
from frictionlab.errors import ParameterError

__all__ = ["N_INTERVALS", "evaluate_table", "exp_neg", "inverse_stribeck", "inverse_stribeck_table"]

# exp_neg's constants: 1/ln 2; ln 2 in two parts (fdlibm's: LN2_HI has 32 trailing zero
# bits, so k * LN2_HI is exact for the k that occur); 1.5 * 2^52, whose addition rounds
# y / ln 2 to an integer k held in the low bits of the sum; the bits of 1.0.
INV_LN2 = 1.4426950408889634
LN2_HI = 6.93147180369123816490e-01
LN2_LO = 1.90821492927058770002e-10
ROUNDER = 6755399441055744.0
ONE_BITS = 0x3FF0000000000000
# exp(r) on |r| <= ln 2 / 2: the degree-11 polynomial interpolating it at the 12 Chebyshev
# nodes, computed in exact rational arithmetic and rounded (its truncation is 1.7e-17
# relative, against 6.3e-15 for the Taylor polynomial of the same degree;
# tests/friction/test_tables.py computes them again). C0 = C1 = 1 after rounding.
C2 = 0.5000000000000019
C3 = 0.1666666666666668
C4 = 0.0416666666664881
C5 = 0.008333333333319601
C6 = 0.0013888888952314775
C7 = 0.00019841269890047113
C8 = 2.4801485482328477e-05
C9 = 2.7557240918578957e-06
C10 = 2.76326396390326e-07
C11 = 2.5110037605957295e-08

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


@block_function
def exp_neg(y):
    """``exp(-y)`` for ``y >= 0`` (beyond 700, ``exp(-700)``), within 2 ulp, vectorisable.

    ``y = k ln 2 - r`` with ``k`` the nearest integer to ``y / ln 2`` (Cody and Waite:
    ``|r| <= ln 2 / 2``, exact). ``k`` is rounded by adding ``1.5 * 2^52``, which leaves it
    in the sum's low bits, so ``2^-k`` is those bits shifted into the exponent (no
    ``floor``, no conversion). ``exp(r)`` is a degree-11 polynomial (truncation 1.7e-17
    relative) evaluated by Estrin's scheme, a shorter chain of dependent operations than
    Horner's. No branch (the clamp is a select) and no call, so the batch kernel's loop
    over runs vectorises through it: 22 vector operations. Measured against
    ``numpy.exp`` on ``[0, 700]``: within 2 ulp (``tests/friction/test_tables.py``).
    """
    if y > 700.0:
        y = 700.0
    t = y * INV_LN2 + ROUNDER
    k = t - ROUNDER
    r = (k * LN2_HI - y) + k * LN2_LO
    r2 = r * r
    r4 = r2 * r2
    r8 = r4 * r4
    low = ((1.0 + r) + r2 * (C2 + r * C3)) + r4 * ((C4 + r * C5) + r2 * (C6 + r * C7))
    high = (C8 + r * C9) + r2 * (C10 + r * C11)
    two_to_minus_k = np.int64(ONE_BITS - (np.float64(t).view(np.int64) << 52)).view(np.float64)
    return (low + r8 * high) * two_to_minus_k


@block_function
def inverse_stribeck(v, Fc, dFs):
    """``g(v) = 1/(Fc + dFs exp(-v^2))``: ``1/h(w)`` of (76) at ``v = |w|/ws``, computed.

    ``dFs = Fs - Fc``. Beyond the table's ``v_max`` it is ``1/Fc`` exactly, as the table
    gives it: ``dFs exp(-v^2) < 2^-54 Fc`` there, so the sum rounds to ``Fc``.
    """
    return 1.0 / (Fc + dFs * exp_neg(v * v))
