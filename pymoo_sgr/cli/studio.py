"""``pymoo-sgr studio``: the studio, a local web page to edit a task, run it and take the
design's files (see the docs' page "The studio")."""

from __future__ import annotations

import argparse
from pathlib import Path

from pymoo_sgr.cli._types import non_negative_int


def port(text: str) -> int:
    """An argparse type: a TCP port, 0..65535 (0: any free port)."""
    v = non_negative_int(text)
    if v > 65535:
        raise argparse.ArgumentTypeError(f"expected a port in 0..65535, got {text!r}")
    return v


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``studio`` sub-command."""
    p = sub.add_parser(
        "studio", help="a local web page to edit a task, run it and take the design's files",
        description="Start the studio: a web page, served on this computer, to edit a task "
        "(robot, home base, targets, obstacles; every problem shown beside its field), run "
        "the search or a paper setting on it (progress bar, cancel), look at the design (3D "
        "view, top and side views, objectives, per-target table, visiting plan, tolerance) "
        "and download its files, the same that `pymoo-sgr optimize` writes. It prints its "
        "address and opens the browser; it works without internet. Ctrl-C stops it.",
    )
    p.add_argument("--port", type=port, default=8050,
                   help="port to serve on (default 8050; 0: any free port)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to serve on (default 127.0.0.1: this computer only)")
    p.add_argument("--no-browser", action="store_true", help="do not open the browser")
    p.add_argument("--out", type=Path, default=Path("studio"), metavar="DIR",
                   help="folder the studio writes into: one folder per run, saved tasks "
                   "(default ./studio)")
    p.set_defaults(func=run, _parser=p)


def run(args: argparse.Namespace) -> int:
    from pymoo_sgr.studio import serve

    if args.out.exists() and not args.out.is_dir():
        args._parser.error(f"--out {args.out}: exists and is not a folder")
    serve(args.out, host=args.host, port=args.port, browser=not args.no_browser)
    return 0
