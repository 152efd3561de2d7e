"""The ``pymoo-sgr`` command line: ``optimize``, ``tasks``, ``plot``, ``tolerance``, ``study``,
``studio``.

Each sub-command lives in its own module with ``register(subparsers)``, which adds its parser
and sets ``func`` (``func(args) -> int``). Exit codes: 0 success, 1 failure, 2 usage error,
130 interrupted (Ctrl-C), 143 terminated (SIGTERM). Every message that repeats user input
is printed with its control characters escaped (no raw ANSI sequence reaches the terminal).

The modules here import the heavy parts (numpy, numba, pymoo) only inside the commands, so
that a Ctrl-C at any moment, even while they load, ends in the one-line "interrupted".
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from collections.abc import Iterator, Sequence

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.validation import escape

EXIT_OK, EXIT_FAILURE, EXIT_USAGE = 0, 1, 2
EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143


def tune_malloc() -> bool:
    """:func:`pymoo_sgr.core._malloc.tune_malloc` (imported when the command runs: ctypes)."""
    from pymoo_sgr.core._malloc import tune_malloc as tune

    return tune()


class Terminated(KeyboardInterrupt):
    """Raised in the main thread when the process gets SIGTERM (so that cleanups run)."""


class Parser(argparse.ArgumentParser):
    """argparse's parser, with user input in its error messages escaped."""

    def error(self, message: str) -> None:  # type: ignore[override]
        super().error(escape_message(message))


def escape_message(text: str) -> str:
    """``text`` with control characters escaped, line by line (line breaks kept)."""
    return "\n".join(escape(line) for line in str(text).split("\n"))


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every sub-command registered."""
    from pymoo_sgr import __version__
    from pymoo_sgr.cli import optimize, plot, studio, study, tasks, tolerance

    parser = Parser(
        prog="pymoo-sgr",
        description="Design soft growing robot manipulators (cm, degrees) with pymoo.",
    )
    parser.add_argument("--version", action="version", version=f"pymoo-sgr {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in (optimize, tasks, plot, tolerance, study, studio):
        module.register(sub)
    return parser


@contextlib.contextmanager
def _sigterm_raises() -> Iterator[None]:
    """While the command runs, SIGTERM raises :class:`Terminated` in the main thread (the
    default would end the process at once, leaving half-written staging folders)."""
    def handler(signum: int, frame: object) -> None:
        raise Terminated

    try:
        old = signal.signal(signal.SIGTERM, handler)
    except (ValueError, AttributeError):  # not the main thread, or no SIGTERM
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (also used by the console script)."""
    command = "pymoo-sgr"
    try:
        with _sigterm_raises():
            parser = build_parser()
            argv = list(sys.argv[1:] if argv is None else argv)
            args = parser.parse_args(argv)
            command = f"pymoo-sgr {args.command}"
            args.argv = argv
            tune_malloc()  # our own process: fewer page faults (see pymoo_sgr.core._malloc)
            return int(args.func(args) or 0)
    except SGRError as exc:
        print(f"{command}: error: {escape_message(str(exc))}", file=sys.stderr)
        return EXIT_FAILURE
    except BrokenPipeError:  # e.g. `pymoo-sgr tasks list | head -1`: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # Python's recipe: no second error at exit
        return EXIT_FAILURE
    except OSError as exc:  # a file or folder that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"{command}: error: {escape_message(where + str(exc.strerror or exc))}",
              file=sys.stderr)
        return EXIT_FAILURE
    except Terminated:
        print(f"{command}: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
