"""Dependency-free C99 for a streaming observer: ``frictionlab_observer.h/.c`` and friends.

:func:`generate_observer_c` takes a built streaming observer (so its gains have passed
the discretisation's stability limits, :mod:`frictionlab.observers.streaming`), bakes
its numbers into constants, translates its step kernel's own source into C
(:mod:`frictionlab.codegen._translate`) and renders the files from the Jinja2
templates shipped in ``codegen/templates``. :func:`write_observer_c` writes them into a
folder, whole or not at all. See ``docs/codegen.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from frictionlab import __version__
from frictionlab._params import ParameterError
from frictionlab.codegen._translate import Const, Input, Precision, StateStruct, Translator
from frictionlab.observers import _streaming_kernels as kern
from frictionlab.observers.regressor import REGRESSOR_TERMS
from frictionlab.observers.streaming import (
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)

__all__ = [
    "OBSERVERS",
    "PRECISIONS",
    "GeneratedObserver",
    "generate_observer_c",
    "observer_from_gains",
    "write_observer_c",
]

OBSERVERS = ("adaptive", "friedland-park", "multi-parameter")
"""The observers ``codegen`` writes C for (:attr:`StreamingObserverBase.observer` names)."""
PRECISIONS = ("double", "float")
"""The C types of the generated reals."""

SKETCH = "frictionlab_compensation"
"""Folder and file name of the Arduino sketch."""

_VELOCITY, _INPUT = "rad/s or m/s", "N·m or N"
_MULTI_FIELDS = (
    ("w_prev", _VELOCITY, "the previous sample's velocity"),
    ("u_prev", _INPUT, "the previous sample's input"),
    ("started", "1", "0 before the first sample, then 1"),
    ("w_hat", _VELOCITY, "velocity estimate"),
) + tuple(
    (f"theta_{t}", "1/s" if t == "viscous" else "rad/s² or m/s²", f"{t} parameter divided by J")
    for t in REGRESSOR_TERMS
)
_FP_FIELDS = (
    *_MULTI_FIELDS[:3],
    ("a_c_hat", "rad/s² or m/s²", "Coulomb estimate a_c = Fc/J"),
)
_KERNELS = {
    "adaptive": (kern.multi_parameter_step, _MULTI_FIELDS),
    "multi-parameter": (kern.multi_parameter_step, _MULTI_FIELDS),
    "friedland-park": (kern.friedland_park_step, _FP_FIELDS),
}
_SAMPLE_CHECK = kern._sample_ok
_MACRO_NAMES = {"K": "K", "J": "J", "inv_J": "INV_J", "Ts": "TS", "k": "FP_K", "mu": "FP_MU"}
_MACRO_MEANINGS = {
    "K": "velocity-observer gain K, 1/s",
    "J": "observer inertia J, kg·m² or kg",
    "inv_J": "1/J",
    "Ts": "sample time Ts, s",
    "k": "Friedland–Park gain k of g(w) = k|w|^mu",
    "mu": "Friedland–Park exponent mu",
}


@dataclass(frozen=True)
class GeneratedObserver:
    """The generated files of one observer, not yet written.

    Attributes
    ----------
    observer : str
        One of :data:`OBSERVERS`.
    precision : str
        ``"double"`` or ``"float"``.
    state_fields : tuple of str
        The C state struct's fields in order: the Python kernel's state array, index for
        index (``harness.c`` prints them after the estimate).
    files : mapping of str to str
        Relative path -> text: ``frictionlab_observer.h``, ``frictionlab_observer.c``,
        ``harness.c``, ``README.md`` and the Arduino sketch
        ``frictionlab_compensation/frictionlab_compensation.ino`` (with a copy of the
        observer's two files beside it, so the sketch folder builds as it is).

    References
    ----------
    ``docs/codegen.md``.
    """

    observer: str
    precision: str
    state_fields: tuple[str, ...]
    files: Mapping[str, str]

    def write_into(self, folder: str | Path) -> list[Path]:
        """Write the files into the existing folder ``folder`` (a staging folder: see
        :func:`write_observer_c` for the whole-or-nothing write); returns their paths."""
        folder = Path(folder)
        paths = []
        for relative, text in self.files.items():
            path = folder / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            paths.append(path)
        return paths


def observer_from_gains(
    observer: str,
    *,
    J: float,
    Ts: float,
    K: float | None = None,
    L: float | None = None,
    gamma: Mapping[str, float] | None = None,
    terms: tuple[str, ...] = ("coulomb", "viscous", "offset"),
    k: float | None = None,
    mu: float = 1.0,
) -> StreamingAdaptiveObserver | StreamingFriedlandPark | StreamingMultiParameterObserver:
    """Build the streaming observer ``codegen`` names from its gains (its checks apply).

    Parameters
    ----------
    observer : str
        ``"adaptive"`` (needs ``K``, ``L``), ``"multi-parameter"`` (``K``, ``gamma`` per
        term of ``terms``) or ``"friedland-park"`` (``k``, ``mu``).
    J, Ts : float
        Observer inertia kg·m² or kg, sample time s.
    K : float, optional
        Velocity-observer gain, 1/s (``K·Ts <= 2``).
    L : float, optional
        Adaptation gain of the paper's observer, 1/s² (``L·Ts² <= 4``).
    gamma : mapping of str to float, optional
        Multi-parameter gains by term.
    terms : tuple of str
        Multi-parameter regressor terms.
    k, mu : float
        Friedland–Park gain and exponent (``k mu |w|^(mu-1) Ts <= 2``).

    Returns
    -------
    StreamingAdaptiveObserver or StreamingFriedlandPark or StreamingMultiParameterObserver

    Raises
    ------
    ParameterError
        An unknown observer, a missing or extra gain, or a gain beyond the
        discretisation's limit (named, with the largest allowed value).

    Examples
    --------
    >>> observer_from_gains("adaptive", J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3).observer
    'adaptive'
    """
    given = {"K": K, "L": L, "gamma": gamma, "k": k}
    needs = {"adaptive": ("K", "L"), "multi-parameter": ("K", "gamma"), "friedland-park": ("k",)}
    if observer not in needs:
        raise ParameterError(f"observer: one of {', '.join(OBSERVERS)} (got {observer!r})")
    for name, value in given.items():
        if (value is None) == (name in needs[observer]):
            what = "needs" if value is None else "takes no"
            raise ParameterError(f"{name}: the {observer} observer {what} {name}")
    if observer == "adaptive":
        return StreamingAdaptiveObserver(J=J, K=K, L=L, Ts=Ts)
    if observer == "friedland-park":
        return StreamingFriedlandPark(J=J, k=k, mu=mu, Ts=Ts)
    missing = [t for t in terms if t not in gamma]
    extra = [t for t in gamma if t not in terms]
    if missing or extra:
        raise ParameterError(
            f"gamma: needs one gain per term of {list(terms)} (missing {missing}, extra {extra})"
        )
    return StreamingMultiParameterObserver(
        J=J, K=K, gamma=tuple(gamma[t] for t in terms), Ts=Ts, terms=terms
    )


def _environment() -> Any:
    import jinja2

    return jinja2.Environment(
        loader=jinja2.PackageLoader("frictionlab.codegen", "templates"),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        autoescape=False,
    )


def generate_observer_c(observer: Any, precision: str = "double") -> GeneratedObserver:
    """The C99 of ``observer``'s step, with its gains and initial state baked in.

    Parameters
    ----------
    observer : StreamingAdaptiveObserver, StreamingMultiParameterObserver or StreamingFriedlandPark
        A built observer (its gains have passed the stability limits). Only its numbers
        and kind are read; its current state is not (the C starts from the initial one).
    precision : str
        ``"double"`` (equal to the Python observer to rounding) or ``"float"`` (for a
        microcontroller without a double FPU; within the bound of ``docs/codegen.md``).

    Returns
    -------
    GeneratedObserver

    Raises
    ------
    ParameterError
        An unknown precision or an object that is not a streaming observer.

    References
    ----------
    ``docs/codegen.md``; the scheme: ``docs/multi-parameter-observer.md``.

    Examples
    --------
    >>> from frictionlab.observers import StreamingAdaptiveObserver
    >>> obs = StreamingAdaptiveObserver(J=3.8623e-4, K=72.0, L=1296.0, Ts=1e-3)
    >>> sorted(generate_observer_c(obs, "float").files)[:2]
    ['README.md', 'frictionlab_compensation/frictionlab_compensation.ino']
    """
    if precision not in PRECISIONS:
        raise ParameterError(f"precision: one of {', '.join(PRECISIONS)} (got {precision!r})")
    kind = getattr(observer, "observer", None)
    if kind not in _KERNELS or not hasattr(observer, "kernel_arguments"):
        raise ParameterError(
            f"observer: a streaming observer ({', '.join(OBSERVERS)}); "
            f"got {type(observer).__name__}"
        )
    prec = Precision(precision)
    step, fields = _KERNELS[kind]
    names = tuple(f[0] for f in fields)
    arguments = observer.kernel_arguments()
    initial = np.asarray(arguments.pop("state"), dtype=np.float64)
    macros, bindings = [], {}
    for name, value in arguments.items():
        if name == "gamma":
            slot_macros = tuple(f"FRICTIONLAB_GAMMA_{t.upper()}" for t in REGRESSOR_TERMS)
            for macro, term, g in zip(slot_macros, REGRESSOR_TERMS, value, strict=True):
                meaning = f"adaptation gain of {term} (0: not estimated)"
                macros.append((macro, prec.literal(g), meaning))
            bindings[name] = Const(slot_macros)
        else:
            macro = f"FRICTIONLAB_{_MACRO_NAMES[name]}"
            macros.append((macro, prec.literal(value), _MACRO_MEANINGS[name]))
            bindings[name] = Const(macro)
    speed = observer.speed_limit
    macros.append(
        ("FRICTIONLAB_SPEED_LIMIT", prec.literal(speed), "largest |w| of a sample, rad/s or m/s")
    )
    bindings.update(state=StateStruct("state", names), w=Input("w"), u=Input("u"))
    tr = Translator(prec)
    step_c = tr.top_level(
        step, bindings,
        "frictionlab_real frictionlab_observer_step(frictionlab_observer_state *state,\n"
        "                                           frictionlab_real w, frictionlab_real u)",
    )  # fmt: skip
    check_c = tr.top_level(
        _SAMPLE_CHECK,
        {"w": Input("w"), "u": Input("u"), "speed_limit": Const("FRICTIONLAB_SPEED_LIMIT")},
        "int frictionlab_observer_sample_ok(frictionlab_real w, frictionlab_real u)",
    )
    context = {
        "version": __version__,
        "observer": kind,
        "precision": precision,
        "real": precision,
        "macros": macros,
        "fields": fields,
        "initial": [prec.literal(v) for v in initial],
        "static_functions": tr.static_functions(),
        "step": step_c,
        "sample_ok": check_c,
        "kernel": f"{step.py_func.__module__}.{step.py_func.__name__}",
        "description": _describe(observer),
        "speed_limit": "none" if math.isinf(speed) else f"{speed:.6g} rad/s or m/s",
        "Ts": arguments["Ts"],
        "sketch": SKETCH,
        "suffix": "f" if prec.single else "",
    }
    env = _environment()
    render = {name: env.get_template(name + ".j2").render(context) for name in (
        "frictionlab_observer.h", "frictionlab_observer.c", "harness.c", "README.md",
    )}  # fmt: skip
    sketch = env.get_template("sketch.ino.j2").render(context)
    files = dict(sorted({
        **render,
        f"{SKETCH}/{SKETCH}.ino": sketch,
        f"{SKETCH}/frictionlab_observer.h": render["frictionlab_observer.h"],
        f"{SKETCH}/frictionlab_observer.c": render["frictionlab_observer.c"],
    }.items()))  # fmt: skip
    return GeneratedObserver(kind, precision, names, MappingProxyType(files))


def _describe(observer: Any) -> str:
    values = observer.kernel_arguments()
    if observer.observer == "friedland-park":
        return f"k = {values['k']:.17g}, mu = {values['mu']:.17g}"
    gains = ", ".join(
        f"{t} {g:.17g}" for t, g in zip(REGRESSOR_TERMS, values["gamma"], strict=True) if g
    )
    return f"K = {values['K']:.17g} 1/s, gains: {gains}"


def write_observer_c(generated: GeneratedObserver, out: str | Path) -> list[Path]:
    """Write ``generated.files`` into the folder ``out``, replaced whole or not at all.

    Parameters
    ----------
    generated : GeneratedObserver
    out : str or Path
        The folder: missing, empty, or one frictionlab wrote (see :mod:`frictionlab.io.atomic`).

    Returns
    -------
    list of Path
        The written files, under ``out``.

    Examples
    --------
    >>> write_observer_c(generate_observer_c(obs), "observer_c")  # doctest: +SKIP
    """
    from frictionlab.io.atomic import atomic_directory

    out = Path(out)
    with atomic_directory(out) as staging:
        generated.write_into(staging)
    return [out / relative for relative in generated.files]
