"""Integrator templates of the generated loop (``docs/blocks.md``).

Each ``*.py`` file here other than this one is text, not a module: its top-level functions
use the names the generated module defines (``rhs``, ``rk4_step``, ``record``, ``NX``,
the ``M_*``/``C_*`` indices of :mod:`frictionlab.sim.kernel`, ...), and
:mod:`frictionlab.sim._codegen` copies them into every generated module, decorated
with ``njit``. They are never imported.
"""
