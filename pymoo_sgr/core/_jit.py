"""The numba decorator of the evaluation kernels' building blocks."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from numba import njit
from numba.core.options import DefaultOptions

#: numba's (underscored, long-standing) option that compiles a function without its
#: reference-counting runtime; older or newer numba without it gets plain njit.
_NO_NRT = {"_nrt": False} if hasattr(DefaultOptions, "_nrt") else {}


def kernel(func: Callable | None = None, *, inline: str = "never") -> Any:
    """``numba.njit(cache=True)`` for a kernel that allocates no arrays.

    Each array passed to a compiled function that is not inlined costs numba two atomic
    reference-count updates per call; in the evaluation's inner loops that was a quarter
    of the run time. The functions decorated with this never create, return or keep an
    array (they read and write the caller's), so they are compiled without numba's
    reference counting. Use plain ``njit`` for anything that allocates.
    """
    decorate = njit(cache=True, inline=inline, **_NO_NRT)
    return decorate if func is None else decorate(func)
