"""Module paths from before the package's floor and model moved into ``core/`` and
``model/``: ``import pymoo_sgr.geometry`` (and ``from pymoo_sgr.material_loss import …``,
as older scripts and the docs of earlier versions write it) gives the very module
``pymoo_sgr.model.geometry``, not a copy, so patching one patches the other.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import sys
from types import ModuleType

#: old module name (under the package) -> its home now
MOVED: dict[str, str] = {
    **{m: f"core.{m}" for m in ("errors", "limits", "validation", "readers", "options",
                                "names", "_atomic", "_jit", "_numba_cache", "_malloc",
                                "output_text", "_owned", "memory")},
    **{m: f"model.{m}" for m in ("kinematics", "geometry", "phenotype", "objectives",
                                 "constraints", "material_loss", "evaluate", "plan",
                                 "ordering", "bending")},
}


class _Alias:
    """Finds ``<package>.<old>`` and loads it as the module at its new path (a meta path
    finder and loader by protocol: importlib.abc would make the package's import heavy)."""

    def __init__(self, package: str) -> None:
        self.package = package

    def find_spec(self, fullname, path=None, target=None):  # noqa: D102
        head, _, old = fullname.rpartition(".")
        if head != self.package or old not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)

    def create_module(self, spec) -> ModuleType:  # noqa: D102
        old = spec.name.rpartition(".")[2]
        module = importlib.import_module(f"{self.package}.{MOVED[old]}")
        self._spec = module.__spec__  # the import machinery sets __spec__: restore it
        return module

    def exec_module(self, module: ModuleType) -> None:  # noqa: D102
        module.__spec__ = self._spec


def install_moved_modules(package: str) -> None:
    """Let the old paths of the moved modules import (once per process)."""
    if not any(isinstance(f, _Alias) and f.package == package for f in sys.meta_path):
        sys.meta_path.insert(0, _Alias(package))  # before any finder that knows old files
