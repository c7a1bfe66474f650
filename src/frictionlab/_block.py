"""The block contract: states, compiled functions, and the numba options they share.

Every block of the closed loop (friction model, compensator, reference, controller) is a
parameter class that names its states (:class:`State`), the module and names of its
compiled functions (:class:`BlockKernel`) and the numbers they read; the engine
(:mod:`frictionlab.sim._codegen`) composes them into one compiled loop. See
``docs/blocks.md`` for the contract and the signature of each role.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

__all__ = [
    "FASTMATH",
    "BlockKernel",
    "State",
    "block_function",
    "sgn",
]

FASTMATH = frozenset({"contract", "arcp"})
"""Fused multiply-add and reciprocal arithmetic only: no assumption about NaN or infinity,
so the finiteness check of every step stays valid."""


@dataclass(frozen=True)
class State:
    """One state of a block: its name in traces and messages, its SI unit, what it is.

    Parameters
    ----------
    name : str
        Identifier, unique within the block (``"z"``, ``"w_hat"``).
    unit : str
        SI unit (``"rad"``, ``"rad/s"``).
    description : str
        One line.

    References
    ----------
    ``docs/blocks.md``.
    """

    name: str
    unit: str
    description: str = ""


@dataclass(frozen=True)
class BlockKernel:
    """Where a block's compiled functions live: an importable module and a name per role.

    Parameters
    ----------
    module : str
        Importable module path, usually the defining module's ``__name__``.
    functions : mapping of str to str or function
        Role (``"force"``, ``"output"``, ...; ``docs/blocks.md``) to the name of a
        function of ``module``, or to a ``@block_function`` itself (one another block
        defines: the same function serves both).

    References
    ----------
    ``docs/blocks.md``.
    """

    module: str
    functions: Any = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "functions", MappingProxyType(dict(self.functions)))

    def has(self, role: str) -> bool:
        """Whether the block defines the optional function ``role``."""
        return role in self.functions

    def function(self, role: str):
        """The plain-Python block function of ``role`` (what the engine compiles)."""
        import importlib

        entry = self.functions[role]
        if callable(entry):
            return entry
        return getattr(importlib.import_module(self.module), entry)


def block_function(function):
    """Mark ``function`` as a compiled block function; it stays plain Python here.

    The engine (:mod:`frictionlab.sim._codegen`) copies the source of every marked
    function a block names, and of every marked function those call, into the module it
    generates for a combination of blocks, and numba compiles that module (``cache``,
    ``inline="always"``, ``error_model="numpy"``, :data:`FASTMATH`). So a block module
    imports no numba, and each function keeps a pure-Python twin that tests call with
    floats. A marked function may use ``math``, ``numpy as np``, numeric module
    constants and other marked functions, nothing else.

    Examples
    --------
    >>> from frictionlab._block import block_function
    >>> @block_function
    ... def double(p, a, s, w):
    ...     return 2.0 * w
    >>> double((), (), (), 1.5)
    3.0
    """
    function.__block_function__ = True
    return function


@block_function
def sgn(x: float) -> float:
    """Signum with ``sgn(0) = 0``."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0
