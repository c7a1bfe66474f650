"""The batch kernel's numba compiler: array arguments that do not overlap, 512-bit vectors.

The batch kernel's loop over runs (:mod:`frictionlab.sim._batch`) stores each run's state
and accumulators and reads its numbers and, for some blocks, a table at an index
computed per run (a gather). Two things stand between that loop and LLVM's loop
vectoriser, and numba's ``njit`` has an option for neither:

* **aliasing**: without knowing that those arrays are separate memory, the vectoriser
  refuses the loop ("cannot identify array bounds", "unsafe indirect dependence": an
  indirect access cannot be checked at run time). numba has the flag that marks every
  pointer argument ``noalias`` (its parfors set it where they prove it); this pipeline
  sets it. The batch kernel's arrays are separate allocations, and the arrays passed
  twice (blocks without arrays get the same placeholder) are only read, which
  ``noalias`` allows;
* **the vector width**: LLVM's tuning for this machine's cores (numba names them
  ``rocketlake``) prefers 256-bit vectors, 4 doubles, and the loop came out 4 runs wide
  (41 ns per run-step of the LuGre adaptive loop); the function attribute
  ``prefer-vector-width=512`` makes it 8 (21 ns, the same numbers). It is set on the
  functions this pipeline lowers only, so numba's other code and its cache are as before.

Two more settings, measured on the LuGre adaptive loop (``benchmarks/bench_sweep.py``):

* **the stack's alignment**: the loop body keeps more values than the 32 vector
  registers hold, so LLVM spills some to the stack, with unaligned moves on a frame that
  is 16-byte aligned only: where the thread's stack happened to start decided whether
  every spill crossed a cache line (the same kernel ran at 8 or at 12 ns per run-step
  from one process to the next). ``alignstack(64)`` aligns the frame;
* **interleaving**: each run's step is a long chain of dependent operations (four RK4
  stages, ``exp`` and a division in each) and the loop body is too long for the core
  to overlap one iteration's chain with the next's. LLVM's vectoriser is told to
  interleave :data:`INTERLEAVE` vectors of runs per iteration (LLVM's option
  ``-force-vector-interleave``, set while this pipeline lowers and optimises a
  function, under numba's compiler lock, and set back after), so two independent
  chains run side by side.

All of these are numba internals (``Flags.noalias``, ``NativeLowering.lowering_class``,
``NativeLowering.run_pass``, ``Lower.pre_lower``) as of numba 0.68;
``tests/sim/test_many.py`` checks in the compiled assembly that the loop is vectorised 8
wide and the frame realigned, so a numba that changes them fails a test instead of
getting slow in silence.
"""

from __future__ import annotations

import llvmlite.binding as llvm
from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import register_pass
from numba.core.lowering import Lower
from numba.core.typed_passes import NativeLowering

__all__ = ["BatchCompiler", "settings"]

VECTOR_BITS = 512
"""The vector width LLVM is asked to prefer (AVX-512: 8 doubles; on a machine without
it LLVM uses the widest it has)."""


INTERLEAVE = 2
"""Vectors of runs per iteration of the loop over runs (16 runs with AVX-512)."""

STACK_ALIGN = 64
"""Bytes: the alignment of the kernel's stack frame (its spilled vector registers)."""


def settings() -> tuple[int, int, int]:
    """``(VECTOR_BITS, STACK_ALIGN, INTERLEAVE)``, written into the batch module's text."""
    return VECTOR_BITS, STACK_ALIGN, INTERLEAVE


class _WideLower(Lower):
    def pre_lower(self) -> None:
        super().pre_lower()
        # Attributes llvmlite's list of known attributes does not hold, added as text.
        attributes = self.builder.function.attributes
        set.add(attributes, f'"prefer-vector-width"="{VECTOR_BITS}"')
        set.add(attributes, f"alignstack({STACK_ALIGN})")


@register_pass(mutates_CFG=True, analysis_only=False)
class _WideNativeLowering(NativeLowering):
    _name = "frictionlab_batch_native_lowering"

    @property
    def lowering_class(self) -> type:
        return _WideLower

    def run_pass(self, state) -> bool:
        # Lowering, LLVM's optimisation and the machine code all happen in this pass
        # (numba's get_executable finalises the library), under numba's compiler lock.
        llvm.set_option("", f"--force-vector-interleave={INTERLEAVE}")
        try:
            return super().run_pass(state)
        finally:
            llvm.set_option("", "--force-vector-interleave=0")  # LLVM's default: its own choice


class BatchCompiler(CompilerBase):
    """numba's nopython pipeline with ``flags.noalias`` set and functions lowered with
    ``prefer-vector-width``, ``alignstack`` and :data:`INTERLEAVE`
    (``njit(pipeline_class=BatchCompiler)``)."""

    def define_pipelines(self) -> list:
        self.state.flags.noalias = True
        pm = DefaultPassBuilder.define_nopython_pipeline(self.state)
        pm.passes[:] = [
            (_WideNativeLowering if cls is NativeLowering else cls, what) for cls, what in pm.passes
        ]
        return [pm]
