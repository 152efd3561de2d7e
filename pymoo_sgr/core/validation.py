"""One validation mechanism for every input: field-path problems, typed checks, limits.

Every reader of user input (task files and :class:`~pymoo_sgr.task.Task` objects, the
obstacle builders, design files, study manifests and run records, the problem's options
and the command line) checks its values with :class:`Problems`, so that a bad value
always gets the same kind of message: ``"<field path>: <what is wrong>"``, e.g.
``targets[1].position: expected 3 finite numbers, got [1, nan, 2]``.

A :class:`Problems` either collects every problem and raises them together
(:meth:`Problems.raise_if_any`, as the task schema does), or raises at the first one
(``first=True``, as the design file reader does); either way the exception class is the
caller's (an :class:`~pymoo_sgr.core.errors.SGRError` subclass).

The checks compare sizes and magnitudes with the limits of :mod:`pymoo_sgr.core.limits`
(re-exported here), so a mistyped or hostile input never allocates gigabytes or runs for
hours; ``PYMOO_SGR_LIMITS`` raises them (see ``docs/task_files.md``).

This module sits at the bottom of the package: it imports only :mod:`pymoo_sgr.core.errors`
and :mod:`pymoo_sgr.core.limits`.
"""

from __future__ import annotations

import difflib
import math
import numbers
import reprlib
import unicodedata
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from .errors import TaskError
from .limits import LIMITS, LIMITS_ENV, MAX_ANGLE, Limit, limit, limit_hint

__all__ = [  # the limits are pymoo_sgr.core.limits', re-exported with the checks that use them
    "LIMITS",
    "LIMITS_ENV",
    "MAX_ANGLE",
    "MISSING",
    "Limit",
    "Problems",
    "as_list",
    "escape",
    "is_integer",
    "is_real",
    "join",
    "limit",
    "limit_hint",
    "show",
]

#: Stands for a missing key (already reported), so value checks stay quiet about it.
MISSING: Any = object()

# ----------------------------------------------------------------------------- showing

class _Repr(reprlib.Repr):
    """A short repr that survives huge integers and deep nesting."""

    def __init__(self) -> None:
        super().__init__()
        self.maxlevel, self.maxlist, self.maxtuple, self.maxdict = 4, 8, 8, 6
        self.maxstring, self.maxother, self.maxlong = 60, 60, 40

    def repr_int(self, x: int, level: int) -> str:
        if x.bit_length() > 128:
            return f"<an integer of about {int(x.bit_length() * 0.30103) + 1} digits>"
        return repr(x)

    def repr_str(self, x: str, level: int) -> str:
        return escape(super().repr_str(x, level))


_REPR = _Repr()


def escape(text: str) -> str:
    """``text`` with control characters (ANSI escapes, ...) and lone surrogates written as
    ``\\x..`` / ``\\u....`` escapes, so that no input reaches a terminal raw."""
    if text.isprintable():
        return text
    out = []
    for c in text:
        if c.isprintable() or c == " ":
            out.append(c)
        elif 0xD800 <= ord(c) <= 0xDFFF or unicodedata.category(c) in ("Cc", "Cf", "Cs",
                                                                        "Co", "Cn", "Zl",
                                                                        "Zp"):
            out.append(c.encode("unicode_escape", "backslashreplace").decode("ascii")
                       if ord(c) < 0x10000 else f"\\U{ord(c):08x}")
        else:
            out.append(c)
    return "".join(out)


def show(v: object) -> str:
    """A short, escaped repr of a user value for messages (at most 80 characters)."""
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        try:
            v = v.tolist()  # numpy arrays and scalars
        except Exception:  # noqa: BLE001 - show the object as it is
            pass
    try:
        s = _REPR.repr(v)
    except Exception:  # noqa: BLE001 - a value whose repr fails
        s = f"<{type(v).__name__}>"
    s = escape(s)
    return s if len(s) <= 80 else s[:77] + "..."


def join(path: str, key: object) -> str:
    """``path.key`` (or ``key`` at the top level)."""
    return f"{path}.{key}" if path else str(key)


# ----------------------------------------------------------------------------- predicates

def is_real(v: object) -> bool:
    """A real number that is not a bool (ints of any size, floats, numpy scalars)."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _finite(v: object) -> bool:
    """A finite real (a huge int is finite, but not representable: see :func:`_fits`)."""
    if isinstance(v, numbers.Integral):
        return True
    try:
        return math.isfinite(v)  # type: ignore[arg-type]
    except (OverflowError, TypeError, ValueError):
        return False


def _fits(v: object) -> bool:
    """A finite real that converts to a finite float."""
    try:
        return math.isfinite(float(v))  # type: ignore[arg-type]
    except (OverflowError, TypeError, ValueError):
        return False


def is_integer(v: object, *, integral_float: bool = False) -> bool:
    """An integer (not a bool); with ``integral_float`` also a float such as 20.0."""
    if isinstance(v, bool):
        return False
    if isinstance(v, numbers.Integral):
        return True
    return integral_float and is_real(v) and _fits(v) and float(v).is_integer()  # type: ignore


def as_list(v: object) -> list | None:
    """v as a list if it is a sequence-like of items (not a str, bytes or mapping)."""
    if isinstance(v, (str, bytes, bytearray, Mapping)):
        return None
    if not hasattr(v, "__iter__") or hasattr(v, "read"):  # no sets' siblings: files
        return None
    if isinstance(v, (set, frozenset)):
        return None
    try:
        return list(v)  # type: ignore[call-overload]
    except (TypeError, ValueError):
        return None


# ----------------------------------------------------------------------------- Problems

class Problems:
    """Collects ``"<path>: <message>"`` problems and checks values into clean Python values.

    Each check returns the normalised value (a float, an int, a tuple of floats, ...), or
    None after recording the problem. A value of :data:`MISSING` (a missing key, already
    reported) is passed over silently.

    Args:
        error: builds the exception from the list of problems (default
            :class:`~pymoo_sgr.core.errors.TaskError`).
        first: raise at the first problem instead of collecting them.
    """

    def __init__(self, error: Callable[[list[str]], Exception] = TaskError, *,
                 first: bool = False) -> None:
        self.items: list[str] = []
        self.error = error
        self.first = first

    def __len__(self) -> int:
        return len(self.items)

    def add(self, path: str, msg: str) -> None:
        """Record a problem (and raise it at once with ``first=True``)."""
        self.items.append(f"{path}: {msg}" if path else msg)
        if self.first:
            raise self.error(list(self.items))

    def extend(self, problems: Iterable[str]) -> None:
        for prob in problems:
            path, _, msg = prob.partition(": ")
            self.add(path, msg)

    def raise_if_any(self) -> None:
        if self.items:
            raise self.error(list(self.items))

    # --- limits --------------------------------------------------------------------
    def count(self, path: str, n: int, name: str, what: str | None = None) -> bool:
        """True if ``n`` items are within limit ``name``; else record why."""
        lim = limit(name)
        if n <= lim:
            return True
        self.add(path, f"has {n} {what or LIMITS[name].unit}, more than {lim} "
                       f"({limit_hint(name)})")
        return False

    # --- scalars -------------------------------------------------------------------
    def number(self, path: str, v: object, *, positive: bool = False,
               minimum: float | None = None, maximum: float | None = None,
               magnitude: str | float | None = None, what: str | None = None
               ) -> float | None:
        """A finite number as float; ``positive`` (> 0), ``minimum``/``maximum``
        (inclusive), ``magnitude``: a limit name (or ``"angle"``: :data:`MAX_ANGLE` deg, or
        a number) bounding ``abs(v)``."""
        if v is MISSING:
            return None
        if not (is_real(v) and _finite(v)) or (positive and not v > 0):  # type: ignore
            kind = what or ("a positive number" if positive else "a finite number")
            self.add(path, f"expected {kind}, got {show(v)}")
            return None
        lo_ok = minimum is None or v >= minimum  # type: ignore[operator]
        hi_ok = maximum is None or v <= maximum  # type: ignore[operator]
        if not (lo_ok and hi_ok):
            self.add(path, f"expected {_range(minimum, maximum)}, got {show(v)}")
            return None
        if not self._magnitude_ok(path, [v], magnitude):
            return None
        return float(v)  # type: ignore[arg-type]

    def _magnitude_ok(self, path: str, values: list, magnitude: str | float | None) -> bool:
        if magnitude is None and all(_fits(a) for a in values):
            return True
        if magnitude is None:
            bound, unit, hint = math.inf, "", ""
        elif magnitude == "angle":
            bound, unit, hint = MAX_ANGLE, "deg", ""
        elif isinstance(magnitude, str):
            bound, unit = limit(magnitude), LIMITS[magnitude].unit
            hint = f" ({limit_hint(magnitude)})"
        else:
            bound, unit, hint = float(magnitude), "", ""
        big = next((a for a in values if not _fits(a) or abs(a) > bound), None)
        if big is None:
            return True
        if not _fits(big):
            self.add(path, f"{show(big)} is too large to be a number of this package")
        else:
            self.add(path, f"{show(big)} is larger in magnitude than {bound:g}"
                           f"{' ' + unit if unit else ''}{hint}")
        return False

    def integer(self, path: str, v: object, minimum: int | None = None,
                maximum: int | str | None = None, *, integral_float: bool = False
                ) -> int | None:
        """An integer (not a bool) in [minimum, maximum]; ``maximum`` may be a limit
        name; ``integral_float`` also accepts a float such as 20.0."""
        if v is MISSING:
            return None
        bound = limit(maximum) if isinstance(maximum, str) else maximum
        if is_integer(v, integral_float=integral_float):
            iv = int(v)  # type: ignore[call-overload]
            if (minimum is None or iv >= minimum) and (bound is None or iv <= bound):
                return iv
            if minimum is None or iv >= minimum:  # above the maximum
                hint = f" ({limit_hint(maximum)})" if isinstance(maximum, str) else ""
                self.add(path, f"expected an integer <= {bound}{hint}, got {show(v)}")
                return None
        want = "an integer" if minimum is None else f"an integer >= {minimum}"
        self.add(path, f"expected {want}, got {show(v)}")
        return None

    def boolean(self, path: str, v: object) -> bool | None:
        """True or False exactly (``"no"``, 0 and 1 are not booleans)."""
        if v is MISSING:
            return None
        if isinstance(v, bool):
            return v
        if type(v).__module__ == "numpy" and type(v).__name__ in ("bool", "bool_"):
            return bool(v)  # numpy's bool
        self.add(path, f"expected true or false, got {show(v)}")
        return None

    def string(self, path: str, v: object) -> str | None:
        """A str that a UTF-8 file can hold (no lone surrogates), at most the ``text``
        limit long. Control characters are allowed (they round-trip through the files);
        :func:`escape` them wherever they are shown."""
        if v is MISSING:
            return None
        if not isinstance(v, str):
            self.add(path, f"expected a string, got {show(v)}")
            return None
        if not self.count(path, len(v), "text", "characters"):
            return None
        try:
            v.encode("utf-8")
        except UnicodeEncodeError as exc:
            self.add(path, f"contains a lone surrogate {escape(v[exc.start])} at position "
                           f"{exc.start}, which no UTF-8 file can hold")
            return None
        return v

    def choice(self, path: str, v: object, choices: Iterable[Any]) -> Any:
        """One of ``choices`` (compared with ==, types included: 1 is not True)."""
        options = list(choices)
        if v is MISSING:
            return None
        if any(type(v) is type(c) and v == c for c in options):
            return v
        close = difflib.get_close_matches(v, [c for c in options if isinstance(c, str)],
                                          n=1) if isinstance(v, str) else []
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        self.add(path, f"expected one of {', '.join(map(repr, options))}, got {show(v)}"
                       + hint)
        return None

    # --- containers ----------------------------------------------------------------
    def vector(self, path: str, v: object, n: int, *,
               magnitude: str | float | None = None) -> tuple[float, ...] | None:
        """n finite numbers as a tuple of floats; ``magnitude`` as for :meth:`number`."""
        if v is MISSING:
            return None
        vals = as_list(v)
        if vals is not None and len(vals) == n and all(is_real(a) and _finite(a)
                                                        for a in vals):
            if not self._magnitude_ok(path, vals, magnitude):
                return None
            return tuple(float(a) for a in vals)
        self.add(path, f"expected {n} finite numbers, got {show(v)}")
        return None

    def entries(self, path: str, v: object, what: str, *, limit_name: str | None = None,
              non_empty: bool = False) -> list | None:
        """A list (any sequence but a str or mapping) of at most limit ``limit_name``
        entries; ``what`` names the entries in the message."""
        if v is MISSING:
            return None
        vals = as_list(v)
        if vals is None:
            self.add(path, f"expected a list of {what}, got {show(v)}")
            return None
        if non_empty and not vals:
            self.add(path, f"expected a non-empty list of {what}, got []")
            return None
        if limit_name is not None and not self.count(path, len(vals), limit_name, what):
            return None
        return vals

    def mapping(self, path: str, v: object, what: str = "a mapping") -> Mapping | None:
        """A mapping (dict)."""
        if v is MISSING:
            return None
        if isinstance(v, Mapping):
            return v
        self.add(path, f"expected {what}, got {show(v)}")
        return None

    def keys(self, path: str, d: object, required: tuple[str, ...],
             optional: tuple[str, ...] = (), *, top: str = "task") -> bool:
        """Check that d is a mapping with every required key and no unknown one (with a
        "did you mean" hint); ``top`` names the mapping when ``path`` is empty."""
        if not isinstance(d, Mapping):
            self.add(path or top, f"expected a mapping, got {show(d)}")
            return False
        known = required + optional
        for k in d:
            if k not in known:
                close = difflib.get_close_matches(str(k), known, n=1)
                hint = (f" (did you mean {close[0]!r}?)" if close
                        else f" (expected one of {known})")
                name = str(k) if str(k) and str(k) == str(k).strip() else repr(k)
                self.add(join(path, escape(name)), "unknown key" + hint)
        for k in required:
            if k not in d:
                self.add(join(path, k), "missing required key")
        return True


def _range(minimum: float | None, maximum: float | None) -> str:
    if minimum is not None and maximum is not None:
        return f"a number in [{minimum:g}, {maximum:g}]"
    if minimum is not None:
        return f"a number >= {minimum:g}"
    return f"a number <= {maximum:g}"
