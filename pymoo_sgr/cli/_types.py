"""argparse value types shared by the sub-commands (errors become usage errors, exit 2)."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path

from pymoo_sgr.core.readers import is_regular_file_or_absent
from pymoo_sgr.core.validation import Problems, limit, limit_hint

#: Image formats the commands write (by the suffix of the file name).
IMAGE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
                  ".webp")


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


def _int_at_least(text: str, minimum: int, expected: str) -> int:
    v = _integer(text)
    if v < minimum:
        raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
    return v


def bounded_int(limit_name: str, expected: str = "a positive integer") -> Callable[[str], int]:
    """An argparse type: an integer >= 1 and at most the limit ``limit_name`` (see
    :data:`pymoo_sgr.core.validation.LIMITS`), read when the option is parsed."""
    def parse(text: str) -> int:
        v = _int_at_least(text, 1, expected)
        most = limit(limit_name)
        if v > most:
            raise argparse.ArgumentTypeError(
                f"expected at most {most}, got {text!r} ({limit_hint(limit_name)})")
        return v

    parse.__name__ = limit_name
    return parse


def positive_int(text: str) -> int:
    """An integer >= 1."""
    return _int_at_least(text, 1, "a positive integer")


def positive_int_or_auto(text: str) -> int | str:
    """An integer >= 1 or the word 'auto'."""
    return text if text == "auto" else positive_int(text)


def bounded_int_or_auto(limit_name: str) -> Callable[[str], int | str]:
    """An argparse type: the word 'auto' or an integer >= 1 and at most the limit
    ``limit_name`` (see :func:`bounded_int`)."""
    bounded = bounded_int(limit_name, "a positive integer or 'auto'")

    def parse(text: str) -> int | str:
        return text if text == "auto" else bounded(text)

    parse.__name__ = f"{limit_name}_or_auto"
    return parse


def non_negative_int(text: str) -> int:
    """An integer >= 0."""
    return _int_at_least(text, 0, "an integer >= 0")


def non_negative_float(text: str) -> float:
    """A finite number >= 0."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v >= 0.0):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return v


def non_negative_magnitude(magnitude: str) -> Callable[[str], float]:
    """An argparse type: a finite number >= 0 within the package's magnitude limit
    ``magnitude`` (a limit name such as ``"length"``, cm, or ``"angle"``, degrees), checked
    as the Python API checks it, so the option is named in the usage error."""
    def parse(text: str) -> float:
        v = non_negative_float(text)
        p = Problems(lambda probs: argparse.ArgumentTypeError(probs[0]), first=True)
        p.number("", v, magnitude=magnitude)
        return v

    parse.__name__ = f"non_negative_{magnitude}"
    return parse


def open_probability(text: str) -> float:
    """A probability in the open interval (0, 1)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a probability, got {text!r}") from None
    if not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"expected a probability in (0, 1), got {text!r}")
    return v


def probability_or_dynamic(text: str) -> float | str:
    """A probability in [0, 1] or the word 'dynamic'."""
    if text == "dynamic":
        return text
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a probability or 'dynamic', got {text!r}") from None
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a probability in [0, 1], got {text!r}")
    return v


def image_path(parser: argparse.ArgumentParser, path: Path, option: str) -> Path:
    """``path`` if its suffix is an image format and it is not a folder, FIFO or device
    (else a usage error). Nothing is made yet: see :func:`pymoo_sgr.plot.save.save_figure`."""
    if path.suffix.lower() not in IMAGE_SUFFIXES:
        parser.error(f"{option} {path}: unknown image format {path.suffix or '(no suffix)'!r}; "
                     f"use one of {', '.join(IMAGE_SUFFIXES)}")
    if path.exists() and path.is_dir():
        parser.error(f"{option} {path}: is a folder, expected an image file name")
    if not is_regular_file_or_absent(path):
        parser.error(f"{option} {path}: exists and is not a regular file")
    return path


def add_verify_option(p: argparse.ArgumentParser) -> None:
    """``--verify`` (the default) / ``--no-verify`` for a command that reads a design file."""
    p.add_argument("--verify", action=argparse.BooleanOptionalAction, default=True,
                   help="evaluate x again and refuse the file if any stored number differs "
                   "(the default); --no-verify skips that check: the stored objectives, "
                   "constraints and configurations are then used as they are, even if "
                   "edited by hand")


def path_arg(text: str) -> Path:
    """A file or folder name: not empty (``Path("")`` would be the working directory)."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expected a file or folder name, got {text!r}")
    return Path(text)
