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
import re
import textwrap
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from frictionlab.codegen._cvalues import (
    C_RESERVED,
    FIXED,
    FLAG,
    REAL,
    Const,
    Input,
    Precision,
    StateStruct,
    TranslationError,
    Value,
    flat,
    leaves,
    rebuild,
    wrapped_call,
)
from frictionlab.codegen._expressions import Expressions, plain

__all__ = ["Const", "Input", "Precision", "StateStruct", "TranslationError", "Translator"]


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
        py = plain(function)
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
                body.env[name] = Value(REAL, bound.c_name)
                body.params.add(bound.c_name)
            elif isinstance(bound, StateStruct):
                body.state = (name, bound)
            elif isinstance(bound.macros, str):
                body.env[name] = Value(REAL, bound.macros)
            else:
                body.env[name] = Value("tuple", items=[Value(REAL, m) for m in bound.macros])
        text = body.translate()
        if body.result != REAL and body.result != FLAG:
            raise TranslationError(f"{py.__name__}: an entry point must return one scalar")
        return f"{c_signature}\n{text}"

    # ----------------------------------------------------------- called functions
    def call(self, function: Callable, args: Sequence[Value]) -> _Function:
        """The C function for ``function`` over arguments of these kinds (translated once)."""
        py = plain(function)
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
            named = leaves(s, name)
            for leaf, kind in named:
                params.append(f"{real if kind == REAL else 'int'} {leaf}")
                body.params.add(leaf)
            body.env[name] = rebuild(s, [leaf for leaf, _ in named])
        text = body.translate()
        result = body.result
        if isinstance(result, tuple):
            outs = leaves(result, "out")
            params += [f"{real if k == REAL else 'int'} *{leaf}" for leaf, k in outs]
            ret = "void"
        else:
            ret = real if result == REAL else "int"
        signature = wrapped_call(f"static {ret} {c_name}", params, "", "")
        head = f"/* {py.__module__}.{py.__name__} */\n{signature}"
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


class _Body(Expressions):
    """The translation of one function body: declarations, statements, result kind."""

    def __init__(self, translator: Translator, py: Callable, node: ast.FunctionDef) -> None:
        self.tr = translator
        self.py = py
        self.node = node
        self.env: dict[str, Value] = {}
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
            self.env[name] = Value("int", number=i)
            out += self.block(stmt.body, depth)
        self.env.pop(name)
        return out

    def assign(self, target: ast.expr, value: Value, pad: str) -> list[str]:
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
            named = leaves(sig, name)
            lines, values = [], flat(value)
            for j, v in enumerate(values):
                # Python builds the whole tuple first: an element that reads a leaf
                # assigned before it (th = (th[1], th[0])) is held in a temporary.
                if any(re.search(rf"\b{leaf}\b", v.c) for leaf, _ in named[:j]):
                    values[j], held = self.hold(v, pad)
                    lines += held
            for (leaf, kind), v in zip(named, values, strict=True):
                if leaf not in self.params:
                    self.decls.setdefault(leaf, self.tr._real if kind == REAL else "int")
                lines.append(f"{pad}{leaf} = {v.c};")
            self.env[name] = rebuild(sig, [leaf for leaf, _ in named])
            return lines
        if isinstance(target, ast.Subscript):
            field_ = self.state_field(target)
            if value.kind != REAL:
                raise self.fail(target, "storing a non-real into the state")
            return [f"{pad}{field_} = {value.c};"]
        raise self.fail(target, f"assigning to {type(target).__name__}")

    def hold(self, value: Value, pad: str) -> tuple[Value, list[str]]:
        if value.kind == "tuple":
            items, lines = [], []
            for item in value.items:
                h, ls = self.hold(item, pad)
                items.append(h)
                lines += ls
            return Value("tuple", items=items), lines
        if value.kind == "int":
            value = Value(REAL, self.tr.precision.literal(value.number))
        if FIXED.fullmatch(value.c):
            return value, []  # a call's result, a literal, a macro: no target changes it
        name = self.temp(value.kind)
        return Value(value.kind, name), [f"{pad}{name} = {value.c};"]

    def ret(self, stmt: ast.Return, value: Value, pad: str) -> list[str]:
        if value.kind == "int":
            value = Value(REAL, self.tr.precision.literal(value.number))
        sig = value.signature()
        if self.result is not None and self.result != sig:
            raise self.fail(stmt, "returns of two kinds")
        self.result = sig
        if value.kind != "tuple":
            return [f"{pad}return {value.c};"]
        outs = [leaf for leaf, _ in leaves(sig, "out")]
        lines = [f"{pad}*{o} = {v.c};" for o, v in zip(outs, flat(value), strict=True)]
        return lines + [f"{pad}return;"]
