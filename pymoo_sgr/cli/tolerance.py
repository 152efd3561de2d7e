"""``pymoo-sgr tolerance DESIGN.json``: how a design fares when built with random errors."""

from __future__ import annotations

import argparse

from pymoo_sgr.cli._reach import add_reach_options, warn_missed
from pymoo_sgr.cli._types import (
    add_verify_option,
    bounded_int,
    non_negative_int,
    non_negative_magnitude,
    path_arg,
)
from pymoo_sgr.robustness import (
    DEFAULT_SAMPLES,
    DEFAULT_SEED,
    DEFAULT_SIGMA_ANGLE,
    DEFAULT_SIGMA_LENGTH,
    DEFAULT_TAU,
)
from pymoo_sgr.validation import escape

#: How the pictures of ``tolerance`` end (before the suffix): the files it may replace.
TOLERANCE_SUFFIX = "_tolerance"


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``tolerance`` sub-command."""
    p = sub.add_parser(
        "tolerance", help="how a saved design fares when cut and steered imprecisely",
        description="Build DESIGN (a design.json) many times with random errors: every "
        "link's length off by N(0, σ_L) (cut once, shared by all configurations), every "
        "steered joint angle off by N(0, σ_θ) (per configuration, joint and axis). Prints per "
        "target the IK median and 95th percentile, the probability that every target is "
        "within τ and that no configuration collides, and draws the IK histograms.")
    p.add_argument("design", metavar="DESIGN", type=path_arg, help="design.json")
    p.add_argument("--samples", type=bounded_int("samples"), default=DEFAULT_SAMPLES, metavar="S",
                   help=f"robots to draw (default {DEFAULT_SAMPLES})")
    p.add_argument("--sigma-length", type=non_negative_magnitude("length"),
                   default=DEFAULT_SIGMA_LENGTH, metavar="CM",
                   help="standard deviation of each link's length in cm "
                   f"(default {DEFAULT_SIGMA_LENGTH})")
    p.add_argument("--sigma-angle", type=non_negative_magnitude("angle"),
                   default=DEFAULT_SIGMA_ANGLE, metavar="DEG",
                   help="standard deviation of each joint angle in degrees, "
                   f"per axis (default {DEFAULT_SIGMA_ANGLE})")
    p.add_argument("--tau", type=non_negative_magnitude("length"), default=DEFAULT_TAU,
                   metavar="CM", help=f"IK in cm a target must be within (default {DEFAULT_TAU})")
    p.add_argument("--seed", type=non_negative_int, default=DEFAULT_SEED,
                   help=f"random seed, an integer >= 0 (default {DEFAULT_SEED})")
    p.add_argument("--out", "-o", type=path_arg, metavar="IMAGE",
                   help="histogram image, PNG, SVG or PDF by the suffix (default: "
                   "<DESIGN>_tolerance.png next to DESIGN)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an existing IMAGE that is not a tolerance picture (its "
                   "name does not end in _tolerance.<suffix>), e.g. the design's own "
                   "design.png; without it the command refuses")
    add_verify_option(p)
    add_reach_options(p)
    p.set_defaults(func=run, _parser=p)


def run(args: argparse.Namespace) -> int:
    """Run the analysis, print it and draw the histograms; returns the exit code."""
    from pymoo_sgr.cli._types import image_path
    from pymoo_sgr.export import load_design
    from pymoo_sgr.plot import plot_tolerance
    from pymoo_sgr.plot.save import save_figure
    from pymoo_sgr.robustness import tolerance

    default = args.design.with_name(f"{args.design.stem}{TOLERANCE_SUFFIX}.png")
    out = image_path(args._parser, args.out or default, "--out")
    if out.exists() and not out.stem.endswith(TOLERANCE_SUFFIX) and not args.overwrite:
        args._parser.error(f"--out {out}: exists and is not a tolerance picture (its name "
                           f"does not end in {TOLERANCE_SUFFIX}{out.suffix}); choose another "
                           "name or pass --overwrite")
    design = load_design(args.design, verify=args.verify)
    result = tolerance(design, samples=args.samples, sigma_length=args.sigma_length,
                       sigma_angle=args.sigma_angle, tau=args.tau, seed=args.seed)
    print(result.summary())
    warn_missed(design, args, "tolerance")
    save_figure(plot_tolerance(result), out, tight=False)
    print(escape(f"wrote {out}"))
    return 0
