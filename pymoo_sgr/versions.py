"""Versions of the package and of what its numbers depend on (for provenance records)."""

from __future__ import annotations

import platform
from importlib import metadata


def versions() -> dict[str, str]:
    """{"pymoo_sgr", "pymoo", "numpy", "numba", "python"} version strings."""
    from pymoo_sgr import __version__

    out = {"pymoo_sgr": __version__}
    for dist in ("pymoo", "numpy", "numba"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:  # pragma: no cover - all are dependencies
            out[dist] = "unknown"
    out["python"] = platform.python_version()
    return out
