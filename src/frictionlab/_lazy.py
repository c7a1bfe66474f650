"""Lazy re-exports: a package names its public objects without importing their modules.

``import frictionlab`` and ``frictionlab --help`` should not pay for scipy.optimize,
numba, pydantic or matplotlib that a given command never uses (issue 10). A package's
``__init__`` lists each public name with the module that defines it and installs the
module-level ``__getattr__`` (PEP 562) made here: the first access of ``fl.simulate``
imports ``frictionlab.sim.engine`` and caches the function on the package, so later
accesses are plain attribute lookups.

A package's ``__all__`` is derived, never hand-kept, so a name cannot be exported
without being declared once: from the lazy table (:func:`exported_names`) or, for a
package that imports its public names eagerly (``frictionlab.friction``, whose imports
register the models), from the names its imports bound (:func:`imported_names`).
"""

from __future__ import annotations
import __future__

import importlib
import sys
from collections.abc import Callable, Iterable, Mapping
from types import ModuleType

__all__ = ["exported_names", "imported_names", "lazy_exports"]

_FutureFeature = type(__future__.annotations)


def _ruff_order(name: str) -> tuple[int, str]:
    # Constants, then classes, then functions and variables (ruff's RUF022 order).
    if name.isupper() and len(name) > 1:
        return (0, name)
    if name[0].isupper():
        return (1, name)
    return (2, name)


def exported_names(
    package: str, exports: Mapping[str, str], *, also: Iterable[str] = ()
) -> list[str]:
    """``__all__`` of ``package`` from its lazy table :func:`lazy_exports` serves.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : mapping of str to str
        Its table, public name -> defining module.
    also : iterable of str
        Names the package defines itself (``__version__``).

    Returns
    -------
    list of str
        The names, constants, classes, then functions (ruff's RUF022 order), then the
        namespaces (the subpackages the table maps to themselves), sorted.
    """
    namespaces = sorted(n for n, m in exports.items() if m == f"{package}.{n}")
    names = [*(n for n in exports if n not in namespaces), *also]
    return sorted(names, key=_ruff_order) + namespaces


def imported_names(
    namespace: Mapping[str, object], *, lazy: Mapping[str, str] | None = None
) -> list[str]:
    """``__all__`` of a package that imports its public names: the names its imports bound.

    Parameters
    ----------
    namespace : mapping
        The package's ``globals()`` after its imports.
    lazy : mapping of str to str
        Its lazy table, if it has one beside the imports.

    Returns
    -------
    list of str
        Every public name bound in ``namespace`` (not a private one, not a submodule, not
        this module's helpers) and every name of ``lazy``, in ruff's RUF022 order.
    """
    helpers = (lazy_exports, exported_names, imported_names)
    names = [
        name
        for name, value in namespace.items()
        if not name.startswith("_")
        and not isinstance(value, ModuleType | _FutureFeature)
        and not any(value is helper for helper in helpers)
    ]
    return sorted({*names, *(lazy or {})}, key=_ruff_order)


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
