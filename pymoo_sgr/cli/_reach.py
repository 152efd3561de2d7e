"""The missed-target tolerances of the commands that summarise a design (optimize, plot,
tolerance): ``--reach-tol CM`` and ``--approach-tol DEG``, and the warning on stderr."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from pymoo_sgr.cli._types import non_negative_magnitude
from pymoo_sgr.core.validation import escape
from pymoo_sgr.design import APPROACH_TOL_DEG, REACH_TOL_CM


def add_reach_options(p: argparse.ArgumentParser) -> None:
    """Add ``--reach-tol`` and ``--approach-tol`` to ``p``."""
    p.add_argument("--reach-tol", type=non_negative_magnitude("length"), default=REACH_TOL_CM,
                   metavar="CM", dest="reach_tol",
                   help="warn about a target whose tip ends more than CM cm from it "
                   f"(default {REACH_TOL_CM:g})")
    p.add_argument("--approach-tol", type=non_negative_magnitude("angle"),
                   default=APPROACH_TOL_DEG, metavar="DEG", dest="approach_tol",
                   help="warn about a target whose last link arrives more than DEG degrees "
                   f"off the approach asked for (default {APPROACH_TOL_DEG:g})")


def tolerances(args: argparse.Namespace) -> dict[str, float]:
    """The tolerances as keyword arguments of ``Design.summary`` / ``missed_targets``."""
    return {"reach_tol": args.reach_tol, "approach_tol": args.approach_tol}


def warn_missed(design: Any, args: argparse.Namespace, command: str) -> None:
    """One warning line on stderr naming every target the design misses (if any)."""
    missed = design.missed_targets(**tolerances(args))
    if missed:
        print(escape(f"pymoo-sgr {command}: warning: {len(missed)} target"
                     f"{'s' if len(missed) != 1 else ''} missed: " + "; ".join(missed)),
              file=sys.stderr)
