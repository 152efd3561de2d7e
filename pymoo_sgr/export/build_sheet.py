"""The build sheet: every joint of every configuration, to set the robot up per target."""

from __future__ import annotations

import csv
import io
import os
import textwrap
from pathlib import Path
from typing import Any

from pymoo_sgr.core._atomic import write_text_atomic
from pymoo_sgr.core.output_text import csv_comment, shown
from pymoo_sgr.design import APPROACH_TOL_DEG, REACH_TOL_CM, Design
from pymoo_sgr.weight import has_statics

#: The build sheet's columns.
BUILD_SHEET_COLUMNS = ("target", "joint", "distance_from_base_cm", "theta_x_deg",
                       "theta_y_deg", "everted_cm")
#: The columns added when the task gives a pressure or masses: the bending moment at the
#: joint from the weight beyond it (N·m) and the pressure the configuration needs (kPa,
#: the same on every row of a target).
STATICS_COLUMNS = ("moment_nm", "pressure_needed_kpa")


def build_sheet_columns(design: Design) -> tuple[str, ...]:
    """The columns of this design's build sheet (with :data:`STATICS_COLUMNS` when its task
    gives a pressure, a body_mass or a tip_mass)."""
    return BUILD_SHEET_COLUMNS + (STATICS_COLUMNS if has_statics(design.task) else ())

#: How to read the angles (the build sheet's header comment; the docs' concepts page
#: draws it).
ANGLE_CONVENTION = (
    "Joint j sits distance_from_base_cm along the robot from the home base, at the start "
    "of link j (joint 1 at the base). It turns link j relative to link j-1 (to the home "
    "base's frame for joint 1): first by theta_x_deg about that link's own x axis, then "
    "by theta_y_deg about the turned y axis (R_j = R_j-1 . Rx(theta_x) . Ry(theta_y); a "
    "link grows along its own z axis; (0, 0) = straight on; right-handed, task frame "
    "with z down). everted_cm: how much of link j is grown out for that target (its whole "
    "length, less for the last everted link, 0 = folded). Units: cm and degrees. See "
    "the concepts page of the pymoo-sgr documentation for a picture."
)


def build_sheet_rows(design: Design) -> list[dict[str, Any]]:
    """One row per target and joint 1..(links to manufacture), in
    :func:`build_sheet_columns` order: the joint's distance from the home base along the
    robot (cm), its angles as built for that target (deg) and how much of the link after
    it is everted (cm); with statics, the moment at the joint (N·m) and the pressure the
    target's configuration needs (kPa)."""
    dist = design.joint_distances
    st = design.statics() if has_statics(design.task) else None
    rows = []
    for c in design.configurations:
        for j in range(design.n_used_links):
            ax, ay = c.joint_angles[j]
            rows.append(dict(zip(BUILD_SHEET_COLUMNS, (
                c.target + 1, j + 1, round(float(dist[j]), 4), round(float(ax), 4),
                round(float(ay), 4), round(float(c.everted_lengths[j]), 4)), strict=True)))
            if st is not None:
                rows[-1].update(zip(STATICS_COLUMNS, (
                    round(float(st.moment[c.target, j]), 6),
                    round(float(st.pressure_needed[c.target]), 4)), strict=True))
    return rows


def build_sheet_header(design: Design, reach_tol: float = REACH_TOL_CM,
                       approach_tol: float = APPROACH_TOL_DEG) -> list[str]:
    """The comment lines above the table (without the leading ``#``): feasibility and
    violations, how far each target's tip ends from it and its approach error, a WARNING
    per target missed by more than ``reach_tol`` cm / ``approach_tol`` degrees, and how to
    read the angles."""
    lines = [f"build sheet for {shown(design.task.name)}: "
             + ("feasible" if design.feasible else "INFEASIBLE - do not build it as is")]
    lines += [f"  {v}" for v in design.violations]
    lines += [f"target {c.target + 1}: tip {c.tip_distance:.2f} cm from the target, last "
              f"link {c.approach_error:.1f} deg off the approach asked for"
              for c in design.configurations]
    lines += [f"WARNING missed {m}" for m in design.missed_targets(reach_tol, approach_tol)]
    if has_statics(design.task):
        lines.append(f"statics: {design.statics().text()}")
    lines += textwrap.wrap(ANGLE_CONVENTION, 86)
    return lines


def write_build_sheet(design: Design, path: str | os.PathLike[str], *,
                      reach_tol: float = REACH_TOL_CM,
                      approach_tol: float = APPROACH_TOL_DEG) -> Path:
    """Write the build sheet as CSV (atomically) and return the path.

    The table (:func:`build_sheet_rows`) follows comment lines starting with ``#`` that
    say whether the design is feasible, how far each target is missed (a WARNING beyond
    ``reach_tol`` cm / ``approach_tol`` degrees) and how to read the angles; read it with
    ``pandas.read_csv(path, comment="#")`` or skip those lines before ``csv.DictReader``.
    """
    buf = io.StringIO()
    for line in build_sheet_header(design, reach_tol, approach_tol):
        buf.write(f"# {csv_comment(line)}\n")
    writer = csv.DictWriter(buf, fieldnames=list(build_sheet_columns(design)),
                            lineterminator="\n")
    writer.writeheader()
    writer.writerows(build_sheet_rows(design))
    return write_text_atomic(path, buf.getvalue())
