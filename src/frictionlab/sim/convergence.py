"""Is the step fine enough? Rerun at ``dt/2`` and compare metrics and trajectories.

The paper's closed loop switches (``sgn(w)``), and across a switch fixed-step RK4 is
first-order: trajectories computed with two step sizes drift slowly apart (on the LuGre
case, 1e-5 rad over 5 s) while integral metrics agree to about 0.1 %. The report says
both, so the user can tell which conclusion the step supports.

With ``integrator = "dopri5"`` there is no step to halve; the analogue is to tighten
both tolerances by :data:`~frictionlab.sim._dopri5.CONVERGENCE_FACTOR` (100) and compare
the same way. dopri5's global error is about proportional to its tolerance, so the
difference is the looser run's error to within about 1 %.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from frictionlab.errors import ParameterError
from frictionlab.sim._dopri5 import CONVERGENCE_FACTOR
from frictionlab.sim.engine import simulate
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import ATOL_RANGE, RTOL_RANGE, Scenario

__all__ = ["ConvergenceReport", "check_convergence"]


@dataclass(frozen=True)
class ConvergenceReport:
    """Metrics at ``dt`` and ``dt/2`` and how far apart they and the trajectories are.

    With dopri5: at ``rtol, atol`` and at both divided by 100.

    Attributes
    ----------
    dt : float
        The step under test, s (RK4; dopri5: the scenario's unused ``dt``).
    coarse, fine : SimulationResult
        Runs at ``dt`` and ``dt / 2`` (dopri5: at the tolerances and 100 times tighter).
    relative_change : dict[str, float | None]
        ``|m(dt) - m(dt/2)| / |m(dt/2)|`` per metric (absolute change where
        ``m(dt/2) = 0``; None where the metric applies to neither run; infinity where it
        has a value in one run only, e.g. a settling time reached at one step only).
    max_position_difference : float
        ``max |theta(dt) - theta(dt/2)|`` at the coarse run's sample times (the fine run
        linearly interpolated there), rad.
    tolerance : float
        Relative change below which a metric counts as converged.
    refinement : str
        What was compared, in words (``"dt = 1e-06 s against dt/2 = 5e-07 s"``).

    References
    ----------
    ``docs/architecture.md``, "Why fixed-step RK4 and what it costs".
    """

    dt: float
    coarse: SimulationResult
    fine: SimulationResult
    relative_change: dict[str, float | None]
    max_position_difference: float
    tolerance: float
    refinement: str = ""

    @property
    def integrator(self) -> str:
        """``"rk4"`` or ``"dopri5"``: the integrator checked."""
        return self.coarse.scenario.settings.integrator

    @property
    def metrics_converged(self) -> bool:
        """True when every metric changed by less than ``tolerance``."""
        return all(v is None or v < self.tolerance for v in self.relative_change.values())

    def summary(self) -> str:
        """Plain-text report, one metric a line, and a verdict."""
        name = self.coarse.scenario.name
        refinement = self.refinement or f"dt = {self.dt:g} s against dt/2 = {self.dt / 2:g} s"
        lines = [f"convergence check of {name}: {refinement}"]
        c, f = self.coarse.metrics.as_dict(), self.fine.metrics.as_dict()
        for metric, change in self.relative_change.items():
            if change is None:
                lines.append(f"  {metric:28s} n/a")
            elif math.isinf(change):
                lines.append(
                    f"  {metric:28s} {c[metric]!s:<14} {f[metric]!s:<14} defined in one run only"
                )
            else:
                lines.append(
                    f"  {metric:28s} {c[metric]:<14.8g} {f[metric]:<14.8g} rel. change {change:.2e}"
                )
        amplitude = float(np.max(np.abs(self.fine["r"]))) or 1.0
        drift = self.max_position_difference / amplitude
        pair = "theta(tol) - theta(tol/100)" if self.integrator == "dopri5" else (
            "theta(dt) - theta(dt/2)"
        )  # fmt: skip
        lines.append(
            f"  max |{pair}| = {self.max_position_difference:.3e} rad "
            f"({drift:.2e} of the reference amplitude)"
        )
        lines.append("  " + self._verdict(drift))
        return "\n".join(lines)

    #: Position drift, as a fraction of the reference amplitude, read as "agree".
    TRAJECTORY_AGREEMENT = 1e-2

    def _verdict(self, drift: float) -> str:
        """One sentence: which conclusions the step supports, from the numbers above."""
        if not self.metrics_converged:
            worst = max(
                (k for k, v in self.relative_change.items() if v is not None),
                key=lambda k: self.relative_change[k],  # type: ignore[arg-type, return-value]
            )
            if self.integrator == "dopri5":
                rtol = self.coarse.scenario.settings.rtol
                advice = f"the tolerances are too loose; try rtol = {rtol / 100:g}"
            else:
                advice = f"the step is too coarse for these metrics; try dt = {self.dt / 4:g} s"
            return (
                f"metrics NOT converged at tolerance {self.tolerance:g} (largest change: "
                f"{worst}, {self.relative_change[worst]:.2e}): {advice} and check again."
            )
        if drift <= self.TRAJECTORY_AGREEMENT:
            return (
                f"metrics converged at tolerance {self.tolerance:g}, and the trajectories agree "
                f"to {drift:.1e} of the amplitude."
            )
        if self.integrator == "dopri5":
            return (
                f"metrics converged at tolerance {self.tolerance:g}, but the trajectories "
                f"drift apart ({drift:.1e} of the amplitude) although dopri5 locates every "
                "switch: the loop amplifies small differences here (e.g. a zero of w that "
                "one run grazes and the other crosses); tighten rtol before trusting late "
                "trajectories."
            )
        return (
            f"metrics converged at tolerance {self.tolerance:g}, but the trajectories drift "
            f"apart ({drift:.1e} of the amplitude): fixed-step RK4 is first-order across the "
            "sgn(w) switches, so compare metrics, not late trajectories."
        )


def check_convergence(
    scenario: Scenario,
    *,
    dt: float | None = None,
    tolerance: float = 1e-2,
    progress: Callable[[int, int], None] | None = None,
) -> ConvergenceReport:
    """Simulate at ``dt`` and ``dt/2`` (dopri5: at the tolerances and 100x tighter), compare.

    Parameters
    ----------
    scenario : Scenario
    dt : float, optional
        Step under test, s; default the scenario's (RK4 only).
    tolerance : float
        Relative change of a metric counted as converged, ``0 < tolerance``.
    progress : callable, optional
        ``progress(steps_done, n_steps)`` over both runs together (the run at ``dt/2``
        has twice the steps), as :func:`~frictionlab.sim.engine.simulate` calls it.

    Raises
    ------
    ParameterError
        ``tolerance`` not > 0; ``dt`` given for dopri5; dopri5's tolerances already at
        their floor (:data:`~frictionlab.sim.scenario.RTOL_RANGE`, ``ATOL_RANGE``).

    References
    ----------
    ``docs/architecture.md``, "Why fixed-step RK4 and what it costs" and "The accurate
    integrator".
    """
    if not (tolerance > 0 and math.isfinite(tolerance)):
        raise ParameterError(f"tolerance must be a finite number > 0, got {tolerance!r}")
    settings = scenario.settings
    coarse_progress = fine_progress = None
    if progress is not None:
        # n coarse steps, then 2n fine ones: 3n in all (dopri5 reports simulated
        # microseconds, the same n for both runs; its tighter run costs about twice).
        def coarse_progress(done: int, n: int) -> None:
            progress(done, 3 * n)

        def fine_progress(done: int, n: int) -> None:
            progress(n // 2 + done, n // 2 + n)

    if settings.integrator == "dopri5":
        if dt is not None:
            raise ParameterError(
                "check_convergence: dt is RK4's step; with integrator = 'dopri5' the check "
                "tightens rtol and atol instead (leave dt out)"
            )
        rtol, atol = settings.rtol, settings.atol
        fine_rtol = max(rtol / CONVERGENCE_FACTOR, RTOL_RANGE[0])
        fine_atol = max(atol / CONVERGENCE_FACTOR, ATOL_RANGE[0])
        if fine_rtol == rtol:
            raise ParameterError(
                f"check_convergence: rtol = {rtol:g} is at its floor {RTOL_RANGE[0]:g}; there "
                "is no tighter run to compare it with (loosen rtol to check it)"
            )
        if progress is not None:

            def fine_progress(done: int, n: int) -> None:
                progress(n + 2 * done, 3 * n)

        coarse = simulate(scenario, progress=coarse_progress)
        fine = simulate(scenario, rtol=fine_rtol, atol=fine_atol, progress=fine_progress)
        refinement = (
            f"dopri5 at rtol = {rtol:g}, atol = {atol:g} against rtol = {fine_rtol:g}, "
            f"atol = {fine_atol:g}"
        )
        dt = settings.dt
    else:
        dt = settings.dt if dt is None else dt
        coarse = simulate(scenario, dt=dt, progress=coarse_progress)
        fine = simulate(scenario, dt=dt / 2, progress=fine_progress)
        refinement = ""
    changes: dict[str, float | None] = {}
    for name, a in coarse.metrics.as_dict().items():
        b = fine.metrics.as_dict()[name]
        if a is None and b is None:
            changes[name] = None
        elif a is None or b is None:
            changes[name] = math.inf  # defined at one step only: not converged
        else:
            changes[name] = abs(a - b) / abs(b) if b != 0 else abs(a - b)
    # Compare positions at the coarse run's sample times (the fine run's grid may differ).
    theta_fine = np.interp(coarse.t, fine.t, fine["theta"])
    dtheta = np.abs(coarse["theta"] - theta_fine)
    return ConvergenceReport(
        dt=dt,
        coarse=coarse,
        fine=fine,
        relative_change=changes,
        max_position_difference=float(dtheta.max()),
        tolerance=tolerance,
        refinement=refinement,
    )
