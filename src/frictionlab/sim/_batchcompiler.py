"""The batch kernel's numba compiler: array arguments that do not overlap, 512-bit vectors.

The batch kernel's loop over runs (:mod:`frictionlab.sim._batch`) stores each run's state
and accumulators and reads its numbers and the friction's table (at an index computed
per run: a gather). Two things stand between that loop and LLVM's loop vectoriser, and
numba's ``njit`` has an option for neither:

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

Both are numba internals (``Flags.noalias``, ``NativeLowering.lowering_class``,
``Lower.pre_lower``) as of numba 0.68; ``tests/sim/test_many.py`` checks in the
compiled assembly that the loop is vectorised 8 wide, so a numba that changes them
fails a test instead of getting slow in silence.
"""

from __future__ import annotations

from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import register_pass
from numba.core.lowering import Lower
from numba.core.typed_passes import NativeLowering

__all__ = ["BatchCompiler"]

VECTOR_BITS = 512
"""The vector width LLVM is asked to prefer (AVX-512: 8 doubles; on a machine without
it LLVM uses the widest it has)."""


class _WideLower(Lower):
    def pre_lower(self) -> None:
        super().pre_lower()
        # A string attribute, which llvmlite's list of known attributes does not hold.
        set.add(self.builder.function.attributes, f'"prefer-vector-width"="{VECTOR_BITS}"')


@register_pass(mutates_CFG=True, analysis_only=False)
class _WideNativeLowering(NativeLowering):
    _name = "frictionlab_batch_native_lowering"

    @property
    def lowering_class(self) -> type:
        return _WideLower


class BatchCompiler(CompilerBase):
    """numba's nopython pipeline with ``flags.noalias`` set and functions lowered with
    ``prefer-vector-width`` (``njit(pipeline_class=BatchCompiler)``)."""

    def define_pipelines(self) -> list:
        self.state.flags.noalias = True
        pm = DefaultPassBuilder.define_nopython_pipeline(self.state)
        pm.passes[:] = [
            (_WideNativeLowering if cls is NativeLowering else cls, what) for cls, what in pm.passes
        ]
        return [pm]
