"""The compiled loop's inputs for a scenario: checked again, then layout, numbers, state.

:func:`loop_inputs` is the one door into the compiled loop (``docs/architecture.md``):
the scenario is validated again, whole (:func:`checked_scenario`), each block's
functions, states, numbers and arrays become a :class:`LoopLayout` and the parameter
tuple ``P``, and every number handed over is checked to be finite. A sampled loop
(``controller.sample_time``) adds its held values and the discrete observer's state
(:mod:`frictionlab.sim._sampled`).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from frictionlab._block import loop_parameter_name
from frictionlab._params import ParameterError, bounded_repr
from frictionlab.sim import kernel
from frictionlab.sim._codegen import LoopLayout
from frictionlab.sim._sampled import SAMPLED_CONSTANTS, sampled_parts
from frictionlab.sim._switches import switch_counts
from frictionlab.sim.scenario import Scenario

__all__ = ["LoopInputs", "checked_scenario", "loop_inputs"]


def checked_scenario(scenario: object, **settings: float | None) -> Scenario:
    """Validate ``scenario`` again, whole, at the door into the loop; return the checked copy.

    Every parameter object validates itself where it is built, but pydantic's
    ``model_copy(update=...)`` (or assigning through ``object.__setattr__``) bypasses that.
    This re-validates the dumped tree (0.6 ms for a paper scenario, 70 ms with a
    100,000-point sampled reference, on the 2-core development machine), so no
    unvalidated number reaches the compiled loop, whoever built the scenario.
    ``settings`` (``dt=…``; ``None`` values ignored) replace the scenario's before that
    one validation, as :meth:`Scenario.with_settings` would, and their errors read as its.

    Raises
    ------
    ParameterError
        ``scenario`` is not a :class:`Scenario`, or a value is out of its range; the
        message names the path (``plant.J``) and the allowed range.
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError(
            f"simulate needs a frictionlab Scenario, not {type(scenario).__name__} "
            f"({bounded_repr(scenario)}); build one with Scenario(...) or Scenario.from_dict"
        )
    name = scenario.__dict__.get("name", "?")
    changes = {k: v for k, v in settings.items() if v is not None}
    source = name if changes else f"scenario {bounded_repr(name)}"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # pydantic warns while dumping a wrong type
            data = scenario.model_dump(warnings=False)
        if changes:
            data["settings"].update(changes)
        return Scenario.from_dict(data, source=source)
    except ParameterError:
        raise
    except (TypeError, ValueError, AttributeError) as exc:  # a field holds a foreign object
        raise ParameterError(
            f"scenario {bounded_repr(name)}: cannot be validated: {bounded_repr(str(exc), 300)}"
        ) from None


@dataclass(frozen=True)
class LoopInputs:
    """What the compiled loop of one scenario needs (:func:`loop_inputs`).

    Attributes
    ----------
    layout : LoopLayout
        The combination of block functions and state counts (one compiled module each).
    P : tuple
        ``(plant, friction, friction arrays, controller, compensator, compensator arrays,
        reference, reference arrays)``, tuples of floats or of float64 arrays.
    x0 : ndarray
        The initial state: ``theta, w``, then the friction, controller and compensator
        states.
    state_names : tuple of str
        A name per state (``theta``, ``w``, ``friction.z``, ``controller.r_f``, ...).
    friction_states : tuple of State
        The friction model's states, recorded in the trace after the fixed columns.
    compensator_states : tuple of State
        The compensator's states, recorded after the friction model's
        (:func:`frictionlab.sim.series.compensator_column` names their columns).
    sampled : SampledParts or None
        A sampled loop's sample times, discrete observer and held values
        (:mod:`frictionlab.sim._sampled`); None for a continuous loop.

    References
    ----------
    ``docs/blocks.md``.
    """

    layout: LoopLayout
    P: tuple
    x0: np.ndarray
    state_names: tuple
    friction_states: tuple
    compensator_states: tuple = ()
    sampled: Any = None

    @property
    def trace_columns(self) -> int:
        """Columns of the trace array the loop fills."""
        return kernel.N_OUT + len(self.friction_states) + len(self.compensator_states)


def _functions(block: str, kernel_ref, owner: object) -> tuple:
    """``((role, function), ...)`` of a block, sorted by role."""
    try:
        return tuple(sorted((role, kernel_ref.function(role)) for role in kernel_ref.functions))
    except (ImportError, AttributeError) as exc:
        raise ParameterError(
            f"{block} {type(owner).__name__}: its kernel {kernel_ref} cannot be found ({exc})"
        ) from None


def _floats(scenario: Scenario, block: str, owner: object, values: tuple) -> tuple:
    """``values`` as a plain tuple of floats, each finite; a named tuple's fields name
    the one that is not (``1/friction.ws`` for the field ``inv_ws``)."""
    names = getattr(values, "_fields", ())
    numbers = tuple(float(v) for v in values)
    for i, value in enumerate(numbers):
        if not math.isfinite(value):
            if i < len(names):
                name = loop_parameter_name(names[i])
                what = f"1/{block}.{name[2:]}" if name.startswith("1/") else f"{block}.{name}"
            else:
                what = f"number {i} of {block} ({type(owner).__name__})"
            raise ParameterError(
                f"scenario {scenario.name!r}: the loop parameter {what} is {value} (a value "
                "too large or, for a reciprocal, too small to compute with in float64)"
            )
    return numbers


_NO_ARRAY = np.zeros(1)


def _arrays(scenario: Scenario, block: str, owner: object, arrays: tuple) -> tuple:
    # Fresh, writeable, C-contiguous float64 copies: numba types a read-only array
    # differently, and one more array type would mean one more compilation.
    out = tuple(np.array(a, dtype=np.float64, order="C") for a in arrays)
    if not all(np.isfinite(a).all() for a in out):
        raise ParameterError(
            f"scenario {scenario.name!r}: {block} ({type(owner).__name__}) has a table that "
            "is not finite (values too large or too small to compute with in float64)"
        )
    return out if out else (_NO_ARRAY,)


def loop_inputs(scenario: Scenario) -> LoopInputs:
    """The compiled loop's inputs for ``scenario``: layout, parameters, initial state.

    ``scenario`` is validated again first (:func:`checked_scenario`), and every number
    handed to the loop is checked to be finite (a reciprocal of a subnormal value
    overflows).

    Raises
    ------
    ParameterError
        A value out of range, or one whose derived loop parameter is not finite.

    References
    ----------
    ``docs/blocks.md``.
    """
    return _inputs_of_checked(checked_scenario(scenario))


def _inputs_of_checked(scenario: Scenario) -> LoopInputs:
    """:func:`loop_inputs` of a scenario :func:`checked_scenario` returned."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # overflow: refused in _floats
        return _loop_inputs(scenario)


_STATEFUL = ("friction", "controller", "compensator")


class _PlantParams(NamedTuple):
    J: float
    inv_J: float


def _loop_inputs(scenario: Scenario) -> LoopInputs:
    plant = scenario.plant
    blocks = {
        "friction": scenario.friction,
        "controller": scenario.controller.resolve(plant.J),
        "compensator": scenario.compensator,
        "reference": scenario.reference,
    }
    functions = {name: _functions(name, block.kernel, block) for name, block in blocks.items()}
    states = {name: tuple(blocks[name].block_states()) for name in _STATEFUL}
    raw = {
        name: block.block_params() if name == "reference" else block.block_params(plant)
        for name, block in blocks.items()
    }
    initial = {}
    for name in _STATEFUL:
        initial[name] = _floats(scenario, name, blocks[name], blocks[name].block_initial(plant))
        if len(initial[name]) != len(states[name]):
            raise ParameterError(
                f"{name} {type(blocks[name]).__name__}: block_initial gives "
                f"{len(initial[name])} values for {len(states[name])} states"
            )
    params = {
        name: _floats(scenario, name, block, raw[name])
        or (0.0,)  # numba needs a typed tuple; an unused 0 stands for "no numbers"
        for name, block in blocks.items()
    }
    arrays = {
        name: _arrays(scenario, name, blocks[name], blocks[name].block_arrays())
        for name in ("friction", "compensator", "reference")
    }
    times = scenario.sampling
    sampled = sampled_parts(scenario, times) if times is not None else None
    layout = LoopLayout(
        friction=functions["friction"],
        controller=functions["controller"],
        compensator=functions["compensator"],
        reference=functions["reference"],
        n_friction=len(states["friction"]),
        n_controller=len(states["controller"]),
        n_compensator=len(states["compensator"]),
        constants=kernel.LOOP_CONSTANTS + (SAMPLED_CONSTANTS if sampled else ()),
        names=tuple(
            (name, getattr(raw[name], "_fields", None),
             tuple(s.name for s in states.get(name, ())))
            for name in blocks
        ),
        **switch_counts(blocks, functions, raw, params, arrays, initial, plant.w0),
        sampled=sampled.layout if sampled else (),
    )  # fmt: skip
    P = (
        _floats(scenario, "plant", plant, _PlantParams(plant.J, 1.0 / plant.J)),
        params["friction"],
        arrays["friction"],
        params["controller"],
        params["compensator"],
        arrays["compensator"],
        params["reference"],
        arrays["reference"],
    ) + (sampled.P if sampled else ())
    x0 = np.array(
        [plant.theta0, plant.w0, *(v for name in _STATEFUL for v in initial[name])], dtype=float
    )
    names = ("theta", "w") + tuple(
        f"{block}.{state.name}" for block in _STATEFUL for state in states[block]
    )
    return LoopInputs(layout, P, x0, names, states["friction"], states["compensator"], sampled)
