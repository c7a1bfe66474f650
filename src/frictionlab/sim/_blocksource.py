"""Copy a block function's source into a generated loop module, scope-aware.

:class:`Bundle` is the part of :mod:`frictionlab.sim._codegen` that reads a
``@block_function``'s source and rewrites it for the generated module:

* **names by scope** — a name bound in the function (an argument, an assignment, a loop
  or ``with`` target, a walrus) or in a comprehension (its targets) is local there and
  is never touched, whatever the block's module holds under that name; every other name
  is resolved in the function's module globals, and only there: ``math``, ``np`` (the
  modules themselves), a numeric constant (copied by value, renamed per module), a
  marked block function (copied, renamed ``_b_<module>__<name>``), or one of the
  builtins of :data:`BUILTINS`. Anything else is refused;
* **refusals** — closures, nested functions, lambdas, classes, default arguments,
  ``*args``/``**kwargs``, ``global``/``nonlocal``, imports, ``raise``/``try``/``with``,
  generators: each a :class:`~frictionlab.errors.BlockCompositionError` naming the
  block, the function and the name;
* **named parameters** — in a role function, ``p.Fc`` (``p`` the parameter argument)
  becomes ``p[i]`` from the block's declared :class:`typing.NamedTuple` fields, so the
  compiled code reads a plain tuple (one numba type per layout, cached on disk) and the
  plain-Python twin reads the named tuple itself;
* **named states** — ``w_hat, a_c_hat = s`` must name the block's declared states in
  order;
* **unrolling** — ``tuple(E for i in range(N))`` and ``sum(E for i in range(N))``,
  ``N`` an integer, ``len(s)`` (the instance's state count, known per layout) or
  ``len(s) // n`` (a block with ``n`` states per element), become
  ``(E_0, E_1, ...)`` and ``0.0 + E_0 + E_1 + ...``: numba cannot build a tuple whose
  length comes from an argument's type once inlined, so a block whose state count
  depends on the instance (the GMS model's ``N`` elements) is one function.
"""

from __future__ import annotations

import ast
import builtins
import copy
import inspect
import math
import textwrap
import types
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from frictionlab._block import batch_form
from frictionlab.errors import BlockCompositionError

__all__ = ["BUILTINS", "Bundle", "RoleSpec"]

ALLOWED_MODULES = {"math": math, "np": np}
BUILTINS = frozenset(
    {"abs", "min", "max", "int", "float", "bool", "len", "range", "round", "tuple", "sum"}
)
"""The builtins a block function may call (numba compiles them; ``tuple`` and ``sum`` only
in the unrolled form)."""
_UNROLLED = ("tuple", "sum")
_RESERVED = ("_b_", "_c_")


@dataclass(frozen=True)
class RoleSpec:
    """What the generator knows of a role function's block: parameter and state names.

    Parameters
    ----------
    params : tuple of str or None
        The fields of the block's parameter tuple (``None``: a plain tuple, read by
        position only).
    states : tuple of str
        The block's state names (their number is ``len(s)``).
    """

    params: tuple | None
    states: tuple


def _qualname(function: Callable) -> str:
    return f"{function.__module__}.{getattr(function, '__qualname__', function.__name__)}"


def _module_alias(module: str) -> str:
    return module.removeprefix("frictionlab.").replace(".", "_")


def _targets(node: ast.AST) -> set[str]:
    """Names a target expression binds (``a``, ``(a, b)``, ``[a, *b]``)."""
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}


_COMPREHENSIONS = (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)


class _Function:
    """One function's rewrite (:meth:`Bundle.add` makes one per copy)."""

    def __init__(self, bundle: Bundle, function: Callable, owner: str, spec: RoleSpec | None):
        self.bundle, self.function, self.owner, self.spec = bundle, function, owner, spec
        self.where = f"{owner}: {_qualname(function)}"

    def refuse(self, what: str) -> BlockCompositionError:
        return BlockCompositionError(f"{self.where}: {what}")

    # ------------------------------------------------------------------ the whole def
    def tree(self) -> ast.FunctionDef:
        function = self.function
        code = getattr(function, "__code__", None)
        if code is None:
            raise self.refuse("is not a plain Python function")
        if code.co_freevars:
            raise self.refuse(
                f"is a closure over {', '.join(map(repr, code.co_freevars))}; a block "
                "function may read only its arguments, math, np, numeric module constants "
                "and other @block_function functions"
            )
        if function.__defaults__ or function.__kwdefaults__:
            raise self.refuse(
                "has a default argument; the generated call passes every argument, so declare none"
            )
        try:
            source = textwrap.dedent(inspect.getsource(function))
        except (OSError, TypeError) as exc:
            raise self.refuse(f"its source cannot be read ({exc})") from None
        tree = ast.parse(source)
        node = tree.body[0] if tree.body else None
        if not isinstance(node, ast.FunctionDef):
            raise self.refuse("is not a plain def (a lambda is refused)")
        args = node.args
        if args.vararg or args.kwarg or args.kwonlyargs or args.posonlyargs:
            raise self.refuse("has *args, **kwargs or keyword-only arguments")
        if args.defaults or args.kw_defaults:
            raise self.refuse("has a default argument")
        for decorator in node.decorator_list:
            # @block_function or @block_function(batch=...) (its batch form, _block.py)
            named = decorator.func if isinstance(decorator, ast.Call) else decorator
            if not (isinstance(named, ast.Name | ast.Attribute)
                    and ast.unparse(named).endswith("block_function")):  # fmt: skip
                raise self.refuse(f"has the decorator {ast.unparse(decorator)!r}")
        node.decorator_list = []
        node.returns = None
        for arg in args.args:
            arg.annotation = None
        return node

    # ------------------------------------------------------------------ scopes
    def local_names(self, node: ast.FunctionDef) -> set[str]:
        """The names bound in the function's own scope (not in its comprehensions)."""
        bound = {a.arg for a in node.args.args}

        def visit(sub: ast.AST) -> None:
            if isinstance(sub, ast.Lambda):
                raise self.refuse("holds a lambda")
            if isinstance(sub, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                raise self.refuse(f"holds the nested definition {sub.name!r}")
            if isinstance(sub, ast.Global | ast.Nonlocal):
                raise self.refuse(f"declares {', '.join(sub.names)} global or nonlocal")
            if isinstance(sub, ast.Import | ast.ImportFrom):
                raise self.refuse("imports inside the function")
            if isinstance(sub, ast.Raise | ast.Try | ast.With | ast.Yield | ast.YieldFrom
                          | ast.Await | ast.Delete):  # fmt: skip
                raise self.refuse(
                    f"uses {type(sub).__name__.lower()} (a block function "
                    "must not raise, allocate or call Python)"
                )
            if isinstance(sub, ast.NamedExpr):
                bound.update(_targets(sub.target))
            if isinstance(sub, _COMPREHENSIONS):
                for gen in sub.generators:  # targets are the comprehension's own
                    for part in (gen.iter, *gen.ifs):
                        visit(part)
                for part in (sub.key, sub.value) if isinstance(sub, ast.DictComp) else (sub.elt,):
                    visit(part)
                return
            if isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Store):
                bound.add(sub.id)
            for child in ast.iter_child_nodes(sub):
                visit(child)

        for statement in node.body:
            visit(statement)
        reserved = sorted(n for n in bound if n.startswith(_RESERVED))
        if reserved:
            raise self.refuse(
                f"binds the name {reserved[0]!r}; names beginning _b_ or _c_ "
                "are the generated module's"
            )
        return bound

    def resolve(self, node: ast.FunctionDef, local: set[str]) -> None:
        """Rename every name that is not local, by scope (comprehension targets shadow)."""

        def visit(sub: ast.AST, bound: frozenset) -> None:
            if isinstance(sub, _COMPREHENSIONS):
                inner = set(bound)
                for gen in sub.generators:
                    inner |= _targets(gen.target)
                for k, gen in enumerate(sub.generators):
                    visit(gen.iter, bound if k == 0 else frozenset(inner))
                    for cond in gen.ifs:
                        visit(cond, frozenset(inner))
                parts = (sub.key, sub.value) if isinstance(sub, ast.DictComp) else (sub.elt,)
                for part in parts:
                    visit(part, frozenset(inner))
                return
            if isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Load):
                if sub.id not in bound:
                    sub.id = self.global_name(sub.id)
                return
            for child in ast.iter_child_nodes(sub):
                visit(child, bound)

        for statement in node.body:
            visit(statement, frozenset(local))

    def global_name(self, name: str) -> str:
        """The generated module's name for the global ``name`` the function reads."""
        globals_ = self.function.__globals__
        if name not in globals_:
            if name in BUILTINS:
                return name
            if hasattr(builtins, name):
                raise self.refuse(
                    f"calls the builtin {name!r}; a block function may use only "
                    + ", ".join(sorted(BUILTINS))
                )
            raise self.refuse(f"reads the name {name!r}, which its module does not define")
        value = globals_[name]
        if isinstance(value, types.ModuleType):
            if ALLOWED_MODULES.get(name) is not value:
                raise self.refuse(
                    f"uses the module {name!r}; a block function may use only "
                    "math and numpy (as np)"
                )
            return name
        if callable(value) and getattr(value, "__block_function__", False):
            return self.bundle.add(value, self.owner)
        if isinstance(value, bool | int | float) and not isinstance(value, np.ndarray):
            constant = f"_c_{_module_alias(self.function.__module__)}__{name}"
            if isinstance(value, bool | int):
                text = repr(value if isinstance(value, bool) else int(value))
            else:
                text = repr(float(value)) if math.isfinite(value) else f"float({str(value)!r})"
            self.bundle.constants[constant] = text
            return constant
        raise self.refuse(
            f"reads the global {name!r} ({type(value).__name__}); a block function may read "
            "only math, np, numeric constants and other @block_function functions"
        )

    # ------------------------------------------------------------------ names by declaration
    def named(self, node: ast.FunctionDef, local: set[str]) -> None:
        """``p.Fc`` -> ``p[i]``; ``a, b = s`` checked against the declared states."""
        spec = self.spec
        argnames = [a.arg for a in node.args.args]
        p_name = "p" if "p" in argnames else None
        s_name = "s" if "s" in argnames else None
        stored = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)
                  and isinstance(n.ctx, ast.Store)}  # fmt: skip
        for name in (p_name, s_name):
            if name is not None and name in stored:
                raise self.refuse(f"assigns to its argument {name!r}")
        function = self

        class Rewrite(ast.NodeTransformer):
            def visit_Attribute(self, sub: ast.Attribute) -> ast.AST:
                self.generic_visit(sub)
                if not isinstance(sub.value, ast.Name) or sub.value.id not in local:
                    return sub  # a module's attribute (math.exp): resolved by its module
                base = sub.value.id
                if base != p_name:
                    return sub  # an array's attribute (ts.shape) is numba's to read
                if spec is None:
                    raise function.refuse(
                        f"reads p.{sub.attr} in a helper; only a role function reads its "
                        "block's parameters by name: pass the helper the numbers"
                    )
                if spec.params is None:
                    raise function.refuse(
                        f"reads p.{sub.attr}, but the block's block_params returns a plain "
                        "tuple; return a typing.NamedTuple declaring the names"
                    )
                if sub.attr not in spec.params:
                    raise function.refuse(
                        f"reads p.{sub.attr}, which the block's parameters do not declare "
                        f"(they are {', '.join(spec.params)})"
                    )
                index = ast.Constant(spec.params.index(sub.attr))
                return ast.copy_location(ast.Subscript(sub.value, index, ast.Load()), sub)

            def visit_Assign(self, sub: ast.Assign) -> ast.AST:
                self.generic_visit(sub)
                value = sub.value
                if (spec is not None and s_name is not None and isinstance(value, ast.Name)
                        and value.id == s_name and len(sub.targets) == 1
                        and isinstance(sub.targets[0], ast.Tuple | ast.List)):  # fmt: skip
                    names = tuple(ast.unparse(t) for t in sub.targets[0].elts)
                    if names != tuple(spec.states):
                        raise function.refuse(
                            f"unpacks its states as ({', '.join(names)}), but the block "
                            f"declares ({', '.join(spec.states)})"
                        )
                return sub

        Rewrite().visit(node)

    # ------------------------------------------------------------------ unrolling
    def unroll(self, node: ast.FunctionDef) -> None:
        """``tuple(E for i in range(N))`` -> ``(E_0, ...)``; ``sum(...)`` -> ``0.0 + E_0 + ...``."""
        n_states = None if self.spec is None else len(self.spec.states)
        function = self

        def count(expr: ast.AST) -> int:
            if isinstance(expr, ast.Constant) and type(expr.value) is int:
                return expr.value
            if (isinstance(expr, ast.Call) and isinstance(expr.func, ast.Name)
                    and expr.func.id == "len" and len(expr.args) == 1
                    and isinstance(expr.args[0], ast.Name) and expr.args[0].id == "s"
                    and n_states is not None):  # fmt: skip
                return n_states
            if (isinstance(expr, ast.BinOp) and isinstance(expr.op, ast.FloorDiv)
                    and isinstance(expr.right, ast.Constant) and type(expr.right.value) is int
                    and expr.right.value > 0):  # fmt: skip
                return count(expr.left) // expr.right.value  # len(s) // 2: GMS's elements
            raise function.refuse(
                f"unrolls over range({ast.unparse(expr)}); the count must be an integer, "
                "len(s) of a role function or len(s) // an integer"
            )

        class Unroll(ast.NodeTransformer):
            def visit_Call(self, sub: ast.Call) -> ast.AST:
                if not (isinstance(sub.func, ast.Name) and sub.func.id in _UNROLLED):
                    self.generic_visit(sub)
                    return sub
                gen = sub.args[0] if len(sub.args) == 1 and not sub.keywords else None
                loop = None
                if isinstance(gen, ast.GeneratorExp) and len(gen.generators) == 1:
                    loop = gen.generators[0]
                ok = (loop is not None and not loop.ifs and isinstance(loop.target, ast.Name)
                      and isinstance(loop.iter, ast.Call) and isinstance(loop.iter.func, ast.Name)
                      and loop.iter.func.id == "range" and len(loop.iter.args) == 1)  # fmt: skip
                if not ok:
                    raise function.refuse(
                        f"holds {ast.unparse(sub)!r}; {sub.func.id}() is allowed only as "
                        f"{sub.func.id}(E for i in range(N)), which is unrolled"
                    )
                n = count(loop.iter.args[0])
                elt = self.visit(gen.elt)
                terms = [_substitute(elt, loop.target.id, k) for k in range(n)]
                if sub.func.id == "tuple":
                    return ast.copy_location(ast.Tuple(terms, ast.Load()), sub)
                total: ast.AST = ast.Constant(0.0)
                for term in terms:
                    total = ast.BinOp(total, ast.Add(), term)
                return ast.copy_location(total, sub)

            def generic_comprehension(self, sub: ast.AST) -> ast.AST:
                raise function.refuse(
                    f"holds the comprehension {ast.unparse(sub)!r}; only tuple(E for i in "
                    "range(N)) and sum(E for i in range(N)) are unrolled (numba builds no "
                    "list or generator in the loop)"
                )

            visit_ListComp = visit_SetComp = visit_DictComp = generic_comprehension
            visit_GeneratorExp = generic_comprehension

        Unroll().visit(node)
        ast.fix_missing_locations(node)


def _substitute(expr: ast.AST, name: str, value: int) -> ast.AST:
    """A copy of ``expr`` with every load of ``name`` replaced by the integer ``value``."""
    out = copy.deepcopy(expr)
    for sub in ast.walk(out):
        for field, child in ast.iter_fields(sub):
            if isinstance(child, ast.Name) and child.id == name:
                setattr(sub, field, ast.Constant(value))
            elif isinstance(child, list):
                child[:] = [ast.Constant(value) if isinstance(c, ast.Name) and c.id == name
                            else c for c in child]  # fmt: skip
    if isinstance(out, ast.Name) and out.id == name:
        return ast.Constant(value)
    return out


class Bundle:
    """Collects block functions and their dependencies as renamed source.

    One copy per function and declaration (a function that serves two blocks with
    different parameter names or state counts is copied twice, the second named with a
    suffix); a helper (a marked function a role function calls) is copied once.
    """

    def __init__(self, *, batch: bool = False) -> None:
        # batch: every function, role or helper, is copied as its declared batch form
        # (frictionlab._block.batch_form), what the batch kernel compiles.
        self.batch = batch
        self.names: dict[tuple, str] = {}
        self.taken: set[str] = set()
        self.functions: list[str] = []
        self.constants: dict[str, str] = {}

    def add(self, function: Callable, owner: str, spec: RoleSpec | None = None) -> str:
        """Copy ``function`` (and what it calls) in; return its name in the module.

        ``spec`` is given for a role function (its block's parameter and state names);
        a helper gets ``None`` and reads no parameter by name.
        """
        if self.batch:
            function = batch_form(function)
        key = (id(function), spec)
        if key in self.names:
            return self.names[key]
        if not getattr(function, "__block_function__", False):
            raise BlockCompositionError(
                f"{owner}: {getattr(function, '__qualname__', function)!r} is not marked "
                "@frictionlab._block.block_function"
            )
        base = f"_b_{_module_alias(function.__module__)}__{function.__name__}"
        name, k = base, 1
        while name in self.taken:
            k += 1
            name = f"{base}_{k}"
        self.taken.add(name)
        self.names[key] = name
        rewrite = _Function(self, function, owner, spec)
        node = rewrite.tree()
        local = rewrite.local_names(node)
        rewrite.named(node, local)
        rewrite.resolve(node, local)
        rewrite.unroll(node)
        node.name = name
        self.functions.append(ast.unparse(node))
        return name
