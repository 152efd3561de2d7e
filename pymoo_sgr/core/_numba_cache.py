"""Keep numba's on-disk cache of the evaluation kernels consistent.

numba invalidates a cached function only when *its own* source file changes, not when a
kernel it calls (in another module) does. The kernels are spread over a few modules, so
before any of them runs we hash all their sources and drop the package's numba cache
files when the hash differs from the one recorded next to them.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

#: the kernel modules, relative to the package's folder
_KERNEL_MODULES = (
    "core/_jit.py",
    "model/geometry.py",
    "model/kinematics.py",
    "model/material_loss.py",
    "model/bending.py",
    "model/phenotype.py",
    "model/objectives.py",
    "model/constraints.py",
    "model/evaluate.py",
    "robustness.py",
    "model/ordering.py",
    "search/landing.py",
)


def ensure_consistent_cache() -> None:
    """Delete stale numba cache files of the kernel modules (best effort, never raises)."""
    here = Path(__file__).resolve().parents[1]  # the package's folder
    try:
        digest = hashlib.sha256()
        for name in _KERNEL_MODULES:
            digest.update((here / name).read_bytes())
        stamp = digest.hexdigest()
        cache = here / "__pycache__"
        marker = cache / "sgr_kernels.sha256"
        if marker.exists() and marker.read_text().strip() == stamp:
            return
        for name in _KERNEL_MODULES:
            source = here / name  # numba caches next to the source, in its __pycache__
            for f in (source.parent / "__pycache__").glob(f"{source.stem}.*.nb[ic]"):
                f.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        marker.write_text(stamp)
    except OSError:
        pass


def kernels_cached(*dispatchers: object) -> bool:
    """True unless calling one of these numba dispatchers will compile it: each is
    compiled in this process already or has an index file in numba's on-disk cache
    (the index exists once a compilation was cached). Unknown → True (say nothing)."""
    for d in dispatchers:
        if getattr(d, "signatures", None):
            continue
        try:
            index = Path(d._cache._cache_file._index_path)  # type: ignore[attr-defined]
        except AttributeError:
            continue
        if not index.exists():
            return False
    return True
