"""The ``pymoo-sgr`` command line: ``optimize``, ``tasks``, ``plot``, ``tolerance``, ``study``.

Each sub-command lives in its own module with ``register(subparsers)``, which adds its parser
and sets ``func`` (``func(args) -> int``). Exit codes: 0 success, 1 failure, 2 usage error.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from pymoo_sgr._malloc import tune_malloc
from pymoo_sgr.errors import SGRError

EXIT_OK, EXIT_FAILURE, EXIT_USAGE = 0, 1, 2


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every sub-command registered."""
    from pymoo_sgr import __version__
    from pymoo_sgr.cli import optimize, plot, study, tasks, tolerance

    parser = argparse.ArgumentParser(
        prog="pymoo-sgr",
        description="Design soft growing robot manipulators (cm, degrees) with pymoo.",
    )
    parser.add_argument("--version", action="version", version=f"pymoo-sgr {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in (optimize, tasks, plot, tolerance, study):
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (also used by the console script)."""
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)
    args.argv = argv
    tune_malloc()  # our own process: fewer page faults (see pymoo_sgr._malloc)
    try:
        return int(args.func(args) or 0)
    except SGRError as exc:
        print(f"pymoo-sgr {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except BrokenPipeError:  # e.g. `pymoo-sgr tasks list | head -1`: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # Python's recipe: no second error at exit
        return EXIT_FAILURE
    except OSError as exc:  # a file or folder that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"pymoo-sgr {args.command}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print(f"pymoo-sgr {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
