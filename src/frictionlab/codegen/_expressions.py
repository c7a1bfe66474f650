"""Expressions of the C translator (a mixin of its function body, ``_translate._Body``).

Private: :mod:`frictionlab.codegen._translate` documents the subset. Each method turns
one Python expression node into a :class:`Value`; a call whose result is a tuple emits
its C statement into ``pre`` (the statements before the one being translated).
"""

from __future__ import annotations

import ast
import inspect
import math
from typing import Any

import numpy as np

from frictionlab.codegen._cvalues import FLAG, REAL, Value, flat, leaves, rebuild, wrapped_call

__all__ = ["Expressions"]


def plain(obj: Any) -> Any:
    """A numba dispatcher's Python function, or ``obj`` itself."""
    return getattr(obj, "py_func", obj)


class Expressions:
    """Expression translation; the host class gives ``tr``, ``py``, ``env``, ``state``,
    ``used``, ``fail`` and ``temp``."""

    tr: Any
    py: Any
    env: dict[str, Value]
    state: Any
    used: set[str]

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

    def real(self, node: ast.expr, pre: list[str], pad: str) -> Value:
        v = self.expr(node, pre, pad)
        if v.kind == "int":
            return Value(REAL, self.tr.precision.literal(v.number))
        if v.kind != REAL:
            raise self.fail(node, "arithmetic on a flag or a tuple")
        return v

    def expr(self, node: ast.expr, pre: list[str], pad: str) -> Value:
        p = self.tr.precision
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool):
                return Value(FLAG, "1" if node.value else "0")
            if isinstance(node.value, int):
                return Value("int", number=node.value)
            if isinstance(node.value, float):
                return Value(REAL, p.literal(node.value))
            raise self.fail(node, f"the constant {node.value!r}")
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.Attribute):
            if isinstance(node.value, ast.Name) and self.py.__globals__.get(node.value.id) is np:
                if node.attr == "inf":
                    return Value(REAL, p.literal(math.inf))
            raise self.fail(node, "an attribute other than np.inf")
        if isinstance(node, ast.Tuple):
            return Value("tuple", items=[self.expr(e, pre, pad) for e in node.elts])
        if isinstance(node, ast.Subscript):
            base = node.value
            if isinstance(base, ast.Name) and self.state and base.id == self.state[0]:
                self.used.add(base.id)
                return Value(REAL, self.state_field(node))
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
                    return Value("int", number=-v.number)
                return Value(REAL, f"(-{self.real(node.operand, pre, pad).c})")
            if isinstance(node.op, ast.Not):
                return Value(FLAG, f"(!{self.condition(node.operand, pre, pad)})")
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
            return Value(FLAG, f"({a.c} {op} {b.c})")
        if isinstance(node, ast.BoolOp):
            op = " && " if isinstance(node.op, ast.And) else " || "
            parts = []
            for value in node.values:
                v = self.expr(value, pre, pad)
                if v.kind != FLAG:
                    raise self.fail(value, "and/or over something other than comparisons")
                parts.append(v.c)
            return Value(FLAG, "(" + op.join(parts) + ")")
        if isinstance(node, ast.IfExp):
            test = self.condition(node.test, pre, pad)
            a, b = self.real(node.body, pre, pad), self.real(node.orelse, pre, pad)
            return Value(REAL, f"({test} ? {a.c} : {b.c})")
        if isinstance(node, ast.Call):
            return self.callexpr(node, pre, pad)
        raise self.fail(node, f"the expression {type(node).__name__}")

    def name(self, node: ast.Name) -> Value:
        if node.id in self.env:
            v = self.env[node.id]
            for leaf in flat(v):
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
            return Value("int", number=g)
        if isinstance(g, float):
            return Value(REAL, self.tr.precision.literal(g))
        raise self.fail(node, f"the global {node.id!r} used as a value")

    def binop(self, node: ast.BinOp, pre: list[str], pad: str) -> Value:
        ops = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}
        a0, b0 = self.expr(node.left, pre, pad), self.expr(node.right, pre, pad)
        if a0.kind == "int" and b0.kind == "int" and type(node.op) in (ast.Add, ast.Sub):
            n = a0.number + b0.number if isinstance(node.op, ast.Add) else a0.number - b0.number
            return Value("int", number=n)  # index arithmetic, S_THETA + i
        if isinstance(node.op, ast.Pow):
            if b0.kind == "int":
                # numba may expand an integer power into products; refuse rather than differ.
                raise self.fail(node, "a power with an integer exponent")
            a, b = self.real(node.left, pre, pad), self.real(node.right, pre, pad)
            return Value(REAL, f"{self.tr.precision.function('pow')}({a.c}, {b.c})")
        op = ops.get(type(node.op))
        if op is None:
            raise self.fail(node, f"the operator {type(node.op).__name__}")
        a, b = self.real(node.left, pre, pad), self.real(node.right, pre, pad)
        return Value(REAL, f"({a.c} {op} {b.c})")

    def callexpr(self, node: ast.Call, pre: list[str], pad: str) -> Value:
        if node.keywords or not isinstance(node.func, ast.Name):
            raise self.fail(node, "a call with keywords or of an attribute")
        fname = node.func.id
        if fname == "abs" and fname not in self.py.__globals__:
            if len(node.args) != 1:
                raise self.fail(node, "abs() of several arguments")
            a = self.real(node.args[0], pre, pad)
            return Value(REAL, f"{self.tr.precision.function('fabs')}({a.c})")
        target = plain(self.py.__globals__.get(fname))
        if not inspect.isfunction(target):
            raise self.fail(node, f"a call of {fname!r}")
        args = []
        for a in node.args:
            v = self.expr(a, pre, pad)
            args.append(Value(REAL, self.tr.precision.literal(v.number)) if v.kind == "int" else v)
        fn = self.tr.call(target, args)
        c_args = [leaf.c for a in args for leaf in flat(a)]
        if not isinstance(fn.result, tuple):
            return Value(fn.result, f"{fn.c_name}({', '.join(c_args)})")
        outs = [self.temp(kind) for _, kind in leaves(fn.result, "out")]
        pre.append(wrapped_call(fn.c_name, c_args + ["&" + o for o in outs], ";", pad))
        self.used.update(outs)
        return rebuild(fn.result, list(outs))
