"""``pymoo-sgr plot DESIGN.json``: re-draw a saved design (and optionally its log)."""

from __future__ import annotations

import argparse

from pymoo_sgr.cli._reach import add_reach_options, tolerances, warn_missed
from pymoo_sgr.cli._types import add_verify_option, path_arg
from pymoo_sgr.core.validation import escape


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``plot`` sub-command."""
    p = sub.add_parser("plot", help="re-draw a saved design",
                       description="Draw DESIGN (a design.json written by `pymoo-sgr "
                       "optimize`): isometric, top and side views. The image format follows the "
                       "suffix of --out (PNG, SVG, PDF).")
    p.add_argument("design", metavar="DESIGN", type=path_arg, help="design.json")
    p.add_argument("--out", "-o", type=path_arg,
                   help="image file (default: DESIGN with the suffix .png)")
    p.add_argument("--log", type=path_arg, help="also draw this convergence log (log.csv) to "
                   "<out>_convergence.<suffix> next to --out")
    p.add_argument("--html", action="store_true",
                   help="also write an interactive 3D view (.html next to --out; needs plotly; "
                   "self-contained, works offline)")
    p.add_argument("--visit-order", action="store_true",
                   help="number the targets in the order of the design's visiting plan")
    add_verify_option(p)
    add_reach_options(p)
    p.set_defaults(func=run, _parser=p)


def run(args: argparse.Namespace) -> int:
    """Draw the design; returns the exit code."""
    import matplotlib

    matplotlib.use("Agg")

    from pymoo_sgr.cli._types import image_path
    from pymoo_sgr.export import load_design
    from pymoo_sgr.plot import plot_convergence, plot_design
    from pymoo_sgr.plot.convergence import read_log
    from pymoo_sgr.plot.save import save_figure

    out = image_path(args._parser, args.out or args.design.with_suffix(".png"), "--out")
    log = None if args.log is None else read_log(args.log)  # every input read before drawing
    design = load_design(args.design, verify=args.verify)
    written = [save_figure(plot_design(design, visit_order=args.visit_order,
                                       **tolerances(args)), out)]
    if log is not None:
        conv = out.with_name(f"{out.stem}_convergence{out.suffix}")
        written.append(save_figure(plot_convergence(log), conv))
    if args.html:
        from pymoo_sgr.plot import design_html

        html = out.with_suffix(".html")
        design_html(design, html)
        written.append(html)
    print(escape("wrote " + ", ".join(str(p) for p in written)))
    warn_missed(design, args, "plot")
    return 0
