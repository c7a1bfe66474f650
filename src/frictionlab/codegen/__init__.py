"""C code generation: a streaming observer as dependency-free C99 for a microcontroller.

The C is translated from the streaming observers' own kernel source
(:mod:`frictionlab.codegen._translate`), so it and the Python observer cannot drift
apart; ``docs/codegen.md`` describes the files, the design and the equivalence bounds.
"""

from frictionlab._lazy import imported_names
from frictionlab.codegen.observer_c import (
    OBSERVERS,
    PRECISIONS,
    GeneratedObserver,
    generate_observer_c,
    observer_from_gains,
    write_observer_c,
)

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
