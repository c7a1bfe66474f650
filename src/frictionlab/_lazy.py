"""Lazy re-exports: a package names its public objects without importing their modules.

``import frictionlab`` and ``frictionlab --help`` should not pay for scipy.optimize,
numba, pydantic or matplotlib that a given command never uses (issue 10). A package's
``__init__`` lists each public name with the module that defines it and installs the
module-level ``__getattr__`` (PEP 562) made here: the first access of ``fl.simulate``
imports ``frictionlab.sim.engine`` and caches the function on the package, so later
accesses are plain attribute lookups.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str, exports: Mapping[str, str]
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` that import ``exports[name]`` on use.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : mapping of str to str
        Public name -> the module (absolute name) that defines it; a subpackage listed
        as its own name (``"analysis": "frictionlab.analysis"``) is the module itself.
    """

    def __getattr__(name: str) -> object:
        module = exports.get(name)
        if module is None:
            # AttributeError, so that ``from package import submodule`` falls back to
            # importing the submodule.
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        imported = importlib.import_module(module)
        # A namespace (``fl.analysis``) maps to itself; any other name is the module's.
        value = imported if module == f"{package}.{name}" else getattr(imported, name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__
