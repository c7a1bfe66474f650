"""The immutable result of one simulation: trace, metrics, dwell times, as data.

The names and units of the series are :mod:`frictionlab.sim.series`'s. Everything that
turns a result into something else is a function over it in a layer above ``sim``:
files, xarray and pandas in :mod:`frictionlab.io.results` (``save_result``,
``to_xarray``, ``to_pandas``, ``read_trace``), figures in :mod:`frictionlab.plotting`
(``plot_result``). This module imports neither (``pyproject.toml``'s import contracts).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from frictionlab._block import capabilities
from frictionlab.errors import ParameterError
from frictionlab.sim.series import DESCRIPTIONS, UNITS, compensator_column

if TYPE_CHECKING:
    from frictionlab.sim.scenario import Scenario

__all__ = ["DwellHistogram", "Metrics", "SimulationResult"]


@dataclass(frozen=True, eq=False)
class DwellHistogram:
    """The dwell times of ``sgn(w)`` between reversals, counted on the step grid.

    A reversal is a step at whose end ``sgn(w)`` is the opposite of its last non-zero
    value (a stick phase, ``w = 0``, between two motions the same way is none); the dwell
    is the number of steps since the previous reversal. The loop counts dwells of ``n``
    steps in bin ``floor(8 log2 n)`` (:data:`frictionlab.sim.kernel.DWELL_PER_OCTAVE`
    bins per doubling), on every step, which the decimated trace cannot resolve.

    Attributes
    ----------
    counts : ndarray
        Dwells per bin (:data:`frictionlab.sim.kernel.DWELL_BINS` bins).
    dt : float
        The step, s.
    reversals : int
        Reversals in the run (the first sign change from rest is none).
    switch_crossings : int
        Sign changes of the blocks' declared switching functions (``docs/blocks.md``,
        role ``switch``): on the step grid with RK4, which steps across them; the
        located ones with dopri5, which restarts at each.

    References
    ----------
    ``docs/architecture.md`` (metrics on the step grid); issue 8, item 6.
    """

    counts: NDArray[np.float64]
    dt: float
    reversals: int
    switch_crossings: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "counts", _readonly(np.asarray(self.counts, dtype=float)))

    @property
    def edges(self) -> NDArray[np.float64]:
        """Bin edges, s (``len(counts) + 1`` values; the last bin is open above)."""
        from frictionlab.sim import kernel

        return np.asarray(kernel.dwell_bin_edges(self.dt))

    @property
    def centres(self) -> NDArray[np.float64]:
        """Geometric centre of each bin, s (the last bin: its lower edge)."""
        lo = self.edges[:-1]
        return lo * 2.0 ** (0.5 / 8.0)


@dataclass(frozen=True)
class Metrics:
    """Scalar measures of one run.

    Attributes
    ----------
    itae : float
        ``∫ t |e| dt``, rad·s² (68), trapezoid rule on the full RK4 grid.
    iae : float
        ``∫ |e| dt``, rad·s.
    rms_error : float
        ``sqrt(∫ e² dt / t_end)``, rad.
    max_abs_error : float
        ``max |e|`` on the full RK4 grid, rad.
    final_a_c_hat : float or None
        The compensator's ``a_c`` at ``t_end``, rad/s² (fixed compensation: its
        ``Fc_hat / J``); None for a compensator without an ``estimate`` role (none,
        the DOB, the LuGre observer).
    a_c_hat_settling_time : float or None
        2 % settling time of ``a_c_hat`` towards the plant's ``Fc / J``, s, for the
        compensators that declare an adapting estimate (``Capabilities.adapts_coulomb``:
        adaptive, adaptive-smooth, Friedland–Park, multi-parameter); None where it does
        not apply or the estimate has not settled by ``t_end``.
    a_c_hat_overshoot_percent : float or None
        Percent overshoot of ``a_c_hat`` past ``Fc / J``, same conditions. Both on the
        full step grid, as :func:`frictionlab.sim.metrics.settling_time` and
        :func:`~frictionlab.sim.metrics.percent_overshoot` define them on a trace, so
        they do not depend on the trace's rate.

    References
    ----------
    Paper (68) (ITAE); ``docs/architecture.md`` (metrics on the step grid).
    """

    itae: float
    iae: float
    rms_error: float
    max_abs_error: float
    final_a_c_hat: float | None
    a_c_hat_settling_time: float | None
    a_c_hat_overshoot_percent: float | None

    def as_dict(self) -> dict[str, float | None]:
        """The metrics as a plain dict (None for a metric that does not apply).

        Every field is a float or None, so a shallow dict (``asdict`` deep-copies: about
        a quarter of the batch engine's checks and metrics of a run, measured).
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _readonly(a: NDArray[np.float64]) -> NDArray[np.float64]:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Trace and metrics of one run; immutable (its arrays are read-only).

    Attributes
    ----------
    scenario : Scenario
        What was simulated, with the settings used.
    series : Mapping[str, ndarray]
        Each series of :data:`frictionlab.sim.series.SERIES`, then the friction model's
        states by name (``z`` for LuGre), then the compensator's, prefixed
        (``compensator_w_hat``, :func:`~frictionlab.sim.series.compensator_column`),
        shape (n,), SI units (:data:`frictionlab.sim.series.UNITS` and the blocks'
        declared states).
    metrics : Metrics
    dwell : DwellHistogram or None

    See Also
    --------
    frictionlab.io.save_result, frictionlab.io.to_xarray, frictionlab.io.to_pandas :
        the result as a file, an ``xarray.Dataset``, a ``pandas.DataFrame``.
    frictionlab.plotting.plot_result : its figure.

    References
    ----------
    ``docs/architecture.md`` (the trace's series and units); paper (1)–(3), (12).
    """

    scenario: Scenario
    series: Mapping[str, NDArray[np.float64]]
    metrics: Metrics
    dwell: DwellHistogram | None = None

    @classmethod
    def from_kernel(
        cls,
        scenario: Scenario,
        out: NDArray[np.float64],
        fine_metrics: NDArray[np.float64],
        friction_states: tuple = (),
        dwell: DwellHistogram | None = None,
        compensator_states: tuple = (),
    ) -> SimulationResult:
        """Wrap the loop's trace array (fixed columns, the friction states, the
        compensator's states) and metrics."""
        from frictionlab.sim import kernel

        names = [
            *kernel.OUT_COLUMNS,
            *(state.name for state in friction_states),
            *(compensator_column(state.name) for state in compensator_states),
        ]
        series = {name: _readonly(out[:, col].copy()) for col, name in enumerate(names)}
        t_end = scenario.settings.n_steps * scenario.settings.dt
        metrics = _metrics(scenario, series, fine_metrics, t_end)
        return cls(
            scenario=scenario, series=MappingProxyType(series), metrics=metrics, dwell=dwell
        )

    def _declared_states(self) -> dict:
        """Column name -> declared :class:`~frictionlab._block.State` of a block state."""
        states = {s.name: s for s in self.scenario.friction.block_states()}
        states.update(
            (compensator_column(s.name), s) for s in self.scenario.compensator.block_states()
        )
        return states

    @property
    def units(self) -> Mapping[str, str]:
        """SI unit of each series (the blocks' states from their declarations)."""
        extra = {name: state.unit for name, state in self._declared_states().items()}
        return MappingProxyType({name: extra.get(name) or UNITS[name] for name in self.series})

    @property
    def descriptions(self) -> Mapping[str, str]:
        """One line on each series."""
        extra = {
            name: state.description or name for name, state in self._declared_states().items()
        }
        return MappingProxyType(
            {name: extra.get(name) or DESCRIPTIONS[name] for name in self.series}
        )

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        return self.series[name]

    def __reduce__(self) -> tuple:
        # The read-only mapping proxy does not pickle; rebuild it (for process pools).
        return (_rebuild, (self.scenario, dict(self.series), self.metrics, self.dwell))

    @property
    def t(self) -> NDArray[np.float64]:
        """Sample times, s."""
        return self.series["t"]

    @property
    def coulomb_target(self) -> float:
        """The plant's Coulomb coefficient ``Fc / J``, rad/s² (what ``a_c_hat`` aims at)."""
        return self.scenario.coulomb_target

    def lyapunov(self) -> NDArray[np.float64]:
        """The observer's Lyapunov function (7), ``V = e_w²/2 + e_a²/(2L)``, per sample.

        Only for the adaptive observer; ``e_a = Fc/J - a_c_hat`` uses the plant's
        Coulomb level. On the pure Coulomb plant ``V' = -K e_w² <= 0`` (11) in continuous
        time; numerically ``V`` may rise by RK4's first-order error across the ``sgn(w)``
        switches (O(dt): about 1e-3 over 2 s at dt = 1 µs against ``V(0) = 210``),
        largest where the axis sticks and ``w`` chatters around 0 at the step rate.
        """
        comp = self.scenario.compensator
        if not capabilities(comp).lyapunov:
            raise ParameterError(
                "lyapunov: the Lyapunov function (7) is defined for the adaptive observer, "
                f"not {type(comp).__name__}"
            )
        e_w = self["w"] - self["w_hat"]
        e_a = self.coulomb_target - self["a_c_hat"]
        return 0.5 * e_w**2 + 0.5 * e_a**2 / comp.L

    def __getattr__(self, name: str) -> Any:
        # The conversions moved out of the data object (sim imports neither io nor
        # plotting); say where, rather than a bare AttributeError.
        moved = _MOVED.get(name)
        if moved is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        raise AttributeError(
            f"SimulationResult.{name}() is now a function over the result: {moved}"
        )


#: Conversions that were methods, and the function that does each now.
_MOVED = {
    "save": "frictionlab.io.save_result(result, path, format=None)",
    "to_xarray": "frictionlab.io.to_xarray(result)",
    "to_pandas": "frictionlab.io.to_pandas(result)",
    "plot": "frictionlab.plotting.plot_result(result, path=None)",
}


def _rebuild(
    scenario: Scenario,
    series: dict[str, NDArray[np.float64]],
    metrics: Metrics,
    dwell: DwellHistogram | None = None,
) -> SimulationResult:
    frozen = {name: _readonly(values) for name, values in series.items()}
    return SimulationResult(
        scenario=scenario, series=MappingProxyType(frozen), metrics=metrics, dwell=dwell
    )


def _metrics(
    scenario: Scenario,
    series: Mapping[str, NDArray[np.float64]],
    fine: NDArray[np.float64],
    t_end: float,
) -> Metrics:
    from frictionlab.sim import kernel

    comp = scenario.compensator
    a_c_hat = series["a_c_hat"]
    final = float(a_c_hat[-1]) if comp.kernel.has("estimate") else None
    ts = po = None
    if math.isfinite(fine[kernel.M_AC_TARGET]):  # an estimating compensator (engine)
        # On the step grid, as settling_time / percent_overshoot define them on a trace.
        n_steps, dt = scenario.settings.n_steps, scenario.settings.dt
        last_out = int(fine[kernel.M_AC_LAST_OUT])
        ts = None if last_out >= n_steps else 0.0 if last_out < 0 else (last_out + 1) * dt
        po = float(fine[kernel.M_AC_OVERSHOOT])
    return Metrics(
        itae=float(fine[kernel.M_ITAE]),
        iae=float(fine[kernel.M_IAE]),
        rms_error=float(math.sqrt(fine[kernel.M_ISE] / t_end)),
        max_abs_error=float(fine[kernel.M_MAXABS]),
        final_a_c_hat=final,
        a_c_hat_settling_time=ts,
        a_c_hat_overshoot_percent=po,
    )
