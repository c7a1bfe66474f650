"""Read a velocity log ``(t, w)`` for the dwell-time statistics.

A thin use of the one log reader, :func:`frictionlab.io.logs.read_log`, with the
columns ``t`` (s) and ``w`` (rad/s): a CSV file with a header row that names them among
others (the ``trace.csv`` of ``frictionlab simulate`` has
``t, r, r_f, theta, w, w_hat, a_c_hat, friction, friction_hat, u, e``), or a MATLAB
``.mat`` file with variables ``t`` and ``w``. Time need not be uniform here (dwell
times are measured between switching instants), only strictly increasing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import VelocityLogError
from frictionlab.io.logs import LogError, read_log

__all__ = ["VelocityLogError", "read_velocity_log"]


def read_velocity_log(path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Time and velocity from a CSV (header with ``t`` and ``w``) or a ``.mat`` file.

    Parameters
    ----------
    path : str or Path
        ``*.mat`` is read with ``scipy.io.loadmat`` (v7.3 with h5py); anything else as
        CSV (delimiter sniffed).

    Returns
    -------
    t : ndarray, shape (n,)
        s.
    w : ndarray, shape (n,)
        rad/s.

    Raises
    ------
    VelocityLogError
        Missing file, a folder, a CSV that is not UTF-8 text, missing columns or
        variables, non-numeric cells, NaN, fewer than two samples, unequal lengths, or
        ``t`` not strictly increasing (each with the line or row).
    """
    try:
        log = read_log(path, {"time": "t", "velocity": "w"}, uniform=False)
    except LogError as exc:
        raise VelocityLogError(str(exc)) from None
    assert log.velocity is not None  # the mapping has a velocity role
    return log.t, log.velocity
