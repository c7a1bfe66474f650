"""The values of the C translator: precisions, bindings, and translated values.

Private to :mod:`frictionlab.codegen._translate`, which documents the subset.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from frictionlab.errors import TranslationError

__all__ = [
    "C_RESERVED", "FIXED", "FLAG", "REAL", "Const", "Input", "Precision", "StateStruct",
    "TranslationError", "Value", "flat", "leaves", "rebuild", "wrapped_call",
]  # fmt: skip

REAL = "real"
FLAG = "flag"
FIXED = re.compile(
    r"tmp_\d+|\(?-?[0-9.]+(e[-+]?\d+)?f?\)?|\(?-?(INFINITY|HUGE_VAL)\)?|FRICTIONLAB_\w+"
)
"""C that no assignment can change: a temporary, a literal, a macro."""

C_RESERVED = frozenset(
    """auto break case char const continue default do double else enum extern float for
    goto if inline int long register restrict return short signed sizeof static struct
    switch typedef union unsigned void volatile while _Bool _Complex _Imaginary fabs fabsf
    pow powf state""".split()
)


@dataclass(frozen=True)
class Precision:
    """How reals are written in C: ``double`` or ``float``.

    Attributes
    ----------
    name : str
        ``"double"`` or ``"float"``.
    """

    name: str

    def __post_init__(self) -> None:
        if self.name not in ("double", "float"):
            raise TranslationError(f"precision: double or float (got {self.name!r})")

    @property
    def single(self) -> bool:
        return self.name == "float"

    def literal(self, value: float) -> str:
        """``value`` as a C literal of this precision that reads back exactly."""
        value = float(value)
        if math.isnan(value):
            raise TranslationError("a NaN constant cannot be written as a C literal")
        if math.isinf(value):
            big = "INFINITY" if self.single else "HUGE_VAL"
            return big if value > 0 else f"(-{big})"
        # The shortest decimal that reads back as the same float (or double) exactly.
        text = str(np.float32(value)) if self.single else repr(value)
        if "e" not in text and "." not in text:
            text += ".0"
        if text.startswith("-"):
            return f"({text}{'f' if self.single else ''})"
        return text + ("f" if self.single else "")

    def function(self, name: str) -> str:
        return name + "f" if self.single else name


@dataclass(frozen=True)
class Input:
    """A top-level argument that stays an argument of the generated C function."""

    c_name: str


@dataclass(frozen=True)
class Const:
    """A top-level argument baked in: one macro per scalar (a tuple: one per element)."""

    macros: tuple[str, ...] | str


@dataclass(frozen=True)
class StateStruct:
    """A top-level state array, in C a pointer to a struct: ``state[i]`` is ``fields[i]``."""

    pointer: str
    fields: tuple[str, ...]


@dataclass
class Value:
    """A translated value: a scalar C expression, a flag, a tuple, or an integer constant."""

    kind: str  # REAL, FLAG, "tuple", "int"
    c: str = ""
    items: list[Value] = field(default_factory=list)
    number: int = 0

    def signature(self) -> Any:
        if self.kind == "tuple":
            return tuple(item.signature() for item in self.items)
        return REAL if self.kind == "int" else self.kind


def leaves(sig: Any, prefix: str) -> list[tuple[str, str]]:
    """Flattened (C name, scalar kind) of a value of signature ``sig`` named ``prefix``."""
    if isinstance(sig, tuple):
        out = []
        for i, s in enumerate(sig):
            out += leaves(s, f"{prefix}_{i}")
        return out
    return [(prefix, sig)]


def rebuild(sig: Any, names: list[str]) -> Value:
    """A value of signature ``sig`` whose leaves are the C variables ``names`` (consumed)."""
    if isinstance(sig, tuple):
        return Value("tuple", items=[rebuild(s, names) for s in sig])
    return Value(sig, names.pop(0))


def flat(value: Value) -> list[Value]:
    if value.kind == "tuple":
        return [leaf for item in value.items for leaf in flat(item)]
    return [value]


def wrapped_call(head: str, args: list[str], tail: str, pad: str, width: int = 96) -> str:
    """``head(arg, arg, ...)tail`` on one line, or its arguments wrapped under ``head``
    (one C line at most ``width`` characters where the arguments allow)."""
    line = f"{pad}{head}({', '.join(args)}){tail}"
    if len(line) <= width:
        return line
    inner = pad + "    "
    rows, row = [], inner
    for arg in args:
        piece = arg + ","
        if row.strip() and len(row) + 1 + len(piece) > width:
            rows.append(row.rstrip())
            row = inner
        row += piece + " "
    rows.append(row.rstrip()[:-1] + ")" + tail)
    return f"{pad}{head}(\n" + "\n".join(rows)
