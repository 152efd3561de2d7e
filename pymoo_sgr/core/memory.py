"""Memory estimates before big allocations.

With the limits raised (``PYMOO_SGR_LIMITS``) a run can ask for more memory than the
machine has; numpy would then die deep inside with a ``MemoryError`` (or the system would
swap for hours). The commands estimate what they are about to allocate and refuse with
the figures first: ``tolerance: --samples 10000000000 needs 596 GiB; this machine has
23 GiB``. This module imports only :mod:`pymoo_sgr.core.errors`.
"""

from __future__ import annotations

import os

from .errors import SGRError

__all__ = ["MemoryNeedError", "check_memory", "machine_memory", "population_bytes",
           "show_bytes"]


class MemoryNeedError(SGRError):
    """The work asked for needs more memory than the machine has."""


def machine_memory() -> int | None:
    """The machine's physical memory in bytes (None where it cannot be told)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):  # pragma: no cover - not POSIX
        return None


def show_bytes(n: float) -> str:
    """``n`` bytes in words: ``"596 GiB"``, ``"12.5 MiB"``."""
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= size:
            v = n / size
            return f"{v:.0f} {unit}" if v >= 10 else f"{v:.1f} {unit}"
    return f"{n:.0f} bytes"


def check_memory(what: str, needed: float, error: type[SGRError] = MemoryNeedError) -> None:
    """Raise ``error`` naming ``what`` if ``needed`` bytes are more than the machine's
    memory (nothing is checked where the memory cannot be told)."""
    have = machine_memory()
    if have is not None and needed > have:
        raise error(f"{what} needs {show_bytes(needed)}; this machine has {show_bytes(have)}")


def population_bytes(pop_size: int, n_var: int, n_targets: int) -> float:
    """About what a paper algorithm's run holds for a population of ``pop_size``: parents
    and offspring (pymoo keeps each individual as an object with its x, F, G and the
    phenotype) and the kernel's work arrays, all in float64. Measured: GA on paper task 3
    (324 genes, 8 targets) grows by 20 KB per individual (275 MiB at N = 1000, 638 MiB at
    N = 20 000); the estimate is 1.5 times that."""
    per_design = 8 * (6 * n_var + 30 * n_targets + 16) + 1500  # arrays + an Individual
    return 1.5 * pop_size * per_design
