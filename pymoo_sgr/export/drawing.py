"""The drawing: the robot's flat body to cut, to scale, as an SVG file a builder prints."""

from __future__ import annotations

import math
import os
from pathlib import Path

from pymoo_sgr._atomic import write_text_atomic
from pymoo_sgr.design import Design
from pymoo_sgr.errors import SGRError
from pymoo_sgr.output_text import shown, xml_text

_INK, _RED, _GREY = "#000000", "#c00000", "#707070"


class DrawingError(SGRError, ValueError):
    """A bad argument to the drawing (scale, strip width)."""


def _positive(name: str, v: float) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v <= 0:
        raise DrawingError(f"{name}: expected a positive number, got {v!r}")
    return float(v)


def drawing_svg(design: Design, *, scale: float = 1.0, strip_width_cm: float = 5.0) -> str:
    """The SVG text of the body to cut: the links to manufacture laid flat end to end
    from the home base, every joint marked and numbered (J1 at the base), its distance
    from the base dimensioned, each link's length written on it, and where the body ends
    for each target (T k: everted length). ``scale`` is paper cm per body cm (1 = 1:1,
    0.1 = 1:10): the file's width and height are in cm, so printing at 100 % gives the
    stated scale; a 10 cm bar checks it. The strip's width (``strip_width_cm``) is not
    part of the design. An infeasible design is flagged in red.
    """
    s = _positive("scale", scale)
    width = _positive("strip_width_cm", strip_width_cm)
    u = 1.0 / s  # one paper cm in body cm (the drawing's units)
    lengths = design.used_link_lengths
    dist = design.joint_distances[: len(lengths)]
    total = float(lengths.sum())
    x0 = 2.0 * u
    font = 0.42 * u
    y_title = 1.0 * u
    n_notes = 3 + (0 if design.feasible else 1 + len(design.violations))
    y_marks = y_title + (n_notes + 1.5) * 0.7 * u
    y_marks += 0.4 * u * min(len(design.configurations) - 1, 3)  # room for stacked labels
    y_body = y_marks + 1.6 * u
    y_dims = y_body + width + 1.4 * u
    row = 0.75 * u
    y_bar = y_dims + len(lengths) * row + 1.2 * u
    W = x0 + total + 4.0 * u
    H = y_bar + 1.5 * u

    out: list[str] = []

    def text(x: float, y: float, t: str, *, size: float = font, anchor: str = "start",
             color: str = _INK, weight: str = "normal") -> None:
        out.append(f'<text x="{x:.3f}" y="{y:.3f}" font-size="{size:.3f}" '
                   f'text-anchor="{anchor}" fill="{color}" font-weight="{weight}">'
                   f"{xml_text(t)}</text>")

    def line(xa: float, ya: float, xb: float, yb: float, *, color: str = _INK,
             w: float = 0.03 * u, dash: str | None = None) -> None:
        d = f' stroke-dasharray="{dash}"' if dash else ""
        out.append(f'<line x1="{xa:.3f}" y1="{ya:.3f}" x2="{xb:.3f}" y2="{yb:.3f}" '
                   f'stroke="{color}" stroke-width="{w:.3f}"{d}/>')

    ratio = f"1:{1 / s:g}" if s <= 1 else f"{s:g}:1"
    notes = [f"Body to cut for {shown(design.task.name)}: {len(lengths)} links, {total:.2f} cm "
             f"from the home base (J1) to the end.",
             f"Scale {ratio}: print at 100 % (the bar below is 10 cm of body). Lengths in "
             "cm along the body's centre line; the strip's width is not from the design.",
             "Joint angles for each target: build_sheet.csv. T k: where the body ends when "
             "reaching target k (how far it is everted)."]
    for k, t in enumerate(notes):
        text(x0, y_title + k * 0.7 * u, t, weight="bold" if k == 0 else "normal")
    if not design.feasible:
        k = len(notes)
        text(x0, y_title + k * 0.7 * u, "INFEASIBLE design - do not build it as is:",
             color=_RED, weight="bold")
        for m, v in enumerate(design.violations):
            text(x0 + u, y_title + (k + 1 + m) * 0.7 * u, v, color=_RED)

    # the strip, the links' lengths on it
    out.append(f'<rect id="body" x="{x0:.3f}" y="{y_body:.3f}" width="{total:.3f}" '
               f'height="{width:.3f}" fill="none" stroke="{_INK}" stroke-width="{0.05 * u:.3f}"/>')
    line(x0, y_body + width / 2, x0 + total, y_body + width / 2, color=_GREY, dash=f"{0.3 * u:.3f}")
    for j, (d, length) in enumerate(zip(dist, lengths, strict=True)):
        text(x0 + d + length / 2, y_body + width / 2 - 0.15 * u, f"link {j + 1}",
             anchor="middle", size=min(font, width / 4))
        text(x0 + d + length / 2, y_body + width / 2 + 0.55 * u, f"{length:.2f} cm",
             anchor="middle", size=min(font, width / 4), weight="bold")
    # joints: a line across the strip, a dot, a number
    for j, d in enumerate(dist):
        x = x0 + d
        out.append(f'<g id="joint-{j + 1}">')
        line(x, y_body - 0.5 * u, x, y_body + width + 0.5 * u, w=0.05 * u)
        out.append(f'<circle cx="{x:.3f}" cy="{y_body + width / 2:.3f}" r="{0.18 * u:.3f}" '
                   f'fill="{_INK}"/>')
        text(x, y_body - 0.7 * u, f"J{j + 1}", anchor="middle", weight="bold")
        out.append("</g>")
    line(x0 + total, y_body - 0.5 * u, x0 + total, y_body + width + 0.5 * u, w=0.05 * u)
    text(x0 + total, y_body - 0.7 * u, "end", anchor="middle")
    # where the body ends for each target
    level, last = 0, -math.inf
    for c in sorted(design.configurations, key=lambda c: float(c.everted_lengths.sum())):
        e = x0 + float(c.everted_lengths.sum())
        level, last = ((level + 1) % 4 if e - last < 0.8 * u else 0), e  # labels that touch
        out.append(f'<path id="target-end-{c.target + 1}" d="M {e:.3f} {y_marks + 0.9 * u:.3f} '
                   f'l {-0.25 * u:.3f} {-0.45 * u:.3f} h {0.5 * u:.3f} z" fill="{_GREY}"/>')
        text(e, y_marks + 0.3 * u - level * 0.4 * u, f"T{c.target + 1}", anchor="middle",
             size=0.8 * font, color=_GREY)
    # dimensions from the base (J1), one row per joint, then the whole length
    ends = [(f"J{j + 1}", float(d)) for j, d in enumerate(dist) if j > 0]
    ends.append(("end", total))
    for r, (name, d) in enumerate(ends):
        y = y_dims + r * row
        out.append(f'<g id="dimension-{name}">')
        line(x0, y, x0 + d, y, w=0.025 * u)
        for x in (x0, x0 + d):
            line(x, y - 0.2 * u, x, y + 0.2 * u, w=0.025 * u)
        line(x0 + d, y_body + width + 0.5 * u, x0 + d, y, color=_GREY, w=0.015 * u,
             dash=f"{0.1 * u:.3f}")
        text(x0 + d - 0.15 * u, y - 0.12 * u, f"{name}: {d:.2f} cm", anchor="end",
             size=0.85 * font)
        out.append("</g>")
    # the scale bar: 10 cm of body
    out.append('<g id="scale-bar">')
    line(x0, y_bar, x0 + 10.0, y_bar, w=0.08 * u)
    for x in (x0, x0 + 10.0):
        line(x, y_bar - 0.2 * u, x, y_bar + 0.2 * u, w=0.04 * u)
    text(x0 + 10.0 + 0.3 * u, y_bar + 0.15 * u, f"10 cm of body ({10 * s:g} cm on paper "
         f"at {ratio})", size=0.85 * font)
    out.append("</g>")

    head = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{W * s:.3f}cm" '
            f'height="{H * s:.3f}cm" viewBox="0 0 {W:.3f} {H:.3f}" '
            f'font-family="DejaVu Sans, Arial, sans-serif">')
    title = (f"<title>{xml_text(shown(design.task.name))}: body to cut, scale {ratio}, "
             f"{'feasible' if design.feasible else 'INFEASIBLE'}</title>")
    background = f'<rect width="{W:.3f}" height="{H:.3f}" fill="#ffffff"/>'
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>', head, title, background,
                      *out, "</svg>"]) + "\n"


def write_drawing(design: Design, path: str | os.PathLike[str], *, scale: float = 1.0,
                  strip_width_cm: float = 5.0) -> Path:
    """Write :func:`drawing_svg` to ``path`` (atomically) and return the path."""
    return write_text_atomic(path, drawing_svg(design, scale=scale,
                                               strip_width_cm=strip_width_cm))
