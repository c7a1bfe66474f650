"""``estimate-map``'s front half: constant-velocity runs read, their plateaus found, the map
fitted (:func:`estimate_map`). The method is in :mod:`frictionlab.estimation.plateaus`
and :mod:`frictionlab.estimation.static_map`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from frictionlab.errors import ParameterError
from frictionlab.estimation.map_result import StaticMapFit
from frictionlab.estimation.plateaus import Plateau
from frictionlab.estimation.static_map import fit_static_map

__all__ = ["POSITION_CUTOFF", "estimate_map"]

POSITION_CUTOFF = 20.0
"""Default cut-off (Hz) of a position log's derivative: a plateau lasts a good part of a
second, so 20 Hz (settled in about 50 ms) loses nothing of it, and it averages an
encoder's quantisation over ~25 ms where ``estimate``'s ``fs/10`` keeps it as ripple."""


def _velocity_of_position(log, cutoff: float | None):
    """The log with the velocity of its position (the filter's border samples dropped)."""
    from frictionlab.estimation.derivatives import differentiate

    if cutoff is None:
        cutoff = min(0.1 / log.sample_time, POSITION_CUTOFF)
    d = differentiate(log.position, log.sample_time, of="position", cutoff=cutoff)
    keep = slice(d.border, log.n_samples - d.border)
    return dataclasses.replace(
        log, t=log.t[keep], position=log.position[keep], velocity=d.velocity[keep],
        input=None if log.input is None else log.input[keep],
    )  # fmt: skip


def estimate_map(
    paths: Sequence[str | Path],
    columns: str | Mapping[str, str],
    *,
    settle: float | None = None,
    models: Sequence[str] | None = None,
    offset: bool = False,
    min_samples: int = 20,
    cutoff: float | None = None,
    **read_options: Any,
) -> StaticMapFit:
    """Read constant-velocity runs, find their plateaus and fit every static map.

    Parameters
    ----------
    paths : sequence of str or Path
        One or more logs; each holds one plateau (one file per speed) or several.
    columns : str or mapping
        ``time=…,velocity=…,input=…`` (names or 0-based indices,
        :func:`frictionlab.io.logs.parse_columns`), or ``position=…`` in place of the
        velocity: then the velocity is the position's derivative by ``estimate``'s
        zero-phase Butterworth filter and central differences
        (:func:`frictionlab.estimation.differentiate`; the filter's border samples at
        each end are dropped), which also averages an encoder's quantisation.
    settle : float, optional
        Transient cut at the start of each plateau, s; default 20 % of each plateau
        (:func:`frictionlab.estimation.plateaus.find_plateaus`).
    models, offset
        As for :func:`fit_static_map`.
    min_samples : int, optional
        Fewest samples a plateau keeps after the cut.
    cutoff : float, optional
        The Butterworth cut-off for a position log, Hz; default
        ``min(0.1/Ts, POSITION_CUTOFF)`` (20 Hz).
    **read_options
        Passed to :func:`frictionlab.io.logs.read_log` (``input_gain``, ``axis``,
        ``velocity_unit``, ``time_unit``, ``drop_duplicates``, ...). Time need not be
        uniform (``uniform=False``): a plateau's level does not depend on it.

    Returns
    -------
    StaticMapFit

    Raises
    ------
    LogError
        A log that cannot be read, or one without a velocity or an input column.
    ParameterError
        Fewer than 2 plateaus in all, or an option out of range.
    """
    from frictionlab.estimation.plateaus import find_plateaus
    from frictionlab.io.logs import parse_columns, read_log

    if not paths:
        raise ParameterError("estimate-map needs at least one RUN (a log file)")
    mapping = parse_columns(columns)
    # A position is differentiated (uniform samples needed); a velocity is used as it is.
    read_options.setdefault("uniform", "position" in mapping)
    points: list[Plateau] = []
    skipped: list[str] = []
    sources: list[dict[str, Any]] = []
    axis = read_options.get("axis", "rotary")
    for path in paths:
        log = read_log(path, mapping, **read_options)
        if log.velocity is None:
            log = _velocity_of_position(log, cutoff)
        sources.append(
            {"file": str(log.path), "samples": log.n_samples, "units": dict(log.units),
             "metadata": dict(log.metadata)}
        )  # fmt: skip
        search = find_plateaus(log, settle=settle, min_samples=min_samples)
        points += search.plateaus
        skipped += search.skipped
        if not search.plateaus:
            skipped.append(f"{log.path.name}: no plateau found")
    fit = fit_static_map(
        points, models=models, offset=offset, axis=axis, skipped=skipped, settle=settle
    )
    return dataclasses.replace(fit, sources=tuple(sources))
