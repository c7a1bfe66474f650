"""Compose the blocks of a scenario into one generated, numba-compiled loop module.

Why generated source (and not closures or first-class functions): numba inlines and
caches on disk only what it sees as one module's globals. A closure over the block
functions cannot be cached (its globals differ per combination but its file does not),
and passing functions as arguments stops inlining and costs a call per stage. So for each
combination of block types this module writes the Python source of one module:

1. the source of every block function the blocks name, and of every
   :func:`~frictionlab._block.block_function` they call, copied in (decorators and
   annotations stripped, each renamed ``_b_<module>__<name>`` so names cannot collide),
   with the numeric module constants they read;
2. the glue, unrolled over the concatenated state: ``rhs``, ``rk4_step``, ``record`` and
   the small helpers of ``docs/blocks.md``;
3. the integrator templates of :mod:`frictionlab.sim.loops` (plain files whose top-level
   functions use the glue's names), copied as they are.

Every function is then decorated with ``njit``: the block functions and the small glue
with ``inline="always"`` (numba inlines them where they are called, one to three places
each), the closed loop's right-hand side ``rhs`` compiled once, apart (:data:`RHS_INLINE`),
and LLVM inlines it into the stages that call it, so the loop is as flat as the
monolithic kernel was. The file's name is a hash of its text, so an edited block is a
new file and never meets a stale cache; numba caches the compiled module beside it.
``docs/architecture.md`` tells the story.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import os
import sys
import tempfile
import types
from dataclasses import dataclass
from pathlib import Path

from frictionlab._block import batch_form
from frictionlab.errors import BlockCompositionError
from frictionlab.sim._blocksource import Bundle, RoleSpec
from frictionlab.sim._glue import glue_source

__all__ = [
    "BlockCompositionError",
    "LoopLayout",
    "bundle_source",
    "compose",
    "loop_module",
    "source_module",
]

_LOOPS = Path(__file__).with_name("loops")
_SAMPLED_TEMPLATES = ("sampled.py",)
"""Templates copied into a sampled layout's module only (a continuous loop's module text,
and so its cache, stay as they were)."""

RHS_INLINE = False
"""Whether ``rhs`` is inlined by numba (``inline="always"``) rather than compiled apart.

``rhs`` (every block's function, composed) is called at ten places or more: four RK4
stages in ``rk4_step``, the trace's ``record``, the stick and crossing steps. numba's
IR-level inlining copies and retypes it, with every block function in it, at each of
them; compiled once apart, LLVM inlines the one copy into each caller (numba links the
callee's module into the caller's). The same flat loop at about 60 % of the compile
time (docs/performance.md, "The first run"); ``True`` is the former scheme, kept for
``benchmarks/bench_compile.py --rhs-inline``. Part of the generated text, so a changed
value is a new module.
"""


@dataclass(frozen=True)
class LoopLayout:
    """What one combination of blocks compiles to: function names and state counts.

    Parameters
    ----------
    friction, controller, compensator, reference : tuple
        ``(role -> function)`` pairs of each block, as ``((role, function), ...)``.
    n_friction, n_controller, n_compensator : int
        The blocks' state counts.
    n_switch_friction, n_switch_compensator : int
        Switching functions of the friction's and compensator's ``switch`` (0: none).
    sampled : tuple
        ``()`` for a continuous loop; for a sampled one (``docs/sampled-control.md``)
        ``(step, n_args, states)``: the name of the discrete observer's step in
        :mod:`frictionlab.observers._streaming_kernels` (``""``: a compensator without
        states, its ``output`` evaluated at the sample), the number of its arguments
        between the state array and ``(w, u)``, and an expression per compensator state
        of the observer's state array ``z`` and arguments ``D``.
    constants : tuple of (str, int)
        Index constants of the run loop, copied into the module.
    names : tuple
        ``((block, parameter fields or None, state names), ...)``: what each block's
        role functions read by name (``p.Fc``, ``w_hat, a_c_hat = s``).

    References
    ----------
    ``docs/blocks.md``.
    """

    friction: tuple
    controller: tuple
    compensator: tuple
    reference: tuple
    n_friction: int
    n_controller: int
    n_compensator: int
    constants: tuple = ()
    names: tuple = ()
    n_switch_friction: int = 0
    n_switch_compensator: int = 0
    sampled: tuple = ()

    def spec(self, block: str) -> RoleSpec:
        """The parameter and state names the role functions of ``block`` read."""
        for name, params, states in self.names:
            if name == block:
                return RoleSpec(params, tuple(states))
        count = {"friction": self.n_friction, "controller": self.n_controller,
                 "compensator": self.n_compensator}.get(block, 0)  # fmt: skip
        return RoleSpec(None, tuple(f"s{i}" for i in range(count)))

    @property
    def stick(self) -> bool:
        return any(role == "stick" for role, _ in self.friction)

    @property
    def n_switches(self) -> int:  # N_SWITCH of the generated module
        return self.n_switch_friction + self.n_switch_compensator

    @property
    def n_states(self) -> int:
        return 2 + self.n_friction + self.n_controller + self.n_compensator


def _module_alias(module: str) -> str:
    return module.removeprefix("frictionlab.").replace(".", "_")


def _header(docstring: str, *, cache: bool, fastmath: bool = True) -> list[str]:
    math_flags = '{"contract", "arcp"}' if fastmath else "False"
    options = f'{{"cache": {bool(cache)!r}, "error_model": "numpy", "fastmath": {math_flags}}}'
    return [
        f'"""{docstring}',
        '"""',
        "",
        "import math",
        "",
        "import numpy as np",
        "from numba import njit",
        "",
        f"_OPTIONS = {options}",
        '_INLINE = dict(_OPTIONS, inline="always")',
        "",
    ]


def bundle_source(bundle: Bundle, *, cache: bool = True, fastmath: bool = True) -> str:
    """A module of ``bundle``'s functions alone, each ``njit(inline="always")``.

    What the differential test compiles (``tests/sim/test_block_codegen.py``): each
    block function as the loop module has it, callable from Python. ``fastmath=False``
    leaves out the contraction, so the compiled function must give its plain-Python
    twin's numbers to the bit.
    """
    parts = _header(
        "Generated by frictionlab.sim._codegen: block functions (named by a hash of the text).",
        cache=cache, fastmath=fastmath,
    )  # fmt: skip
    parts += [f"{name} = {value}" for name, value in sorted(bundle.constants.items())]
    parts += [f"\n\n@njit(**_INLINE)\n{source}" for source in bundle.functions]
    return "\n".join(parts) + "\n"


def loop_source(
    layout: LoopLayout, *, cache: bool = True, step: str = "_OPTIONS", batch: bool = False
) -> str:
    """The whole text of the generated module for ``layout`` (``cache``: numba's disk cache).

    ``step``: the options of ``rk4_step``, ``"_OPTIONS"`` (a function of its own, the
    single loop) or ``"_INLINE"`` (inlined where it is called: the batch kernel's loop
    over runs vectorises only with nothing called in it, :mod:`frictionlab.sim._batch`).
    ``batch``: every block function, role or helper, is copied as its declared batch form
    (:func:`frictionlab._block.batch_form`; the batch kernel's module).
    """
    bundle = Bundle(batch=batch)
    names = {}
    for block in ("friction", "controller", "compensator", "reference"):
        spec = layout.spec(block)
        names[block] = {
            role: bundle.add(function, f"{block} block", spec)
            for role, function in getattr(layout, block)
        }
    def named(pairs: tuple) -> str:
        forms = ((role, batch_form(fn) if batch else fn) for role, fn in pairs)
        return ", ".join(f"{role}={fn.__module__}.{fn.__name__}" for role, fn in forms)

    header = "\n".join(
        _header(
            "Generated by frictionlab.sim._codegen; do not edit (named by a hash of its text).\n"
            f"\nfriction: {named(layout.friction)}"
            f"\ncontroller: {named(layout.controller)}"
            f"\ncompensator: {named(layout.compensator)}"
            f"\nreference: {named(layout.reference)}",
            cache=cache,
        )
    )
    parts = [header]
    parts += [f"{name} = {value}" for name, value in layout.constants]
    parts += [f"{name} = {value}" for name, value in sorted(bundle.constants.items())]
    parts += [f"\n\n@njit(**_INLINE)\n{source}" for source in bundle.functions]
    parts.append(
        glue_source(
            layout,
            names["friction"],
            names["controller"],
            names["compensator"],
            names["reference"],
            step,
            rhs_inline=RHS_INLINE,
        )
    )
    if layout.sampled:
        from frictionlab.sim._sampled_source import sampled_glue

        parts.append(sampled_glue(layout, names["controller"], names["compensator"],
                                  names["reference"]))  # fmt: skip
    for template in sorted(_LOOPS.glob("*.py")):
        if template.name.startswith("_"):
            continue
        if template.name in _SAMPLED_TEMPLATES and not layout.sampled:
            continue
        parts.append(_template_functions(template))
    return "\n".join(parts) + "\n"


def _template_functions(path: Path) -> str:
    """A loop template's top-level functions, each decorated ``@njit(**_OPTIONS)``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = [f"\n# --- {path.name} ---"]
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            node.decorator_list = []
            out.append(f"\n\n@njit(**_OPTIONS)\n{ast.unparse(node)}")
        elif isinstance(node, ast.Assign):  # module constants of the template
            out.append(ast.unparse(node))
    return "\n".join(out)


def _cache_folder() -> Path:
    """Where generated modules are written: beside numba's cache, else the user's cache."""
    candidates = []
    if os.environ.get("FRICTIONLAB_KERNEL_DIR"):
        candidates.append(Path(os.environ["FRICTIONLAB_KERNEL_DIR"]))
    if os.environ.get("NUMBA_CACHE_DIR"):
        candidates.append(Path(os.environ["NUMBA_CACHE_DIR"]) / "frictionlab-loops")
    user_cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    candidates.append(user_cache / "frictionlab")
    candidates.append(Path(tempfile.gettempdir()) / f"frictionlab-{os.getuid()}")
    for folder in candidates:
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(folder, os.W_OK):
            return folder
    raise BlockCompositionError(
        "no writable folder for the generated loop modules (tried "
        + ", ".join(str(c) for c in candidates)
        + "); set FRICTIONLAB_KERNEL_DIR to one"
    )


_MODULES: dict[str, types.ModuleType] = {}


def loop_module(layout: LoopLayout, *, cache: bool = True) -> types.ModuleType:
    """The compiled loop module of ``layout``: generated once, imported once per process.

    The file is written atomically (a temporary file renamed), so concurrent processes
    (a batch's workers) that generate the same combination never read half a file.
    """
    return source_module(loop_source(layout, cache=cache))


def source_module(source: str) -> types.ModuleType:
    """Import generated ``source`` from its hash-named file (written once, atomically)."""
    digest = hashlib.sha256(source.encode()).hexdigest()[:20]
    if digest in _MODULES:
        return _MODULES[digest]
    folder = _cache_folder()
    path = folder / f"fl_loop_{digest}.py"
    if not path.is_file() or path.read_text(encoding="utf-8") != source:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".fl_loop_", suffix=".py")
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(source)
        # A fixed time stamp: numba's cache index keys on the file's mtime, and a file
        # regenerated with the same text must meet its cache again.
        os.utime(tmp, (0, 0))
        os.replace(tmp, path)
    name = f"frictionlab_loop_{digest}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    _MODULES[digest] = module
    return module


def compose(layout: LoopLayout, *, cache: bool = True) -> types.ModuleType:
    """:func:`loop_module` with the block names checked against the roles they need."""
    need = {
        "friction": ("force",),
        "controller": ("control", "error"),
        "compensator": ("output", *(("derivative",) if layout.n_compensator else ())),
        "reference": ("value",),
    }
    for block, roles in need.items():
        given = dict(getattr(layout, block))
        missing = [role for role in roles if role not in given]
        if missing:
            raise BlockCompositionError(
                f"{block} block: no function for the role(s) {', '.join(missing)} "
                "(docs/blocks.md lists each role's signature)"
            )
    return loop_module(layout, cache=cache)
