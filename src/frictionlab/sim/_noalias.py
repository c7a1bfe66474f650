"""A numba compiler whose functions tell LLVM that their array arguments do not overlap.

The batch kernel's loop over runs (:mod:`frictionlab.sim._batch`) stores each run's state
and accumulators and reads its numbers and the friction's table (an index computed per
run: a gather). Without knowing that those arrays are separate memory, LLVM's loop
vectoriser refuses the loop ("cannot identify array bounds", "unsafe indirect
dependence"): it cannot check an indirect access at run time. numba has the flag that
marks every pointer argument ``noalias`` (its parfors set it where they prove it) but no
option of ``njit`` for it; this pipeline sets it. The batch kernel's arrays are separate
allocations, and the arrays passed twice (a block without arrays gets the same
placeholder) are only read, which ``noalias`` allows.
"""

from __future__ import annotations

from numba.core.compiler import CompilerBase, DefaultPassBuilder

__all__ = ["ArgumentsDoNotAlias"]


class ArgumentsDoNotAlias(CompilerBase):
    """numba's nopython pipeline with ``flags.noalias`` set (``njit(pipeline_class=...)``)."""

    def define_pipelines(self) -> list:
        self.state.flags.noalias = True
        return [DefaultPassBuilder.define_nopython_pipeline(self.state)]
