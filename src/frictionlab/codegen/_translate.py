"""A restricted translator from the streaming kernels' own Python source to C99.

The generated C is not a second copy of the observers' equations: it is translated from
the source of the very functions numba compiles (``observers/_streaming_kernels.py`` and
the regressor they call), so an edit there changes the C at the next ``codegen``, and
the equivalence tests (``tests/codegen``) hold the two to the same numbers.

The subset is what those kernels use, and anything else is refused with a
:class:`TranslationError` naming the construct and its line, never guessed at:

* a function of positional arguments; statements ``x = e``, ``a, b = e`` (also into
  ``state[i]``), ``if``/``elif``/``else``, ``return``, ``for i in range(N)`` with a
  constant ``N`` (unrolled), docstrings;
* expressions over floats: ``+ - * /``, ``**`` with a float exponent (``pow``), unary
  ``-``, one comparison, ``and``/``or``/``not`` over comparisons, ``abs`` (``fabs``),
  ``np.inf``, tuples and constant subscripts of them, calls of other such functions
  (through numba dispatchers to their ``py_func``), module integer constants.

Each Python function becomes one ``static`` C function per combination of argument
kinds (a scalar, a flag, a tuple): tuples are flattened into one C variable or argument
per element, a tuple result is returned through pointers. Every binary operation is
parenthesised as Python nests it, and literals and constants are written so they round
trip exactly, so a double-precision build evaluates the same operations in the same
order as the kernel (which numba compiles without ``fastmath``; gcc in ``-std=c99``
does not contract ``a*b + c`` into a fused multiply-add either).
"""

from __future__ import annotations

import ast
import inspect
import math
import re
import textwrap
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from frictionlab.errors import FrictionLabError

__all__ = ["Const", "Input", "Precision", "StateStruct", "TranslationError", "Translator"]

REAL = "real"
FLAG = "flag"
_FIXED = re.compile(
    r"tmp_\d+|\(?-?[0-9.]+(e[-+]?\d+)?f?\)?|\(?-?(INFINITY|HUGE_VAL)\)?|FRICTIONLAB_\w+"
)
"""C that no assignment can change: a temporary, a literal, a macro."""

C_RESERVED = frozenset(
    """auto break case char const continue default do double else enum extern float for
    goto if inline int long register restrict return short signed sizeof static struct
    switch typedef union unsigned void volatile while _Bool _Complex _Imaginary fabs fabsf
    pow powf state""".split()
)


class TranslationError(FrictionLabError, TypeError):
    """A kernel uses a construct the C translator does not know (a bug to fix here)."""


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
class _Value:
    """A translated value: a scalar C expression, a flag, a tuple, or an integer constant."""

    kind: str  # REAL, FLAG, "tuple", "int"
    c: str = ""
    items: list[_Value] = field(default_factory=list)
    number: int = 0

    def signature(self) -> Any:
        if self.kind == "tuple":
            return tuple(item.signature() for item in self.items)
        return REAL if self.kind == "int" else self.kind


def _leaves(sig: Any, prefix: str) -> list[tuple[str, str]]:
    """Flattened (C name, scalar kind) of a value of signature ``sig`` named ``prefix``."""
    if isinstance(sig, tuple):
        out = []
        for i, s in enumerate(sig):
            out += _leaves(s, f"{prefix}_{i}")
        return out
    return [(prefix, sig)]


def _rebuild(sig: Any, names: list[str]) -> _Value:
    """A value of signature ``sig`` whose leaves are the C variables ``names`` (consumed)."""
    if isinstance(sig, tuple):
        return _Value("tuple", items=[_rebuild(s, names) for s in sig])
    return _Value(sig, names.pop(0))


def _flat(value: _Value) -> list[_Value]:
    if value.kind == "tuple":
        return [leaf for item in value.items for leaf in _flat(item)]
    return [value]


@dataclass
class _Function:
    c_name: str
    result: Any  # signature of the result
    text: str


def _source_tree(function: Callable) -> ast.FunctionDef:
    tree = ast.parse(textwrap.dedent(inspect.getsource(function)))
    node = tree.body[0]
    if not isinstance(node, ast.FunctionDef):
        raise TranslationError(f"{function.__name__}: not a plain function definition")
    return node


def _plain(obj: Any) -> Any:
    """A numba dispatcher's Python function, or ``obj`` itself."""
    return getattr(obj, "py_func", obj)


class Translator:
    """Translate kernel functions into C99 (one translator per generated file).

    Parameters
    ----------
    precision : Precision
        The C type of every real.
    prefix : str
        Prefix of the generated static functions' names.
    """

    def __init__(self, precision: Precision, prefix: str = "fl_") -> None:
        self.precision = precision
        self.prefix = prefix
        self._functions: dict[tuple[Any, ...], _Function] = {}
        self._order: list[_Function] = []
        self._c_names: set[str] = set()

    # ----------------------------------------------------------------- public entry
    def static_functions(self) -> str:
        """The C of every helper function translated so far, callees first."""
        return "\n".join(f.text for f in self._order)

    def top_level(
        self,
        function: Callable,
        bindings: Mapping[str, Input | Const | StateStruct],
        c_signature: str,
    ) -> str:
        """The C definition ``c_signature { body }`` of a kernel entry point.

        Every argument of ``function`` is bound: an :class:`Input` stays a C argument
        (named in ``c_signature``), a :class:`Const` is replaced by its macro(s), a
        :class:`StateStruct` by the struct's fields. The result must be one scalar.
        """
        py = _plain(function)
        node = _source_tree(py)
        names = [a.arg for a in node.args.args]
        if set(names) != set(bindings) or _has_extra_args(node):
            raise TranslationError(
                f"{py.__name__}: arguments {names} need a binding each (got {sorted(bindings)})"
            )
        body = _Body(self, py, node)
        for name in names:
            bound = bindings[name]
            if isinstance(bound, Input):
                body.env[name] = _Value(REAL, bound.c_name)
                body.params.add(bound.c_name)
            elif isinstance(bound, StateStruct):
                body.state = (name, bound)
            elif isinstance(bound.macros, str):
                body.env[name] = _Value(REAL, bound.macros)
            else:
                body.env[name] = _Value("tuple", items=[_Value(REAL, m) for m in bound.macros])
        text = body.translate()
        if body.result != REAL and body.result != FLAG:
            raise TranslationError(f"{py.__name__}: an entry point must return one scalar")
        return f"{c_signature}\n{text}"

    # ----------------------------------------------------------- called functions
    def call(self, function: Callable, args: Sequence[_Value]) -> _Function:
        """The C function for ``function`` over arguments of these kinds (translated once)."""
        py = _plain(function)
        sig = tuple(a.signature() for a in args)
        key = (py, sig)
        if key in self._functions:
            return self._functions[key]
        node = _source_tree(py)
        names = [a.arg for a in node.args.args]
        if len(names) != len(args) or _has_extra_args(node):
            raise TranslationError(
                f"{py.__name__}: called with {len(args)} positional arguments, it takes {names}"
            )
        c_name = self.prefix + py.__name__.lstrip("_")
        n = 2
        while c_name in self._c_names:
            c_name, n = f"{self.prefix}{py.__name__.lstrip('_')}_{n}", n + 1
        self._c_names.add(c_name)
        body = _Body(self, py, node)
        params = []
        real = self._real
        for name, s in zip(names, sig, strict=True):
            _check_name(name, py)
            leaves = _leaves(s, name)
            for leaf, kind in leaves:
                params.append(f"{real if kind == REAL else 'int'} {leaf}")
                body.params.add(leaf)
            body.env[name] = _rebuild(s, [leaf for leaf, _ in leaves])
        text = body.translate()
        result = body.result
        if isinstance(result, tuple):
            outs = _leaves(result, "out")
            params += [f"{real if k == REAL else 'int'} *{leaf}" for leaf, k in outs]
            ret = "void"
        else:
            ret = real if result == REAL else "int"
        head = f"/* {py.__module__}.{py.__name__} */\nstatic {ret} {c_name}({', '.join(params)})"
        fn = _Function(c_name, result, f"{head}\n{text}\n")
        self._functions[key] = fn
        self._order.append(fn)
        return fn

    @property
    def _real(self) -> str:
        return "frictionlab_real"


def _has_extra_args(node: ast.FunctionDef) -> bool:
    a = node.args
    return bool(a.vararg or a.kwarg or a.kwonlyargs or a.defaults or a.posonlyargs)


def _check_name(name: str, py: Callable) -> None:
    if name in C_RESERVED or name.startswith("tmp_"):
        raise TranslationError(f"{py.__name__}: the name {name!r} is reserved in the C")


class _Body:
    """The translation of one function body: declarations, statements, result kind."""

    def __init__(self, translator: Translator, py: Callable, node: ast.FunctionDef) -> None:
        self.tr = translator
        self.py = py
        self.node = node
        self.env: dict[str, _Value] = {}
        self.params: set[str] = set()
        self.locals: dict[str, Any] = {}  # Python name -> signature
        self.decls: dict[str, str] = {}  # C name -> C type
        self.result: Any = None
        self.state: tuple[str, StateStruct] | None = None
        self.used: set[str] = set()
        self._tmp = 0

    # ------------------------------------------------------------------ helpers
    def fail(self, node: ast.AST, what: str) -> TranslationError:
        line = self.node.lineno + getattr(node, "lineno", 1) - 1
        where = f"{self.py.__module__}.{self.py.__name__} (line {line} of its definition)"
        return TranslationError(f"{where}: {what} is outside the C translator's subset")

    def temp(self, kind: str) -> str:
        self._tmp += 1
        name = f"tmp_{self._tmp}"
        self.decls[name] = self.tr._real if kind == REAL else "int"
        return name

    def translate(self) -> str:
        lines = self.block(self.node.body, 1, top=True)
        decls = [f"    {t} {n};" for n, t in self.decls.items()]
        unused = [f"    (void){p};" for p in sorted(self.params - self.used)]
        return "{\n" + "\n".join(decls + unused + lines) + "\n}"

    # ---------------------------------------------------------------- statements
    def block(self, stmts: list[ast.stmt], depth: int, top: bool = False) -> list[str]:
        out: list[str] = []
        for i, stmt in enumerate(stmts):
            if (
                top
                and i == 0
                and isinstance(stmt, ast.Expr)
                and isinstance(stmt.value, ast.Constant)
                and isinstance(stmt.value.value, str)
            ):
                continue  # the docstring
            out += self.statement(stmt, depth)
        return out

    def statement(self, stmt: ast.stmt, depth: int) -> list[str]:
        pad = "    " * depth
        pre: list[str] = []
        if isinstance(stmt, ast.Assign):
            if len(stmt.targets) != 1:
                raise self.fail(stmt, "a chained assignment")
            value = self.expr(stmt.value, pre, pad)
            return pre + self.assign(stmt.targets[0], value, pad)
        if isinstance(stmt, ast.Return):
            if stmt.value is None:
                raise self.fail(stmt, "a bare return")
            value = self.expr(stmt.value, pre, pad)
            return pre + self.ret(stmt, value, pad)
        if isinstance(stmt, ast.If):
            test = self.condition(stmt.test, pre, pad)
            out = pre + [f"{pad}if ({test}) {{"] + self.block(stmt.body, depth + 1)
            if stmt.orelse:
                out += [f"{pad}}} else {{"] + self.block(stmt.orelse, depth + 1)
            return out + [f"{pad}}}"]
        if isinstance(stmt, ast.For):
            return self.loop(stmt, depth)
        raise self.fail(stmt, f"the statement {type(stmt).__name__}")

    def loop(self, stmt: ast.For, depth: int) -> list[str]:
        it = stmt.iter
        if (
            stmt.orelse
            or not isinstance(stmt.target, ast.Name)
            or not isinstance(it, ast.Call)
            or not isinstance(it.func, ast.Name)
            or it.func.id != "range"
            or len(it.args) != 1
        ):
            raise self.fail(stmt, "a loop other than `for i in range(N)`")
        n = self.int_constant(it.args[0])
        name = stmt.target.id
        out = []
        for i in range(n):
            self.env[name] = _Value("int", number=i)
            out += self.block(stmt.body, depth)
        self.env.pop(name)
        return out

    def assign(self, target: ast.expr, value: _Value, pad: str) -> list[str]:
        if isinstance(target, ast.Tuple):
            if value.kind != "tuple" or len(value.items) != len(target.elts):
                raise self.fail(target, "unpacking a value of another shape")
            # Python evaluates the whole right side first: hold it in temporaries.
            held, lines = [], []
            for t, item in zip(target.elts, value.items, strict=True):
                if isinstance(t, ast.Name) and t.id == "_":
                    held.append(item)  # discarded: nothing to hold
                    continue
                h, ls = self.hold(item, pad)
                held.append(h)
                lines += ls
            for t, item in zip(target.elts, held, strict=True):
                lines += self.assign(t, item, pad)
            return lines
        if isinstance(target, ast.Name):
            name = target.id
            if name == "_":
                return []
            _check_name(name, self.py)
            sig = value.signature()
            known = self.locals.get(name)
            if name in self.env and name not in self.locals:
                known = self.env[name].signature()  # an argument, rebound
                if self.env[name].kind == "int":
                    raise self.fail(target, "assigning to a loop variable")
            if known is not None and known != sig:
                raise self.fail(target, f"{name!r} holding values of two kinds")
            self.locals[name] = sig
            leaves = _leaves(sig, name)
            lines, values = [], _flat(value)
            for j, v in enumerate(values):
                # Python builds the whole tuple first: an element that reads a leaf
                # assigned before it (th = (th[1], th[0])) is held in a temporary.
                if any(re.search(rf"\b{leaf}\b", v.c) for leaf, _ in leaves[:j]):
                    values[j], held = self.hold(v, pad)
                    lines += held
            for (leaf, kind), v in zip(leaves, values, strict=True):
                if leaf not in self.params:
                    self.decls.setdefault(leaf, self.tr._real if kind == REAL else "int")
                lines.append(f"{pad}{leaf} = {v.c};")
            self.env[name] = _rebuild(sig, [leaf for leaf, _ in leaves])
            return lines
        if isinstance(target, ast.Subscript):
            field_ = self.state_field(target)
            if value.kind != REAL:
                raise self.fail(target, "storing a non-real into the state")
            return [f"{pad}{field_} = {value.c};"]
        raise self.fail(target, f"assigning to {type(target).__name__}")

    def hold(self, value: _Value, pad: str) -> tuple[_Value, list[str]]:
        if value.kind == "tuple":
            items, lines = [], []
            for item in value.items:
                h, ls = self.hold(item, pad)
                items.append(h)
                lines += ls
            return _Value("tuple", items=items), lines
        if value.kind == "int":
            value = _Value(REAL, self.tr.precision.literal(value.number))
        if _FIXED.fullmatch(value.c):
            return value, []  # a call's result, a literal, a macro: no target changes it
        name = self.temp(value.kind)
        return _Value(value.kind, name), [f"{pad}{name} = {value.c};"]

    def ret(self, stmt: ast.Return, value: _Value, pad: str) -> list[str]:
        if value.kind == "int":
            value = _Value(REAL, self.tr.precision.literal(value.number))
        sig = value.signature()
        if self.result is not None and self.result != sig:
            raise self.fail(stmt, "returns of two kinds")
        self.result = sig
        if value.kind != "tuple":
            return [f"{pad}return {value.c};"]
        outs = [leaf for leaf, _ in _leaves(sig, "out")]
        lines = [f"{pad}*{o} = {v.c};" for o, v in zip(outs, _flat(value), strict=True)]
        return lines + [f"{pad}return;"]

    # --------------------------------------------------------------- expressions
    def state_field(self, node: ast.Subscript) -> str:
        if (
            self.state is None
            or not isinstance(node.value, ast.Name)
            or node.value.id != self.state[0]
        ):
            raise self.fail(node, "a subscript of something other than the state")
        index = self.int_constant(node.slice)
        struct = self.state[1]
        if not 0 <= index < len(struct.fields):
            raise self.fail(node, f"state index {index}")
        return f"{struct.pointer}->{struct.fields[index]}"

    def int_constant(self, node: ast.expr) -> int:
        pre: list[str] = []
        v = self.expr(node, pre, "")
        if v.kind != "int" or pre:
            raise self.fail(node, "a subscript or range that is not an integer constant")
        return v.number

    def condition(self, node: ast.expr, pre: list[str], pad: str) -> str:
        v = self.expr(node, pre, pad)
        if v.kind not in (FLAG, REAL):
            raise self.fail(node, "a condition that is not a scalar")
        return v.c

    def real(self, node: ast.expr, pre: list[str], pad: str) -> _Value:
        v = self.expr(node, pre, pad)
        if v.kind == "int":
            return _Value(REAL, self.tr.precision.literal(v.number))
        if v.kind != REAL:
            raise self.fail(node, "arithmetic on a flag or a tuple")
        return v

    def expr(self, node: ast.expr, pre: list[str], pad: str) -> _Value:
        p = self.tr.precision
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool):
                return _Value(FLAG, "1" if node.value else "0")
            if isinstance(node.value, int):
                return _Value("int", number=node.value)
            if isinstance(node.value, float):
                return _Value(REAL, p.literal(node.value))
            raise self.fail(node, f"the constant {node.value!r}")
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.Attribute):
            if isinstance(node.value, ast.Name) and self.py.__globals__.get(node.value.id) is np:
                if node.attr == "inf":
                    return _Value(REAL, p.literal(math.inf))
            raise self.fail(node, "an attribute other than np.inf")
        if isinstance(node, ast.Tuple):
            return _Value("tuple", items=[self.expr(e, pre, pad) for e in node.elts])
        if isinstance(node, ast.Subscript):
            base = node.value
            if isinstance(base, ast.Name) and self.state and base.id == self.state[0]:
                self.used.add(base.id)
                return _Value(REAL, self.state_field(node))
            v = self.expr(base, pre, pad)
            if v.kind != "tuple":
                raise self.fail(node, "a subscript of a scalar")
            index = self.int_constant(node.slice)
            if not -len(v.items) <= index < len(v.items):
                raise self.fail(node, f"index {index} of a tuple of {len(v.items)}")
            return v.items[index]
        if isinstance(node, ast.BinOp):
            return self.binop(node, pre, pad)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                v = self.expr(node.operand, pre, pad)
                if v.kind == "int":
                    return _Value("int", number=-v.number)
                return _Value(REAL, f"(-{self.real(node.operand, pre, pad).c})")
            if isinstance(node.op, ast.Not):
                return _Value(FLAG, f"(!{self.condition(node.operand, pre, pad)})")
            raise self.fail(node, f"the operator {type(node.op).__name__}")
        if isinstance(node, ast.Compare):
            if len(node.ops) != 1:
                raise self.fail(node, "a chained comparison")
            ops = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==",
                   ast.NotEq: "!="}  # fmt: skip
            op = ops.get(type(node.ops[0]))
            if op is None:
                raise self.fail(node, f"the comparison {type(node.ops[0]).__name__}")
            a = self.real(node.left, pre, pad)
            b = self.real(node.comparators[0], pre, pad)
            return _Value(FLAG, f"({a.c} {op} {b.c})")
        if isinstance(node, ast.BoolOp):
            op = " && " if isinstance(node.op, ast.And) else " || "
            parts = []
            for value in node.values:
                v = self.expr(value, pre, pad)
                if v.kind != FLAG:
                    raise self.fail(value, "and/or over something other than comparisons")
                parts.append(v.c)
            return _Value(FLAG, "(" + op.join(parts) + ")")
        if isinstance(node, ast.IfExp):
            test = self.condition(node.test, pre, pad)
            a, b = self.real(node.body, pre, pad), self.real(node.orelse, pre, pad)
            return _Value(REAL, f"({test} ? {a.c} : {b.c})")
        if isinstance(node, ast.Call):
            return self.callexpr(node, pre, pad)
        raise self.fail(node, f"the expression {type(node).__name__}")

    def name(self, node: ast.Name) -> _Value:
        if node.id in self.env:
            v = self.env[node.id]
            for leaf in _flat(v):
                self.used.add(leaf.c)
            if self.state and node.id == self.state[0]:
                raise self.fail(node, "the state used other than by a constant subscript")
            return v
        if self.state and node.id == self.state[0]:
            raise self.fail(node, "the state used other than by a constant subscript")
        g = self.py.__globals__.get(node.id)
        if isinstance(g, bool) or node.id not in self.py.__globals__:
            raise self.fail(node, f"the name {node.id!r}")
        if isinstance(g, int):
            return _Value("int", number=g)
        if isinstance(g, float):
            return _Value(REAL, self.tr.precision.literal(g))
        raise self.fail(node, f"the global {node.id!r} used as a value")

    def binop(self, node: ast.BinOp, pre: list[str], pad: str) -> _Value:
        ops = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}
        a0, b0 = self.expr(node.left, pre, pad), self.expr(node.right, pre, pad)
        if a0.kind == "int" and b0.kind == "int" and type(node.op) in (ast.Add, ast.Sub):
            n = a0.number + b0.number if isinstance(node.op, ast.Add) else a0.number - b0.number
            return _Value("int", number=n)  # index arithmetic, S_THETA + i
        if isinstance(node.op, ast.Pow):
            if b0.kind == "int":
                # numba may expand an integer power into products; refuse rather than differ.
                raise self.fail(node, "a power with an integer exponent")
            a, b = self.real(node.left, pre, pad), self.real(node.right, pre, pad)
            return _Value(REAL, f"{self.tr.precision.function('pow')}({a.c}, {b.c})")
        op = ops.get(type(node.op))
        if op is None:
            raise self.fail(node, f"the operator {type(node.op).__name__}")
        a, b = self.real(node.left, pre, pad), self.real(node.right, pre, pad)
        return _Value(REAL, f"({a.c} {op} {b.c})")

    def callexpr(self, node: ast.Call, pre: list[str], pad: str) -> _Value:
        if node.keywords or not isinstance(node.func, ast.Name):
            raise self.fail(node, "a call with keywords or of an attribute")
        fname = node.func.id
        if fname == "abs" and fname not in self.py.__globals__:
            if len(node.args) != 1:
                raise self.fail(node, "abs() of several arguments")
            a = self.real(node.args[0], pre, pad)
            return _Value(REAL, f"{self.tr.precision.function('fabs')}({a.c})")
        target = _plain(self.py.__globals__.get(fname))
        if not inspect.isfunction(target):
            raise self.fail(node, f"a call of {fname!r}")
        args = []
        for a in node.args:
            v = self.expr(a, pre, pad)
            args.append(_Value(REAL, self.tr.precision.literal(v.number)) if v.kind == "int" else v)
        fn = self.tr.call(target, args)
        c_args = [leaf.c for a in args for leaf in _flat(a)]
        if not isinstance(fn.result, tuple):
            return _Value(fn.result, f"{fn.c_name}({', '.join(c_args)})")
        outs = [self.temp(kind) for _, kind in _leaves(fn.result, "out")]
        pre.append(f"{pad}{fn.c_name}({', '.join(c_args + ['&' + o for o in outs])});")
        self.used.update(outs)
        return _rebuild(fn.result, list(outs))
