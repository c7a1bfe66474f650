"""The ``sample_time`` field every controller has (``docs/sampled-control.md``)."""

from __future__ import annotations

from typing import Any

from pydantic import Field

__all__ = ["sample_time_field"]


def sample_time_field() -> Any:
    """``sample_time``: ``None`` (continuous, the default) or a sample time in s, ``> 0``.

    With a sample time the controller (and the compensator, whose own ``sample_time``
    defaults to it) runs at the sample instants and holds its torque in between (zero-order
    hold) around the continuous plant; ``docs/sampled-control.md``.
    """
    return Field(
        default=None,
        gt=0,
        allow_inf_nan=False,
        description="sample time, s (> 0; absent: continuous)",
    )
