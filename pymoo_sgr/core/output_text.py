"""User text (a task's name, a setting's name, ...) in the files the package writes.

A task file may name its task anything a UTF-8 file can hold: ``ok,=1+1``, a newline, a
control character, 100 000 characters. Written raw, such a name turns into a formula when
a spreadsheet opens a CSV file, breaks a CSV row, makes an SVG file invalid XML, or makes
a figure's title enormous. Every writer passes user text through one of these functions:

* :func:`csv_cell` / :func:`csv_comment`: CSV cells and the ``#`` comment lines above a
  table (the usual CSV-injection rule: text starting with ``=``, ``+``, ``-``, ``@``, a
  tab or a carriage return gets a leading apostrophe; control characters are written as
  visible ``\\x..`` escapes, so no cell or row breaks; quoting is the csv module's);
* :func:`xml_text`: SVG text (XML-illegal characters written as visible escapes, then
  ``& < > " '`` escaped);
* :func:`html_text`: text shown by an HTML page (plotly titles);
* :func:`shown`: a name as shown in a caption or title: control characters escaped and
  at most :data:`SHOWN_CHARS` characters (the whole name stays in the design file).

This module sits at the bottom of the package (it imports only :mod:`pymoo_sgr.core.validation`).
"""

from __future__ import annotations

from typing import Any
from xml.sax.saxutils import escape as _xml_escape

from .validation import escape

__all__ = ["CSV_TRIGGERS", "SHOWN_CHARS", "csv_cell", "csv_comment", "html_text", "shown",
           "xml_text"]

#: The first characters that make a spreadsheet read a cell as a formula.
CSV_TRIGGERS = ("=", "+", "-", "@", "\t", "\r")
#: The longest name shown in a caption or title; a longer one ends in "…".
SHOWN_CHARS = 120


def _visible(text: str) -> str:
    """``text`` with every control character (newlines, tabs, bidi overrides, ...) as a
    visible escape (:func:`pymoo_sgr.core.validation.escape`, as on the terminal)."""
    return escape(text)


def shown(text: str, limit: int = SHOWN_CHARS) -> str:
    """``text`` as shown in a caption, a title or a message: control characters escaped,
    at most ``limit`` characters (a longer one cut, ending in "…")."""
    text = text[: limit * 8]  # escaping grows a string at most 10-fold; cut long ones early
    out = _visible(text)
    return out if len(out) <= limit else out[: limit - 1] + "…"


def csv_cell(value: Any) -> Any:
    """A value as a CSV cell: a string is made safe (see the module docstring), anything
    else (a number, None, a bool) is returned as it is."""
    if not isinstance(value, str):
        return value
    out = _visible(value)
    return "'" + out if out.startswith(CSV_TRIGGERS) else out


def csv_comment(line: str) -> str:
    """One ``#`` comment line above a CSV table, safe for a spreadsheet (which reads it as
    cells split at commas): control characters escaped, every cell after a comma that
    would start a formula or a quoted cell gets a leading apostrophe."""
    cells = _visible(line).split(",")
    for k in range(1, len(cells)):
        body = cells[k].lstrip(" ")
        if body.startswith((*CSV_TRIGGERS, '"')):
            cells[k] = cells[k][: len(cells[k]) - len(body)] + "'" + body
    return ",".join(cells)


def xml_text(text: str) -> str:
    """``text`` as the content (or an attribute value) of an SVG/XML element: control
    characters (all those XML 1.0 cannot hold among them) written as visible escapes,
    ``& < > " '`` escaped."""
    return _xml_escape(_visible(text), {'"': "&quot;", "'": "&apos;"})


def html_text(text: str) -> str:
    """``text`` shown literally by an HTML page (plotly renders a subset of HTML in its
    titles and labels): control characters escaped, ``& < >`` as entities."""
    return _xml_escape(_visible(text))
