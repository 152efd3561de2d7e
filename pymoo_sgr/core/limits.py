"""The size and magnitude limits of every input, and how to raise them.

A mistyped or hostile input must not allocate gigabytes or run for hours: the readers and
checks (:mod:`pymoo_sgr.core.validation`, :mod:`pymoo_sgr.core.readers`) compare sizes and
magnitudes with these limits before any work starts. Each can be raised (or lowered) with
the environment variable ``PYMOO_SGR_LIMITS``, e.g.
``PYMOO_SGR_LIMITS="links=5000,cylinders=20000"``; ``docs/task_files.md`` lists them.
This module imports only :mod:`pymoo_sgr.core.errors`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

from .errors import SGRError

__all__ = ["LIMITS", "LIMITS_ENV", "MAX_ANGLE", "Limit", "limit", "limit_hint"]

#: The environment variable that raises (or lowers) the limits, ``name=value,...``.
LIMITS_ENV = "PYMOO_SGR_LIMITS"


# ----------------------------------------------------------------------------- limits

@dataclass(frozen=True)
class Limit:
    """One size or magnitude limit: its ``name`` (as in ``PYMOO_SGR_LIMITS``), default
    ``value``, the ``unit`` it is counted in and what it bounds."""

    name: str
    value: float
    unit: str
    what: str

    @property
    def integral(self) -> bool:
        return float(self.value).is_integer() and self.unit not in ("cm", "deg", "kPa", "g")


#: The limits, by name. Defaults are far above anything the paper's study needs (its tasks
#: have 20 links, at most 8 targets and 16 cylinders, N = G = 500) and far below what
#: would exhaust a workstation's memory or patience.
LIMITS: dict[str, Limit] = {lim.name: lim for lim in (
    Limit("links", 1000, "links", "the link budget n_links of a task"),
    Limit("targets", 100, "targets", "the targets of a task"),
    Limit("genes", 20_000, "genes", "the genes of a task, (2·targets + 1)·n_links"),
    Limit("cylinders", 500, "cylinders", "the cylinders of a task, walls and boxes "
                                         "expanded (drawing one takes about 0.05 s)"),
    Limit("coordinate", 1e6, "cm", "the magnitude of a coordinate (x, y, z)"),
    Limit("length", 1e6, "cm", "a length (link lengths, radius, height, spacing, ...)"),
    Limit("pressure", 1e4, "kPa", "an inflation pressure (the task's pressure)"),
    Limit("mass", 1e6, "g", "a mass (the task's tip_mass; body_mass in g per cm)"),
    Limit("pop_size", 100_000, "individuals", "the population size"),
    Limit("n_gen", 1_000_000, "generations", "the number of generations"),
    Limit("pop_genes", 2 * 10**7, "genes", "population size × genes of the task (the size of "
                                       "one population's decision matrix)"),
    Limit("runs", 10_000, "runs", "the runs per task and setting of a study"),
    Limit("samples", 1_000_000, "samples", "the robots drawn by a tolerance analysis "
                                           "(--samples)"),
    Limit("attempts", 100, "attempts", "the attempts per run of a study (--max-attempts)"),
    Limit("workers", 256, "workers", "the worker processes of a local study cluster or of "
                                     "the search (--workers)"),
    Limit("threads", 256, "threads", "the numba threads of a paper algorithm's evaluation "
                                     "(--threads)"),
    Limit("file_size", 64 * 2**20, "bytes", "a file read as input (task, design, "
                                             "manifest, run record, log)"),
    Limit("depth", 64, "levels", "the nesting of lists and mappings in a YAML or JSON "
                                 "file"),
    Limit("yaml_aliases", 100, "aliases", "the aliases (*name) in a YAML file"),
    Limit("yaml_nodes", 50_000, "values", "the values of a YAML file, its aliases "
                                          "expanded"),
    Limit("text", 100_000, "characters", "a string (a task's name or description)"),
)}
#: Angles (degrees) are bounded by a full turn; that bound is not a tunable limit.
MAX_ANGLE = 360.0

_env_cache: tuple[str, dict[str, float]] | None = None


def _overrides() -> dict[str, float]:
    """The values of ``PYMOO_SGR_LIMITS`` (parsed once per distinct value)."""
    global _env_cache
    text = os.environ.get(LIMITS_ENV, "")
    if _env_cache is not None and _env_cache[0] == text:
        return _env_cache[1]
    out: dict[str, float] = {}
    for part in filter(None, (p.strip() for p in text.split(","))):
        name, sep, value = part.partition("=")
        name = name.strip()
        if not sep or name not in LIMITS:
            raise SGRError(f"{LIMITS_ENV}: expected name=value pairs with names from "
                           f"{', '.join(LIMITS)}, got {part!r}")
        try:
            v = float(value)
        except ValueError:
            v = math.nan
        if not (math.isfinite(v) and v > 0) or (LIMITS[name].integral and not v.is_integer()):
            raise SGRError(f"{LIMITS_ENV}: {name}: expected a positive "
                           f"{'integer' if LIMITS[name].integral else 'number'}, got "
                           f"{value.strip()!r}")
        out[name] = v
    _env_cache = (text, out)
    return out


def limit(name: str) -> Any:
    """The current value of limit ``name`` (``PYMOO_SGR_LIMITS`` or the default)."""
    lim = LIMITS[name]
    v = _overrides().get(name, lim.value)
    return int(v) if lim.integral else float(v)


def limit_hint(name: str) -> str:
    """How to raise limit ``name``, for messages."""
    return f"the limit; raise it with {LIMITS_ENV}={name}=..."
