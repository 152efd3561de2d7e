"""The cut list: the links to manufacture and how far each configuration everts them."""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path
from typing import Any

from pymoo_sgr.core._atomic import write_text_atomic
from pymoo_sgr.core.output_text import csv_comment
from pymoo_sgr.design import Design


def cutlist_rows(design: Design) -> list[dict[str, Any]]:
    """One row per link to manufacture (links 1..max n̄), lengths in cm.

    Columns: ``link`` (1-based), ``length_cm`` (design length), ``joint_from_base_cm``
    (distance along the robot from the home base to the joint at the start of this link,
    the sum of the lengths before it), then per target k ``target<k>_everted_cm``: how
    much of the link is everted when reaching target k — its whole length for links
    before n̄, l_n̄ for link n̄ (the partially everted last link), 0 for folded links.

    Every length is material (what to cut and evert). With material lost in bends
    (``task.body_radius`` > 0) two kinds of columns follow: per target k
    ``target<k>_reach_cm``, how far the link reaches as bent for target k (its effective
    length), and ``body_radius_cm``, the radius the lengths were computed for.
    """
    rows = []
    joints = design.joint_distances
    radius = design.task.body_radius
    reach = design.effective_lengths if radius else None
    for j, length in enumerate(design.used_link_lengths):
        row: dict[str, Any] = {"link": j + 1, "length_cm": round(float(length), 4),
                               "joint_from_base_cm": round(float(joints[j]), 4)}
        for c in design.configurations:
            row[f"target{c.target + 1}_everted_cm"] = round(float(c.everted_lengths[j]), 4)
        if reach is not None:
            for c in design.configurations:
                row[f"target{c.target + 1}_reach_cm"] = round(float(reach[c.target, j]), 4)
            row["body_radius_cm"] = radius
        rows.append(row)
    return rows


def write_cutlist(design: Design, path: str | os.PathLike[str]) -> Path:
    """Write :func:`cutlist_rows` as CSV (atomically) and return the path.

    An infeasible design's cut list starts with one comment line (``# INFEASIBLE ...``)
    naming what it violates.
    """
    rows = cutlist_rows(design)
    buf = io.StringIO()
    if not design.feasible:
        buf.write("# " + csv_comment("INFEASIBLE design - do not build it as is: "
                                     + "; ".join(design.violations)) + "\n")
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return write_text_atomic(path, buf.getvalue())
