"""The drawing: the robot's flat body to cut, to scale — an SVG file a builder prints, and
the same drawing tiled on A4 or US-letter pages at 1:1 (PDF).

The tube is shown laid flat with its **+x line** (the side of the body that joint angles
θy > 0 bend toward, see the build sheet) up the middle of the face in view; the top edge
of the strip is the fold on the +y side, the bottom edge the fold on the −y side, and the
far face holds the −x line. A dot at a joint marks the side the tube bends toward there
for a target (filled: on the face in view, open: on the far face).

One layout (:func:`_sheet`: lines, rectangles, circles, texts in body cm) is drawn by both
writers, so the SVG and the PDF pages show the same thing.
"""

from __future__ import annotations

import io
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymoo_sgr.core._atomic import write_bytes_atomic, write_text_atomic
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.output_text import shown, xml_text
from pymoo_sgr.design import Design

_INK, _RED, _GREY, _BLUE = "#000000", "#c00000", "#707070", "#1f4e9a"
#: Paper sizes (width, height) in cm, landscape, of :func:`drawing_pdf`.
PAPERS: dict[str, tuple[float, float]] = {"a4": (29.7, 21.0), "letter": (27.94, 21.59)}
#: Page margin and the overlap of neighbouring pages (cm) of :func:`drawing_pdf`.
PAGE_MARGIN, PAGE_OVERLAP = 1.2, 1.0
#: A link cut longer than every configuration everts it by more than this (cm) is flagged.
TRIM_MIN = 0.05
#: Bends smaller than this (degrees) get no mark.
BEND_MIN = 0.05


class DrawingError(SGRError, ValueError):
    """A bad argument to the drawing (scale, strip width, paper)."""


def _positive(name: str, v: float) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v <= 0:
        raise DrawingError(f"{name}: expected a positive number, got {v!r}")
    return float(v)


@dataclass
class _Sheet:
    """The drawing as primitives in body cm (y down): ``items`` of (kind, fields)."""

    width: float
    height: float
    scale: float
    title: str
    items: list[tuple[str, dict[str, Any]]] = field(default_factory=list)

    def add(self, kind: str, **kw: Any) -> None:
        self.items.append((kind, kw))


def bend_side(theta_x: float, theta_y: float) -> float:
    """The side of the tube (degrees around it from the +x line toward +y, in (−180, 180])
    a joint with angles (θx, θy) bends toward: the direction the next link turns to,
    Rx(θx)·Ry(θy)·e_z = (sin θy, −sin θx·cos θy, ·), seen along the link."""
    a, b = math.radians(theta_x), math.radians(theta_y)
    return math.degrees(math.atan2(-math.sin(a) * math.cos(b), math.sin(b)))


def _across(phi: float, width: float) -> tuple[float, bool]:
    """(offset from the strip's middle toward its +y edge, on the face in view?) of the
    side ``phi`` degrees around the tube, the tube laid flat ``width`` wide."""
    if abs(phi) <= 90.0:
        return phi / 90.0 * width / 2, True
    return (math.copysign(180.0, phi) - phi) / 90.0 * width / 2, False


def trim_allowance(design: Design) -> tuple[int, float, float] | None:
    """(link, cm that may be trimmed, cm the most everting target everts) of the last
    link to manufacture when every configuration everts less of it than its length (by
    more than :data:`TRIM_MIN`), else None. Only the last link can be: a link some
    configuration everts beyond is fully everted by it."""
    j = design.n_used_links - 1
    most = max(float(c.everted_lengths[j]) for c in design.configurations)
    spare = float(design.link_lengths[j]) - most
    return (j + 1, spare, most) if spare > TRIM_MIN else None


def _cut_note(design: Design, tau: float) -> str:
    from pymoo_sgr.robustness import CUT_CONFIDENCE, CUT_SIGMAS, cutting_tolerance

    sigma = cutting_tolerance(design, tau=tau)
    if sigma is None:
        return (f"Cutting tolerance: none found that keeps every target within {tau:g} cm "
                f"(the design's own IK is larger, or it needs finer than "
                f"{10 * CUT_SIGMAS[0]:g} mm): cut as exactly as you can.")
    return (f"Cut every link to ± {10 * sigma:g} mm (1 σ): in {100 * CUT_CONFIDENCE:g} % of "
            f"builds cut that precisely every target stays within {tau:g} cm (joint angles "
            "exact; see pymoo-sgr tolerance).")


def _sheet(design: Design, scale: float, strip_width_cm: float, tau: float) -> _Sheet:
    """The layout of the drawing (see the module docstring)."""
    s = _positive("scale", scale)
    radius = float(design.task.body_radius)
    width = math.pi * radius if radius > 0 else _positive("strip_width_cm", strip_width_cm)
    u = 1.0 / s  # one paper cm in body cm (the drawing's units)
    lengths = design.used_link_lengths
    dist = design.joint_distances[: len(lengths)]
    total = float(lengths.sum())
    trim = trim_allowance(design)
    x0 = 3.0 * u
    font = 0.42 * u
    y_title = 1.0 * u
    ratio = f"1:{1 / s:g}" if s <= 1 else f"{s:g}:1"
    notes = [f"Body to cut for {shown(design.task.name)}: {len(lengths)} links, {total:.1f} cm "
             f"from the home base (J1) to the end.",
             f"Scale {ratio}: print at 100 % (the bar below is 10 cm of body). Lengths in "
             "cm to 1 mm along the body's centre line.",
             (f"Lay-flat width π·r = {width:.1f} cm (body radius r = {radius:g} cm): the "
              "strip is drawn at that width." if radius > 0 else
              "The strip's width is not from the design (the task gives no body radius)."),
             _cut_note(design, tau),
             "Red dash-dot: the +x line up the middle of the face in view (top edge: the +y "
             "fold, bottom edge: the -y fold). θy > 0 bends toward +x, θx > 0 toward -y.",
             "A dot at a joint: the side it bends toward for target k (filled: face in view, "
             "open: far face). Joint angles for each target: build_sheet.csv.",
             "T k: where the body ends when reaching target k (how far it is everted)."]
    if trim is not None:
        notes.append(f"Link {trim[0]} is cut {trim[1]:.1f} cm longer than any target everts "
                     f"it ({trim[2]:.1f} cm at most): it may be trimmed by up to "
                     f"{trim[1]:.1f} cm.")
    if not design.feasible:
        notes += ["INFEASIBLE design - do not build it as is:", *design.violations]
    y_marks = y_title + (len(notes) + 1.5) * 0.7 * u
    y_marks += 0.4 * u * min(len(design.configurations) - 1, 3)  # room for stacked labels
    y_body = y_marks + 1.6 * u
    y_mid = y_body + width / 2
    y_dims = y_body + width + 1.4 * u + (0.7 * u if trim is not None else 0.0)
    row = 0.75 * u
    y_bar = y_dims + len(lengths) * row + 1.2 * u
    sheet = _Sheet(width=x0 + total + 4.0 * u, height=y_bar + 1.5 * u, scale=s,
                   title=(f"{shown(design.task.name)}: body to cut, scale {ratio}, "
                          f"{'feasible' if design.feasible else 'INFEASIBLE'}"))

    def text(x: float, y: float, t: str, *, size: float = font, anchor: str = "start",
             color: str = _INK, weight: str = "normal") -> None:
        sheet.add("text", x=x, y=y, text=t, size=size, anchor=anchor, color=color,
                  weight=weight)

    def line(xa: float, ya: float, xb: float, yb: float, *, color: str = _INK,
             w: float = 0.03 * u, dash: str | None = None) -> None:
        sheet.add("line", xa=xa, ya=ya, xb=xb, yb=yb, color=color, w=w, dash=dash)

    bad = len(notes) - (0 if design.feasible else 1 + len(design.violations))
    for k, t in enumerate(notes):
        red = k >= bad or (trim is not None and k == bad - 1)
        text(x0 + (u if k > bad else 0), y_title + k * 0.7 * u, t, color=_RED if red else _INK,
             weight="bold" if k in (0, bad) else "normal")

    # the strip, its +x line and folds, the links' lengths on it
    sheet.add("rect", id="body", x=x0, y=y_body, w=total, h=width, fill="none", color=_INK,
              sw=0.05 * u)
    sheet.add("open", id="x-line")
    line(x0, y_mid, x0 + total, y_mid, color=_RED, w=0.04 * u,
         dash=f"{0.6 * u:.3f},{0.15 * u:.3f},{0.1 * u:.3f},{0.15 * u:.3f}")
    text(x0 - 0.2 * u, y_mid + 0.15 * u, "+x", anchor="end", color=_RED, weight="bold")
    sheet.add("close")
    text(x0 - 0.2 * u, y_body + 0.15 * u, "+y", anchor="end", size=0.8 * font, color=_GREY)
    text(x0 - 0.2 * u, y_body + width + 0.15 * u, "-y", anchor="end", size=0.8 * font,
         color=_GREY)
    small = min(font, width / 4)
    for j, (d, length) in enumerate(zip(dist, lengths, strict=True)):
        text(x0 + d + length / 2, y_mid - 0.25 * u, f"link {j + 1}", anchor="middle",
             size=small)
        text(x0 + d + length / 2, y_mid + 0.6 * u, f"{length:.1f} cm", anchor="middle",
             size=small, weight="bold")
    if trim is not None:
        j, spare, most = trim
        xa = x0 + float(dist[j - 1]) + most
        sheet.add("open", id="trim")
        sheet.add("rect", x=xa, y=y_body, w=spare, h=width, fill="#f4cccc", color=_RED,
                  sw=0.03 * u)
        text(xa + spare / 2, y_body + width + 0.9 * u, f"may trim {spare:.1f} cm",
             anchor="middle", size=0.85 * font, color=_RED, weight="bold")
        sheet.add("close")
    # joints: a line across the strip, a dot, a number; the bends' sides
    for j, d in enumerate(dist):
        x = x0 + d
        sheet.add("open", id=f"joint-{j + 1}")
        line(x, y_body - 0.5 * u, x, y_body + width + 0.5 * u, w=0.05 * u)
        sheet.add("circle", cx=x, cy=y_mid, r=0.12 * u, fill=_INK, color=_INK, sw=0.0)
        text(x, y_body - 0.7 * u, f"J{j + 1}", anchor="middle", weight="bold")
        m = 0
        for c in design.configurations:
            if j >= min(c.eps, len(c.joint_angles)):
                continue  # straight after ε
            ax_, ay_ = (float(v) for v in c.joint_angles[j])
            bend = math.degrees(math.acos(max(-1.0, min(1.0, math.cos(math.radians(ax_))
                                                        * math.cos(math.radians(ay_))))))
            if bend < BEND_MIN:
                continue
            off, front = _across(bend_side(ax_, ay_), width)
            bx, by = x + 0.45 * u + m * 0.9 * u, y_mid - off
            sheet.add("circle", id=f"bend-{j + 1}-{c.target + 1}", cx=bx, cy=by,
                      r=0.12 * u, fill=_BLUE if front else "none", color=_BLUE, sw=0.03 * u)
            text(bx + 0.16 * u, by + 0.1 * u, f"T{c.target + 1}", size=0.55 * font,
                 color=_BLUE)
            m += 1
        sheet.add("close")
    line(x0 + total, y_body - 0.5 * u, x0 + total, y_body + width + 0.5 * u, w=0.05 * u)
    text(x0 + total, y_body - 0.7 * u, "end", anchor="middle")
    # where the body ends for each target
    level, last = 0, -math.inf
    for c in sorted(design.configurations, key=lambda c: float(c.everted_lengths.sum())):
        e = x0 + float(c.everted_lengths.sum())
        level, last = ((level + 1) % 4 if e - last < 0.8 * u else 0), e  # labels that touch
        sheet.add("triangle", id=f"target-end-{c.target + 1}", x=e, y=y_marks + 0.9 * u,
                  dx=0.25 * u, dy=0.45 * u, fill=_GREY)
        text(e, y_marks + 0.3 * u - level * 0.4 * u, f"T{c.target + 1}", anchor="middle",
             size=0.8 * font, color=_GREY)
    # dimensions from the base (J1), one row per joint, then the whole length
    ends = [(f"J{j + 1}", float(d)) for j, d in enumerate(dist) if j > 0]
    ends.append(("end", total))
    for r, (name, d) in enumerate(ends):
        y = y_dims + r * row
        sheet.add("open", id=f"dimension-{name}")
        line(x0, y, x0 + d, y, w=0.025 * u)
        for x in (x0, x0 + d):
            line(x, y - 0.2 * u, x, y + 0.2 * u, w=0.025 * u)
        line(x0 + d, y_body + width + 0.5 * u, x0 + d, y, color=_GREY, w=0.015 * u,
             dash=f"{0.1 * u:.3f}")
        text(x0 + d - 0.15 * u, y - 0.12 * u, f"{name}: {d:.1f} cm", anchor="end",
             size=0.85 * font)
        sheet.add("close")
    # the scale bar: 10 cm of body
    sheet.add("open", id="scale-bar")
    line(x0, y_bar, x0 + 10.0, y_bar, w=0.08 * u)
    for x in (x0, x0 + 10.0):
        line(x, y_bar - 0.2 * u, x, y_bar + 0.2 * u, w=0.04 * u)
    text(x0 + 10.0 + 0.3 * u, y_bar + 0.15 * u, f"10 cm of body ({10 * s:g} cm on paper "
         f"at {ratio})", size=0.85 * font)
    sheet.add("close")
    return sheet


# ------------------------------------------------------------------------------- SVG

def _svg(sheet: _Sheet) -> str:
    out: list[str] = []
    for kind, k in sheet.items:
        ident = f'id="{k["id"]}" ' if "id" in k else ""
        if kind == "open":
            out.append(f'<g id="{k["id"]}">')
        elif kind == "close":
            out.append("</g>")
        elif kind == "text":
            out.append(f'<text x="{k["x"]:.3f}" y="{k["y"]:.3f}" font-size="{k["size"]:.3f}" '
                       f'text-anchor="{k["anchor"]}" fill="{k["color"]}" '
                       f'font-weight="{k["weight"]}">{xml_text(k["text"])}</text>')
        elif kind == "line":
            d = f' stroke-dasharray="{k["dash"]}"' if k["dash"] else ""
            out.append(f'<line x1="{k["xa"]:.3f}" y1="{k["ya"]:.3f}" x2="{k["xb"]:.3f}" '
                       f'y2="{k["yb"]:.3f}" stroke="{k["color"]}" stroke-width="{k["w"]:.3f}"'
                       f"{d}/>")
        elif kind == "rect":
            out.append(f'<rect {ident}x="{k["x"]:.3f}" y="{k["y"]:.3f}" width="{k["w"]:.3f}" '
                       f'height="{k["h"]:.3f}" fill="{k["fill"]}" stroke="{k["color"]}" '
                       f'stroke-width="{k["sw"]:.3f}"/>')
        elif kind == "circle":
            out.append(f'<circle {ident}cx="{k["cx"]:.3f}" cy="{k["cy"]:.3f}" '
                       f'r="{k["r"]:.3f}" fill="{k["fill"]}" stroke="{k["color"]}" '
                       f'stroke-width="{k["sw"]:.3f}"/>')
        elif kind == "triangle":
            out.append(f'<path {ident}d="M {k["x"]:.3f} {k["y"]:.3f} l {-k["dx"]:.3f} '
                       f'{-k["dy"]:.3f} h {2 * k["dx"]:.3f} z" fill="{k["fill"]}"/>')
    W, H, s = sheet.width, sheet.height, sheet.scale
    head = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{W * s:.3f}cm" '
            f'height="{H * s:.3f}cm" viewBox="0 0 {W:.3f} {H:.3f}" '
            f'font-family="DejaVu Sans, Arial, sans-serif">')
    background = f'<rect width="{W:.3f}" height="{H:.3f}" fill="#ffffff"/>'
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>', head,
                      f"<title>{xml_text(sheet.title)}</title>", background,
                      *out, "</svg>"]) + "\n"


def drawing_svg(design: Design, *, scale: float = 1.0, strip_width_cm: float = 5.0,
                tau: float = 0.5) -> str:
    """The SVG text of the body to cut: the links to manufacture laid flat end to end
    from the home base, every joint marked and numbered (J1 at the base) with the sides
    it bends toward per target, its distance from the base dimensioned, each link's length
    written on it (to 1 mm), the +x reference line and the folds, where the body ends for
    each target (T k: everted length), the cutting tolerance that keeps every target within
    ``tau`` cm (:func:`pymoo_sgr.robustness.cutting_tolerance`) and, when the last link is
    cut longer than any target everts it, how much may be trimmed. ``scale`` is paper cm per
    body cm (1 = 1:1, 0.1 = 1:10): the file's width and height are in cm, so printing at
    100 % gives the stated scale; a 10 cm bar checks it. The strip is the tube's lay-flat
    width π·r when the task has a ``body_radius`` r, else ``strip_width_cm`` (not part of
    the design). An infeasible design is flagged in red.
    """
    return _svg(_sheet(design, scale, strip_width_cm, tau))


def write_drawing(design: Design, path: str | os.PathLike[str], *, scale: float = 1.0,
                  strip_width_cm: float = 5.0, tau: float = 0.5) -> Path:
    """Write :func:`drawing_svg` to ``path`` (atomically) and return the path."""
    return write_text_atomic(path, drawing_svg(design, scale=scale,
                                               strip_width_cm=strip_width_cm, tau=tau))


# ------------------------------------------------------------------------------- PDF

_PT = 72.0 / 2.54  # points per cm


def _extent(kind: str, k: dict[str, Any]) -> tuple[float, float, float, float]:
    """(x_min, y_min, x_max, y_max) a primitive can cover (texts estimated generously)."""
    if kind == "text":
        w = 0.7 * k["size"] * len(k["text"])
        lo = {"start": 0.0, "middle": 0.5, "end": 1.0}[k["anchor"]] * w
        return k["x"] - lo, k["y"] - k["size"], k["x"] - lo + w, k["y"] + 0.3 * k["size"]
    if kind == "line":
        return (min(k["xa"], k["xb"]), min(k["ya"], k["yb"]), max(k["xa"], k["xb"]),
                max(k["ya"], k["yb"]))
    if kind == "rect":
        return k["x"], k["y"], k["x"] + k["w"], k["y"] + k["h"]
    if kind == "circle":
        return k["cx"] - k["r"], k["cy"] - k["r"], k["cx"] + k["r"], k["cy"] + k["r"]
    return k["x"] - k["dx"], k["y"] - k["dy"], k["x"] + k["dx"], k["y"]  # triangle


def _draw(ax: Any, sheet: _Sheet, window: tuple[float, float, float, float]) -> None:
    """The sheet's primitives that reach into ``window`` (x, y, width, height; body cm)
    into matplotlib axes whose data units are body cm at 1:1."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    wx, wy, ww, wh = window
    for kind, k in sheet.items:
        if kind in ("open", "close"):
            continue
        xa, ya, xb, yb = _extent(kind, k)
        if xb < wx or xa > wx + ww or yb < wy or ya > wy + wh:
            continue  # not on this page
        if kind == "text":
            ax.text(k["x"], k["y"], k["text"], parse_math=False, fontsize=k["size"] * _PT,
                    color=k["color"],
                    fontweight=k["weight"], va="baseline", clip_on=True,
                    ha={"start": "left", "middle": "center", "end": "right"}[k["anchor"]])
        elif kind == "line":
            style: Any = "-"
            if k["dash"]:  # SVG dashes in cm; matplotlib's in multiples of the line width
                seq = [float(v) for v in k["dash"].split(",")]
                seq = seq * 2 if len(seq) == 1 else seq
                style = (0, [v * _PT / max(k["w"] * _PT, 0.1) for v in seq])
            ax.plot([k["xa"], k["xb"]], [k["ya"], k["yb"]], color=k["color"],
                    linewidth=k["w"] * _PT, linestyle=style, solid_capstyle="butt")
        elif kind == "rect":
            ax.add_patch(Rectangle((k["x"], k["y"]), k["w"], k["h"], linewidth=k["sw"] * _PT,
                                   edgecolor=k["color"],
                                   facecolor="none" if k["fill"] == "none" else k["fill"]))
        elif kind == "circle":
            ax.add_patch(Circle((k["cx"], k["cy"]), k["r"], linewidth=k["sw"] * _PT,
                                edgecolor=k["color"],
                                facecolor="none" if k["fill"] == "none" else k["fill"]))
        elif kind == "triangle":
            x, y, dx, dy = k["x"], k["y"], k["dx"], k["dy"]
            ax.add_patch(Polygon([(x, y), (x - dx, y - dy), (x + dx, y - dy)],
                                 facecolor=k["fill"], edgecolor="none"))


def page_grid(width: float, height: float, paper: str) -> tuple[int, int]:
    """(columns, rows) of ``paper`` pages (:data:`PAPERS`, landscape) that hold a drawing
    of ``width`` × ``height`` cm at 1:1, neighbours overlapping by :data:`PAGE_OVERLAP`."""
    pw, ph = (v - 2 * PAGE_MARGIN for v in PAPERS[paper])
    step_x, step_y = pw - PAGE_OVERLAP, ph - PAGE_OVERLAP
    return (max(1, math.ceil((width - PAGE_OVERLAP) / step_x - 1e-9)),
            max(1, math.ceil((height - PAGE_OVERLAP) / step_y - 1e-9)))


def drawing_pdf(design: Design, paper: str = "a4", *, strip_width_cm: float = 5.0,
                tau: float = 0.5) -> bytes:
    """The drawing (:func:`drawing_svg`) at 1:1 tiled on ``paper`` pages ("a4" or
    "letter", landscape), as PDF bytes: neighbouring pages overlap by
    :data:`PAGE_OVERLAP` cm, marked by dashed lines to lay on top of each other; every
    page carries its number and position (row, column), a 10 cm scale bar in its margin
    (check it after printing at 100 % / "actual size") and the task's name."""
    if paper not in PAPERS:
        raise DrawingError(f"paper: expected one of {sorted(PAPERS)}, got {paper!r}")
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure

    sheet = _sheet(design, 1.0, strip_width_cm, tau)
    page_w, page_h = PAPERS[paper]
    pw, ph = page_w - 2 * PAGE_MARGIN, page_h - 2 * PAGE_MARGIN
    cols, rows = page_grid(sheet.width, sheet.height, paper)
    n = cols * rows
    buf = io.BytesIO()
    with PdfPages(buf, metadata={"Creator": "pymoo_sgr", "CreationDate": None}) as pdf:
        for r in range(rows):
            for c in range(cols):
                k = r * cols + c + 1
                fig = Figure(figsize=(page_w / 2.54, page_h / 2.54))
                ax = fig.add_axes((PAGE_MARGIN / page_w, PAGE_MARGIN / page_h,
                                   pw / page_w, ph / page_h))
                xs = c * (pw - PAGE_OVERLAP)
                ys = r * (ph - PAGE_OVERLAP)
                ax.set_xlim(xs, xs + pw)
                ax.set_ylim(ys + ph, ys)
                ax.set_axis_off()
                _draw(ax, sheet, (xs, ys, pw, ph))
                _page_marks(fig, ax, sheet, k, n, r, c, rows, cols, (xs, ys, pw, ph),
                            (page_w, page_h))
                pdf.savefig(fig)
    return buf.getvalue()


def _page_marks(fig: Any, ax: Any, sheet: _Sheet, k: int, n: int, r: int, c: int,
                rows: int, cols: int, window: tuple[float, float, float, float],
                page: tuple[float, float]) -> None:
    """Page number, overlap lines, corner marks and the scale bar of one page."""
    from matplotlib.lines import Line2D

    xs, ys, pw, ph = window
    page_w, page_h = page
    ov = PAGE_OVERLAP
    dash = {"color": _GREY, "linewidth": 0.6, "linestyle": (0, (4, 3))}
    neighbours = []
    for present, line, at, edge, page_k in (  # the overlap with each neighbouring page
            (c > 0, ax.axvline, xs + ov, "left", k - 1),
            (c < cols - 1, ax.axvline, xs + pw - ov, "right", k + 1),
            (r > 0, ax.axhline, ys + ov, "top", k - cols),
            (r < rows - 1, ax.axhline, ys + ph - ov, "bottom", k + cols)):
        if present:
            line(at, **dash)
            neighbours.append(f"{edge} edge: page {page_k}")
    inch = fig.dpi_scale_trans

    def cm(x: float, y: float) -> tuple[float, float]:
        return x / 2.54, y / 2.54  # page cm from the lower left corner -> inches

    m = PAGE_MARGIN
    for x, y, sx, sy in ((m, m, -1, -1), (page_w - m, m, 1, -1), (m, page_h - m, -1, 1),
                         (page_w - m, page_h - m, 1, 1)):  # corner marks of the frame
        for dx, dy in ((sx * 0.5, 0.0), (0.0, sy * 0.5)):
            fig.add_artist(Line2D(*zip(cm(x, y), cm(x + dx, y + dy), strict=True),
                                  transform=inch, color=_INK, linewidth=0.5))
    fig.text(*cm(m, page_h - 0.75), f"{sheet.title} - page {k} of {n} (row {r + 1}, column "
             f"{c + 1}), 1:1: print at 100 % (actual size)", transform=inch, fontsize=8,
             parse_math=False)
    if neighbours:
        fig.text(*cm(page_w - m, page_h - 0.75), "overlap 1 cm, lay the dashed lines on "
                 "each other: " + ", ".join(neighbours), transform=inch, fontsize=7,
                 ha="right", color=_GREY)
    y = 0.55
    fig.add_artist(Line2D(*zip(cm(m, y), cm(m + 10.0, y), strict=True), transform=inch,
                          color=_INK, linewidth=1.5, solid_capstyle="butt"))
    for x in (m, m + 10.0):
        fig.add_artist(Line2D(*zip(cm(x, y - 0.15), cm(x, y + 0.15), strict=True),
                              transform=inch, color=_INK, linewidth=0.8))
    fig.text(*cm(m + 10.3, y - 0.1), "10 cm: measure it to check the print's scale",
             transform=inch, fontsize=7)
    fig.text(*cm(page_w - m, y - 0.1), f"page {k} of {n}", transform=inch, fontsize=9,
             ha="right", fontweight="bold")


def write_drawing_pdf(design: Design, path: str | os.PathLike[str], paper: str = "a4", *,
                      strip_width_cm: float = 5.0, tau: float = 0.5) -> Path:
    """Write :func:`drawing_pdf` to ``path`` (atomically) and return the path."""
    return write_bytes_atomic(path, drawing_pdf(design, paper, strip_width_cm=strip_width_cm,
                                                tau=tau))


__all__ = ["PAPERS", "DrawingError", "bend_side", "drawing_pdf", "drawing_svg", "page_grid",
           "trim_allowance", "write_drawing", "write_drawing_pdf"]
