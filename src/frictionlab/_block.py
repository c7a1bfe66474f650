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
    "NO_CAPABILITIES",
    "RK4_STABILITY_MARGIN",
    "BlockKernel",
    "Capabilities",
    "State",
    "batch_form",
    "block_function",
    "capabilities",
    "loop_parameter_name",
    "sgn",
]

RK4_STABILITY_MARGIN = 2.5
"""RK4's stability interval on the negative real axis is (-2.785, 0): a friction block's
``rk4_step_limit`` keeps its fastest mode's ``rate dt`` below this, with a margin."""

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
class Capabilities:
    """What a block declares it does, beyond the roles its kernel names.

    The engine, the results, the reports and the app read these (and the roles: a
    compensator with an ``estimate`` function reports a Coulomb coefficient, one with a
    ``velocity`` function a velocity estimate, a friction model with a ``stick``
    function has an exact stick phase); none of them asks for a block's type. A
    metric that needs a capability the block does not declare is ``None`` (``null`` in
    JSON, "n/a" in tables), decided before the run.

    Parameters
    ----------
    adapts_coulomb : bool
        Its ``estimate`` converges to the plant's ``Fc/J`` (an adaptive estimate): the
        settling time and overshoot of ``a_c_hat`` apply.
    friction_state : str or None
        The name of the plant friction model's state its own state estimates (the LuGre
        observer's ``z_hat`` estimates ``z``), ``None`` if none.
    lyapunov : bool
        It is the paper's adaptive observer, whose Lyapunov function (7)
        :meth:`~frictionlab.sim.result.SimulationResult.lyapunov` evaluates.

    References
    ----------
    ``docs/blocks.md`` ("Capabilities").
    """

    adapts_coulomb: bool = False
    friction_state: str | None = None
    lyapunov: bool = False


NO_CAPABILITIES = Capabilities()
"""What a block that declares nothing gets."""


def capabilities(block: object) -> Capabilities:
    """The :class:`Capabilities` a block declares (its ``capabilities``), else none."""
    declared = getattr(block, "capabilities", NO_CAPABILITIES)
    return declared if isinstance(declared, Capabilities) else NO_CAPABILITIES


def loop_parameter_name(field: str) -> str:
    """How a field of a block's parameter tuple reads in messages: ``inv_ws`` is ``1/ws``."""
    return f"1/{field[4:]}" if field.startswith("inv_") else field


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

    @property
    def roles(self) -> frozenset:
        """The roles the block defines (a role it lacks is absent, never a stub)."""
        return frozenset(self.functions)

    def has(self, role: str) -> bool:
        """Whether the block defines the optional function ``role``."""
        return role in self.functions

    def function(self, role: str):
        """The plain-Python block function of ``role`` (what the engine compiles)."""
        import importlib
        import sys

        entry = self.functions[role]
        if callable(entry):
            return entry
        # sys.modules first: import_module's own lookup was a third of building a sweep
        # run's loop inputs (9 roles a run).
        module = sys.modules.get(self.module) or importlib.import_module(self.module)
        return getattr(module, entry)


def block_function(function=None, *, batch=None):
    """Mark ``function`` as a compiled block function; it stays plain Python here.

    The engine (:mod:`frictionlab.sim._codegen`) copies the source of every marked
    function a block names, and of every marked function those call, into the module it
    generates for a combination of blocks, and numba compiles that module (``cache``,
    ``inline="always"``, ``error_model="numpy"``, :data:`FASTMATH`). So a block module
    imports no numba, and each function keeps a pure-Python twin that tests call with
    floats. A marked function may use ``math``, ``numpy as np``, numeric module
    constants and other marked functions, nothing else; no closure, nested function,
    lambda or default argument (the engine refuses them, naming the block, the function
    and the name).

    A role function reads its parameters by name, ``p.Fc``: ``block_params`` returns a
    :class:`typing.NamedTuple` (declared once per block), which the plain-Python twin
    reads as it is and the generated code as a plain tuple (``p.Fc`` becomes ``p[0]``).
    It unpacks its states by name, ``w_hat, a_c_hat = s``, checked against
    ``block_states``. ``tuple(f(i) for i in range(len(s)))`` and
    ``sum(f(i) for i in range(len(s)))`` are unrolled for the instance's state count.

    Examples
    --------
    >>> from frictionlab._block import block_function
    >>> @block_function
    ... def double(p, a, s, w):
    ...     return 2.0 * w
    >>> double((), (), (), 1.5)
    3.0

    ``@block_function(batch=g)`` names ``g`` (itself a block function, of the same
    arguments and results) as the function's **batch form**: what the batch kernel
    (:mod:`frictionlab.sim._batch`, 8 runs per AVX-512 instruction) compiles in its place.
    A block declares one where its function reads a table at an index that differs from
    run to run: vectorised, each such read is a gather, which costs more than computing
    the value (LuGre's ``1/h(w)``, ``docs/performance.md``, "The batch kernel"). The two
    forms must agree to a few units in the last place; a test of the block says how
    closely, and the batch kernel's metrics are checked against the single loop's.
    """
    if function is None:
        return lambda f: block_function(f, batch=batch)
    if batch is not None:
        if not getattr(batch, "__block_function__", False):
            from frictionlab.errors import BlockCompositionError

            raise BlockCompositionError(
                f"{function.__qualname__}: its batch form must itself be a "
                f"@block_function, not {batch!r}"
            )
        function.__batch_form__ = batch
    function.__block_function__ = True
    return function


def batch_form(function):
    """The function the batch kernel compiles for block function ``function`` (its
    declared batch form, or itself)."""
    return getattr(function, "__batch_form__", function)


@block_function
def sgn(x: float) -> float:
    """Signum with ``sgn(0) = 0``."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0
