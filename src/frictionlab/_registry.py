"""A plain name -> class registry that refuses a duplicate name."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from frictionlab.errors import ParameterError, UnknownNameError, bounded_repr

__all__ = ["Registry"]

T = TypeVar("T")


class Registry(Generic[T]):
    """Map of names to objects, filled by :meth:`register`; a name can be used once.

    Parameters
    ----------
    what : str
        What the registry holds, used in error messages ("friction model").
    """

    def __init__(self, what: str) -> None:
        self._what = what
        self._items: dict[str, T] = {}
        self._watchers: list[Callable[[], None]] = []

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator that registers an object under ``name``."""

        def decorate(obj: T) -> T:
            self.add(name, obj)
            return obj

        return decorate

    def add(self, name: str, obj: T) -> None:
        """Register ``obj`` under ``name``; a name already taken is an error."""
        if name in self._items:
            raise ParameterError(f"{self._what} {name!r} is already registered")
        self._items[name] = obj
        for watcher in self._watchers:
            watcher()

    def remove(self, name: str) -> None:
        """Unregister ``name`` (a test's block, once its tests are done); unknown is an error."""
        self.get(name)  # the error of an unknown name
        del self._items[name]
        for watcher in self._watchers:
            watcher()

    def watch(self, callback: Callable[[], None]) -> None:
        """Call ``callback()`` after every later :meth:`add` or :meth:`remove` (a scenario's
        field types)."""
        self._watchers.append(callback)

    def get(self, name: str) -> T:
        """The object registered as ``name``; an unknown name lists the known ones."""
        try:
            return self._items[name]
        except KeyError:
            known = ", ".join(sorted(self._items)) or "(none)"
            raise UnknownNameError(
                f"unknown {self._what} {bounded_repr(name)}; known: {known}"
            ) from None

    def names(self) -> list[str]:
        """Registered names, in registration order."""
        return list(self._items)

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)
