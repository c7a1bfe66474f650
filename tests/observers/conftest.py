"""Shared fixture: compile a module's block functions with numba, as the engine uses them.

Before the engine composes them into a loop, the tests compile each marked function of a
block module into one namespace (the marked functions it calls resolved to their
compiled twins, ``math`` and ``np`` as the block contract allows) and check that the
compiled version gives the plain-Python twin's numbers.
"""

import math
import types

import numpy as np
import pytest
from numba import njit


@pytest.fixture(scope="session")
def compile_blocks():
    """The function :func:`compiled_blocks`."""
    return compiled_blocks


def compiled_blocks(module):
    """``{name: njit function}`` for every ``@block_function`` of ``module``."""
    marked = {
        name: obj
        for name, obj in vars(module).items()
        if callable(obj) and getattr(obj, "__block_function__", False)
    }
    # Marked functions from other modules that these call (e.g. the regressor).
    for obj in list(marked.values()):
        for name in obj.__code__.co_names:
            callee = obj.__globals__.get(name)
            if getattr(callee, "__block_function__", False):
                marked.setdefault(name, callee)
    namespace = {"math": math, "np": np}
    for name, obj in marked.items():
        plain = types.FunctionType(obj.__code__, namespace, name, obj.__defaults__)
        namespace[name] = njit(error_model="numpy")(plain)
    return {name: namespace[name] for name in marked}
