"""``pymoo-sgr tolerance DESIGN.json``: how a design fares when built with random errors."""

from __future__ import annotations

import argparse

from pymoo_sgr.advice import DEFAULT_P
from pymoo_sgr.cli._reach import add_reach_options, warn_missed
from pymoo_sgr.cli._types import (
    add_verify_option,
    bounded_int,
    non_negative_int,
    non_negative_magnitude,
    open_probability,
    path_arg,
)
from pymoo_sgr.core.validation import escape
from pymoo_sgr.robustness import (
    DEFAULT_SAMPLES,
    DEFAULT_SEED,
    DEFAULT_SIGMA_ANGLE,
    DEFAULT_SIGMA_LENGTH,
    DEFAULT_TAU,
)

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
        "within τ and that no configuration collides, and draws the IK histograms. Then "
        "what to do: per target what its collisions hit and the joint and link its IK is "
        "most sensitive to, and how precisely to cut and steer to keep P(no collision) "
        "above --p-no-collision. σ_L and σ_θ default to the task's fabrication, else "
        f"{DEFAULT_SIGMA_LENGTH} cm and {DEFAULT_SIGMA_ANGLE} deg.")
    p.add_argument("design", metavar="DESIGN", type=path_arg, help="design.json")
    p.add_argument("--samples", type=bounded_int("samples"), default=DEFAULT_SAMPLES, metavar="S",
                   help=f"robots to draw (default {DEFAULT_SAMPLES})")
    p.add_argument("--sigma-length", type=non_negative_magnitude("length"), metavar="CM",
                   help="standard deviation of each link's length in cm "
                   f"(default: the task's fabrication, else {DEFAULT_SIGMA_LENGTH})")
    p.add_argument("--sigma-angle", type=non_negative_magnitude("angle"), metavar="DEG",
                   help="standard deviation of each joint angle in degrees, "
                   f"per axis (default: the task's fabrication, else {DEFAULT_SIGMA_ANGLE})")
    p.add_argument("--tau", type=non_negative_magnitude("length"), default=DEFAULT_TAU,
                   metavar="CM", help=f"IK in cm a target must be within (default {DEFAULT_TAU})")
    p.add_argument("--p-no-collision", type=open_probability, default=DEFAULT_P, metavar="P",
                   help="the probability of no collision the advice keeps "
                   f"(default {DEFAULT_P})")
    p.add_argument("--no-advice", action="store_true",
                   help="print the analysis only (the advice takes a few seconds more)")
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
    from pymoo_sgr.advice import advise
    from pymoo_sgr.task import Fabrication

    design = load_design(args.design, verify=args.verify)
    fab = design.task.fabrication or Fabrication()
    sl = fab.sigma_length if args.sigma_length is None else args.sigma_length
    sa = fab.sigma_angle if args.sigma_angle is None else args.sigma_angle
    result = tolerance(design, samples=args.samples, sigma_length=sl, sigma_angle=sa,
                       tau=args.tau, seed=args.seed)
    print(result.summary())
    warn_missed(design, args, "tolerance")
    if not args.no_advice:
        print(advise(design, result, p=args.p_no_collision).summary())
    save_figure(plot_tolerance(result), out, tight=False)
    print(escape(f"wrote {out}"))
    return 0
