"""glibc malloc settings for our own processes (the CLI and the study's runs).

pymoo allocates and frees arrays of a few hundred kB many times per generation. glibc
serves those with mmap, or trims the heap after freeing them, and every new one then
costs a page fault per 4 kB: a paper-scale GA run had 1.3 million minor faults, about a
fifth of its time. Keeping such memory in the heap (mmap only above 64 MB, trim only above
256 MB of free top) removes nearly all of them. This is a process-wide choice, so the
library never makes it for its users; ``pymoo-sgr`` does it for itself.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
_MMAP_THRESHOLD = 64 * 2**20
_TRIM_THRESHOLD = 256 * 2**20
_done: list[bool] = []


def tune_malloc() -> bool:
    """Apply the settings above once per process; True if they are in effect (glibc on
    Linux), False where there is no glibc ``mallopt`` (nothing changes then)."""
    if _done:
        return _done[0]
    ok = False
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
            mallopt = libc.mallopt
            mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
            mallopt.restype = ctypes.c_int
            ok = bool(mallopt(_M_MMAP_THRESHOLD, _MMAP_THRESHOLD)) and bool(
                mallopt(_M_TRIM_THRESHOLD, _TRIM_THRESHOLD))
        except (OSError, AttributeError):  # not glibc (musl has no mallopt)
            ok = False
    _done.append(ok)
    return ok
