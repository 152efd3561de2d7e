"""One registration per concept: a :class:`Registry` holds the entries of one kind (the
algorithms, the objectives, the exports), each declared once, and every place that lists
that kind (the CLI's choices and help, the settings, the plots, the reports, the output
columns, the record checks) reads it.

An entry is any object with a ``name`` (a dataclass, usually); the registry keeps them in
the order they were registered (the package's own first, in the paper's order).

Plugins — modules outside the package that register their own entries — are imported
once, the first time a registry is read (:func:`load_plugins`):

* modules named in the environment variable ``PYMOO_SGR_PLUGINS`` (comma-separated,
  importable from ``sys.path``; the current folder counts), and
* installed packages that declare an entry point in the group ``pymoo_sgr.plugins``
  (``[project.entry-points."pymoo_sgr.plugins"] mine = "my_package.sgr_plugin"``).

This module imports nothing of the package but its errors, so that every floor can hold a
registry.
"""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Callable, Iterator
from typing import Any, Generic, TypeVar

from pymoo_sgr.core.errors import SGRError

__all__ = ["PLUGINS_ENV", "PLUGIN_GROUP", "PluginError", "Registry", "RegistryError",
           "load_plugins"]

#: The environment variable naming plugin modules (comma-separated).
PLUGINS_ENV = "PYMOO_SGR_PLUGINS"
#: The entry-point group of installed plugins.
PLUGIN_GROUP = "pymoo_sgr.plugins"

T = TypeVar("T")


class RegistryError(SGRError, ValueError):
    """A bad registration (no name, a name taken) or a lookup of an unknown name."""


class PluginError(SGRError):
    """A plugin module that cannot be imported or that fails while registering."""


_LOADED: list[str] = []  # the plugin modules imported so far (in order)
_LOADING: list[bool] = []  # True while load_plugins runs (a plugin may read a registry)


_ENTRY_POINTS: list[tuple[str, str]] = []  # the installed plugins, scanned once
_SCANNED: list[bool] = []


def _entry_point_modules() -> list[tuple[str, str]]:
    """The installed plugins (module, where named): the metadata is scanned once per
    process (a scan takes tens of ms, and every registry read asks)."""
    if not _SCANNED:
        try:
            from importlib.metadata import entry_points

            eps = entry_points(group=PLUGIN_GROUP)
        except Exception:  # noqa: BLE001 - broken metadata of an unrelated package
            eps = ()
        _ENTRY_POINTS[:] = [(ep.value.split(":")[0],
                             f"the entry point {ep.name!r} of group {PLUGIN_GROUP}")
                            for ep in eps]
        _SCANNED.append(True)
    return list(_ENTRY_POINTS)


def plugin_modules() -> list[tuple[str, str]]:
    """The plugins to import: (module, where it is named), the environment's first."""
    named = [(m.strip(), f"the environment variable {PLUGINS_ENV}")
             for m in os.environ.get(PLUGINS_ENV, "").split(",") if m.strip()]
    return named + _entry_point_modules()


def load_plugins() -> list[str]:
    """Import every plugin module (:func:`plugin_modules`) not imported yet; their
    registrations run on import. Returns the modules imported so far.

    A module that cannot be imported, or that raises while registering, is a PluginError
    naming it and where it was named."""
    if _LOADING:
        return list(_LOADED)
    _LOADING.append(True)
    try:
        if "" not in sys.path and os.getcwd() not in sys.path:
            sys.path.insert(0, os.getcwd())  # a plugin beside the user, as `python -m` finds
        for module, where in plugin_modules():
            if module in _LOADED:
                continue
            try:
                importlib.import_module(module)
            except SGRError as exc:
                raise PluginError(f"plugin {module!r} (named in {where}): {exc}") from exc
            except Exception as exc:  # noqa: BLE001 - any failure of a user's module
                raise PluginError(f"plugin {module!r} (named in {where}) cannot be imported: "
                                  f"{type(exc).__name__}: {exc}") from exc
            _LOADED.append(module)
    finally:
        _LOADING.clear()
    return list(_LOADED)


class Registry(Generic[T]):
    """The entries of one ``kind`` ("algorithm", "objective", "export"), by name.

    ``check`` (optional) is called with each new entry and raises RegistryError if it is
    malformed, so that a bad registration fails where it is made, not where it is used.
    Lookups are case-insensitive when ``fold_case``; names keep their spelling.
    """

    def __init__(self, kind: str, check: Callable[[T], None] | None = None,
                 fold_case: bool = True) -> None:
        self.kind = kind
        self._check = check
        self._fold = fold_case
        self._entries: dict[str, T] = {}
        self._builtin: set[str] = set()
        self._sealed = False  # the package's own entries are in: later ones are plugins'

    def _key(self, name: str) -> str:
        return name.lower() if self._fold else name

    def register(self, entry: T) -> T:
        """Add ``entry`` (returned, so this works as a decorator on a class or function
        with a ``name``). A name already taken is an error: a plugin never replaces one
        of the package's entries silently."""
        name = getattr(entry, "name", None)
        if not isinstance(name, str) or not name.strip():
            raise RegistryError(f"a {self.kind} needs a non-empty string name, got "
                                f"{name!r}")
        key = self._key(name)
        if key in self._entries:
            raise RegistryError(f"{self.kind} {name!r} is registered already; choose "
                                "another name")
        if self._check is not None:
            self._check(entry)
        self._entries[key] = entry
        if not self._sealed:
            self._builtin.add(key)
        return entry

    def seal(self) -> None:
        """Mark the end of the package's own registrations (the module that makes them
        calls this); everything registered afterwards is a plugin's."""
        self._sealed = True

    def unregister(self, name: str) -> None:
        """Remove a plugin's entry (for tests; the package's own cannot be removed)."""
        key = self._key(name)
        if key in self._builtin:
            raise RegistryError(f"{self.kind} {name!r} is the package's own; it cannot be "
                                "removed")
        self._entries.pop(key, None)

    def _all(self) -> dict[str, T]:
        load_plugins()
        return self._entries

    def __getitem__(self, name: str) -> T:
        entries = self._all()
        try:
            return entries[self._key(name)]
        except (KeyError, AttributeError):
            raise RegistryError(f"unknown {self.kind} {name!r}; use one of "
                                f"{', '.join(self.names())}") from None

    def get(self, name: str, default: Any = None) -> T | Any:
        return self._all().get(self._key(name), default)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and self._key(name) in self._all()

    def __iter__(self) -> Iterator[T]:
        return iter(list(self._all().values()))

    def __len__(self) -> int:
        return len(self._all())

    def names(self) -> tuple[str, ...]:
        """Every entry's name, in registration order (the package's own first)."""
        return tuple(e.name for e in self._all().values())

    def builtin_names(self) -> tuple[str, ...]:
        """The package's own entries' names (no plugin is imported for this)."""
        return tuple(e.name for k, e in self._entries.items()
                     if k in self._builtin)

    def registered(self) -> tuple[T, ...]:
        """Every entry registered so far, in order, without importing plugins (for a
        ``check`` that compares an entry with the others)."""
        return tuple(self._entries.values())

    def builtins(self) -> tuple[T, ...]:
        """The package's own entries, in order (no plugin is imported for this)."""
        return tuple(e for k, e in self._entries.items() if k in self._builtin)

    def is_builtin(self, name: str) -> bool:
        return self._key(name) in self._builtin

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {list(self.names())})"
