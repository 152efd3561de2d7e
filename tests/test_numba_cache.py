"""The guard that keeps numba's on-disk cache of the kernels consistent (_numba_cache).

numba invalidates a cached function only when its own file changes, not when a kernel it
calls from another module does; the guard drops every kernel cache file when any kernel
source changed. Exercised on a copy of the package's kernel sources in a temporary folder.
"""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import pymoo_sgr
from pymoo_sgr.core import _numba_cache

PACKAGE = Path(pymoo_sgr.__file__).parent
GUARD = "core/_numba_cache.py"  # the guard itself, relative to the package


def _guard_in(folder: Path):
    """The guard module loaded from ``folder`` (so it looks after that folder's cache)."""
    for name in (*_numba_cache._KERNEL_MODULES, GUARD):
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(PACKAGE / name, folder / name)
    spec = importlib.util.spec_from_file_location("guard_copy", folder / GUARD)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _cache_files(folder: Path) -> list[str]:
    return sorted(p.name for p in (folder / "model" / "__pycache__").glob("*.nb[ic]"))


def test_a_changed_kernel_source_drops_every_kernel_cache_file(tmp_path):
    guard = _guard_in(tmp_path)
    cache = tmp_path / "model" / "__pycache__"  # numba's cache of the model's kernels
    cache.mkdir(parents=True)
    marker = tmp_path / "__pycache__" / "sgr_kernels.sha256"
    guard.ensure_consistent_cache()  # first call: records the sources' stamp
    files = ["evaluate._evaluate_range-1.py311.nbi", "evaluate._evaluate_range-1.py311.1.nbc",
             "geometry.segment_hits_cylinder-5.py311.nbi", "design.other-1.py311.nbi"]
    for f in files:
        (cache / f).write_bytes(b"cached")
    guard.ensure_consistent_cache()  # nothing changed: the cache stays
    assert _cache_files(tmp_path) == sorted(files)

    with (tmp_path / "model" / "geometry.py").open("a") as fh:  # one kernel module changes ...
        fh.write("\n# edited\n")
    guard.ensure_consistent_cache()
    # ... and the cache of every kernel module goes, not only geometry's; others stay
    assert _cache_files(tmp_path) == ["design.other-1.py311.nbi"]
    stamp = marker.read_text()
    guard.ensure_consistent_cache()
    assert marker.read_text() == stamp  # stable once recorded


def test_the_guard_never_raises(tmp_path):
    guard = _guard_in(tmp_path)
    (tmp_path / "model" / "phenotype.py").unlink()  # an unreadable source: best effort, no error
    guard.ensure_consistent_cache()


def test_every_kernel_module_is_watched():
    """Every module compiled with numba is in the guard's list (else its edits would not
    reach the cached callers)."""
    compiled = sorted(p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")
                      if "@kernel" in p.read_text() or "@njit" in p.read_text())
    assert set(compiled) <= set(_numba_cache._KERNEL_MODULES)


def test_kernels_in_a_subpackage_are_looked_after_too(tmp_path):
    guard = _guard_in(tmp_path)
    guard.ensure_consistent_cache()
    sub = tmp_path / "search" / "__pycache__"
    sub.mkdir(parents=True, exist_ok=True)
    (sub / "landing._land_kernel-1.py311.nbi").write_bytes(b"cached")
    (sub / "other.f-1.py311.nbi").write_bytes(b"cached")
    with (tmp_path / "model" / "kinematics.py").open("a") as fh:  # a kernel it calls changes
        fh.write("\n# edited\n")
    guard.ensure_consistent_cache()
    assert sorted(p.name for p in sub.iterdir()) == ["other.f-1.py311.nbi"]
