"""The message of an RK4 run whose state became non-finite (the single loop's and the
batch kernel's, :mod:`frictionlab.sim.many`: one text for both)."""

from __future__ import annotations

from frictionlab.errors import SimulationError

__all__ = ["nonfinite_error"]


def nonfinite_error(scenario, state_names: tuple, x, n_done: int) -> SimulationError:
    """The error of a run whose RK4 step ``n_done`` ended non-finite from the state ``x``.

    Parameters
    ----------
    scenario : Scenario
        The run (checked), its settings the run's.
    state_names : tuple of str
        A name per state (:attr:`~frictionlab.sim.engine.LoopInputs.state_names`).
    x : array_like, shape (n_states,)
        The state at the start of that step, SI units.
    n_done : int
        The step's index.
    """
    settings = scenario.settings
    state = ", ".join(f"{n}={v:.6g}" for n, v in zip(state_names, x, strict=True))
    return SimulationError(
        f"scenario {scenario.name!r}: the state became non-finite in the RK4 step from "
        f"t = {n_done * settings.dt:.9g} s (step {n_done} of {settings.n_steps}, "
        f"dt = {settings.dt:g} s); state at the start of that step: {state}." + _step_hint(scenario)
    )


def _step_hint(scenario) -> str:
    """What to try after a blow-up: the friction block's own word on RK4, if it has one."""
    hint = getattr(scenario.friction, "rk4_hint", None)
    if callable(hint):
        return f" {hint()} Otherwise the loop itself may be unstable."
    return " The loop may be unstable, or dt too large for its fastest mode."
