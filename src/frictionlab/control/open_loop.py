"""The open-loop "controller": the reference's value is the torque applied to the plant.

A measured log's input drives a simulated axis through the blocks of the closed loop
(``docs/blocks.md``) with no loop written beside the engine: the log's input samples
are a :class:`~frictionlab.sim.reference.Sampled` reference (its value, linearly
interpolated between samples, is then a torque in N·m, not a position), and this block
hands it to the plant as ``u_p = r − offset``. Output-error identification
(:mod:`frictionlab.estimation.output_error`) simulates the axis this way.
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function
from frictionlab._params import Params
from frictionlab.control._sampling import sample_time_field

__all__ = ["OpenLoop"]


class OpenLoopParams(NamedTuple):
    """The number of :func:`open_loop_control`."""

    offset: float  # N·m


@block_function
def open_loop_control(p, s, r, r_dot, theta, w):
    """``u_p = r − offset``; no states, no tracking error."""
    return r - p.offset, 0.0, r, ()


@block_function
def open_loop_error(p, s, r, theta):
    """An open loop tracks nothing: ``e = 0``."""
    return 0.0


class OpenLoop(Params):
    """No feedback: the reference's value is the torque, ``u_p = r − offset``.

    With a :class:`~frictionlab.sim.reference.Sampled` reference of a log's input
    (N·m, or N on a linear axis) the scenario simulates the axis driven by that input,
    open loop: ``J w' = r(t) − offset − F(w, z)``. The tracking error and its metrics
    (ITAE, IAE, ...) are zero.

    Parameters
    ----------
    offset : float
        A constant torque the axis feels beside friction (load, gravity, the drive's
        offset), N·m, any sign: the ``offset`` term of least squares.

    Examples
    --------
    >>> from frictionlab.control import OpenLoop
    >>> OpenLoop(offset=0.1).block_params(None)
    OpenLoopParams(offset=0.1)

    References
    ----------
    ``docs/blocks.md`` (the controller's roles); ``docs/measured-data.md``
    (output-error identification).
    """

    kind: Literal["open-loop"] = "open-loop"
    offset: float = Field(default=0.0, description="constant load torque, N·m (any sign)")
    sample_time: float | None = sample_time_field()

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"control": "open_loop_control", "error": "open_loop_error"}
    )

    def resolve(self, J: float) -> OpenLoop:
        """This block (nothing depends on the plant)."""
        return self

    def block_states(self) -> tuple[State, ...]:
        """None."""
        return ()

    def block_initial(self, plant) -> tuple[float, ...]:
        return ()

    def block_params(self, plant) -> OpenLoopParams:
        return OpenLoopParams(self.offset)
