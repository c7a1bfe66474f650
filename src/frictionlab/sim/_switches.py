"""The declared switching surfaces of a scenario's blocks, counted before composing.

A block's optional ``switch`` role (``docs/blocks.md``) returns a tuple of floats whose
sign changes are where its other functions jump; dopri5 locates them, RK4 counts them.
Its optional ``jump`` role maps the state there (discrete modes); it needs a ``switch``.
The generated loop needs their number (``N_SWITCH``), which these functions find by one
plain-Python call at the initial state.
"""

from __future__ import annotations

import math

from frictionlab.errors import BlockCompositionError

__all__ = ["switch_count", "switch_counts"]


def switch_count(
    block: str, owner: object, functions: tuple, raw: tuple, p: tuple, a: tuple, s: tuple,
    w: float,
) -> int:
    """How many switching functions the block's ``switch`` returns, called once at the
    initial state: a non-empty tuple of finite floats (``docs/blocks.md``); 0 without one
    (a ``jump`` without a ``switch`` is refused).

    ``raw`` is what ``block_params`` returned, ``p`` its checked floats: the plain-Python
    function reads them by name (``p.dv``) where ``raw`` is a NamedTuple.
    """
    roles = dict(functions)
    switch = roles.get("switch")
    if switch is None:
        if "jump" in roles:
            raise BlockCompositionError(
                f"{block} {type(owner).__name__}: its jump function "
                f"{roles['jump'].__name__} needs a switch function (role 'switch'), whose "
                "sign changes are where it jumps"
            )
        return 0
    if hasattr(raw, "_make"):
        p = raw._make(p)
    try:
        values = switch(p, a, s, w)
    except Exception as exc:  # a block's own bug, named with the block
        raise BlockCompositionError(
            f"{block} {type(owner).__name__}: its switch function {switch.__name__} failed "
            f"at the initial state ({type(exc).__name__}: {exc})"
        ) from None
    if not (isinstance(values, tuple) and values and all(
            isinstance(v, float | int) and math.isfinite(v) for v in values)):  # fmt: skip
        raise BlockCompositionError(
            f"{block} {type(owner).__name__}: its switch function {switch.__name__} must "
            f"return a non-empty tuple of finite floats, got {values!r} at the initial state"
        )
    return len(values)


def switch_counts(
    blocks: dict, functions: dict, raw: dict, params: dict, arrays: dict, initial: dict,
    w: float,
) -> dict:
    """``{"n_switch_friction": ..., "n_switch_compensator": ...}`` (:func:`switch_count`)
    of the engine's per-block dictionaries, for :class:`LoopLayout`."""
    return {
        f"n_switch_{name}": switch_count(
            name, blocks[name], functions[name], raw[name], params[name], arrays[name],
            initial[name], w,
        )
        for name in ("friction", "compensator")
    }
