"""The ranges of the simple numeric options of the algorithms and of SGRProblem, and the
algorithms' option check: one home for both.

Each algorithm's constructor calls :func:`check_options` with its simple options before
anything is built, SGRProblem checks its options against the same :data:`RANGES`, and
the command line's help and errors read them too, so a bad value is one error naming the
option wherever it comes from (``GA(alpha=1e308)``, ``--alpha 1e308``, a study setting,
a design file): not infinite offspring a generation later. ``elitist="no"`` is an error,
not True. This module imports only :mod:`pymoo_sgr.core.validation` and the errors.
"""

from __future__ import annotations

from typing import Any

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.validation import Problems, is_real, show

__all__ = ["RANGES", "AlgorithmSettingsError", "check_choice", "check_options", "range_text"]


class AlgorithmSettingsError(SGRError, ValueError):
    """A bad algorithm option (the message names it)."""


#: The numeric options: name -> (minimum, maximum, minimum excluded). The paper's values
#: lie well inside (α up to 0.5, ω up to 1, c1 and c2 up to 5, F up to 1, CR = 1; R = 100,
#: sweep_step = 3°, round_decimals = 3). A sweep step below 0.01° would take hours, more
#: than 15 decimals are beyond a double's precision.
RANGES: dict[str, tuple[float, float, bool]] = {
    "R": (0.0, 1e12, False), "sweep_step": (0.01, 90.0, False), "round_decimals": (0, 15, False),
    "alpha": (0.0, 10.0, False), "w": (0.0, 10.0, False), "c1": (0.0, 10.0, False),
    "c2": (0.0, 10.0, False), "F": (0.0, 2.0, True), "CR": (0.0, 1.0, False),
    "max_velocity_rate": (0.0, 10.0, True), "K": (0.0, 2.0, False),
    "prob_mut": (0.0, 1.0, False),  # when a number ("dynamic" and schedules: the operator)
}
#: The options that must be True or False.
FLAGS = ("elitist", "adaptive")


def check_choice(name: str, value: Any, choices: Any) -> str:
    """``value`` if it is one of the strings ``choices``; else an AlgorithmSettingsError
    naming the option, e.g. ``centre: expected one of 'best', 'mass', got 'x'``."""
    if isinstance(value, str) and value in tuple(choices):
        return value
    raise AlgorithmSettingsError(f"{name}: expected one of "
                                 f"{', '.join(repr(c) for c in choices)}, got {show(value)}")


def range_text(name: str) -> str:
    """``[0, 10]`` or ``(0, 2]``: the allowed interval of option ``name``."""
    lo, hi, open_lo = RANGES[name]
    return f"{'(' if open_lo else '['}{lo:g}, {hi:g}]"


def check_options(**options: Any) -> None:
    """Check the given options (``pop_size``, :data:`FLAGS`, :data:`RANGES`); None values
    of the numeric options mean "not given".

    Raises:
        AlgorithmSettingsError: naming the first bad option, e.g. ``alpha: expected a
            number in [0, 10], got 1e+308``.
    """
    p = Problems(lambda probs: AlgorithmSettingsError(probs[0]), first=True)
    for name, v in options.items():
        if name == "pop_size":
            p.integer(name, v, 1, "pop_size")
        elif name == "n_offsprings":
            if v is not None:
                p.integer(name, v, 1, "pop_size")
        elif name in FLAGS:
            p.boolean(name, v)
        elif name == "prob_mut" and not (isinstance(v, bool) or is_real(v)):
            continue
        elif name in RANGES and v is not None:
            lo, hi, open_lo = RANGES[name]
            want = f"a number in {range_text(name)}"
            got = p.number(name, v, what=want)
            if got is not None and not ((got > lo if open_lo else got >= lo) and got <= hi):
                p.add(name, f"expected {want}, got {show(v)}")
