"""Convergence of a run from the logging callback: best IK (log scale) and the rest."""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..core.readers import InputError, parse_json, read_text
from ..model.objective_registry import OBJECTIVE_REGISTRY, extra_objective_names
from ..model.objectives import OBJECTIVES
from . import _style
from .scene import PlotError

#: The log fields the plot needs (a subset of ``pymoo_sgr.callbacks.FIELDS``).
REQUIRED = ("n_gen", *OBJECTIVES, "penalty", "feasible")


def optional_fields() -> tuple[str, ...]:
    """Log fields plotted when the log has them: the extra objectives (TRAVEL, a
    plugin's), as registered."""
    return extra_objective_names()


def panels() -> tuple[tuple[str, str], ...]:
    """The small panels: field, axis label (the registration's), the optional ones only
    when the log has them."""
    return (*((n, OBJECTIVE_REGISTRY[n].axis_label) for n in (*OBJECTIVES[1:],
                                                              *optional_fields())),
            ("penalty", "static penalty"))
_TRUE, _FALSE = {"true", "1", "1.0", "yes"}, {"false", "0", "0.0", "no"}

#: A ConvergenceCallback (anything with a ``.data`` mapping), its data, or a log file.
LogSource = Any


def _rows_from_file(path: Path) -> dict[str, list]:
    if not path.exists():
        raise PlotError(f"log: no such file {str(path)!r}")
    try:
        text = read_text(path)
    except InputError as exc:
        raise PlotError(f"log {str(path)!r}: cannot read ({exc})") from None
    if path.suffix.lower() == ".csv":  # the callback's own rule: .csv, else JSON lines
        try:
            reader = csv.DictReader(io.StringIO(text, newline=""))
            header = reader.fieldnames or []
            cols: dict[str, list] = {k: [] for k in header}
            for row in reader:
                for k in header:
                    cols[k].append(row[k])
        except csv.Error as exc:
            raise PlotError(f"log {str(path)!r}: not CSV ({exc})") from None
        return cols
    records: list[dict] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            rec = parse_json(line)
        except json.JSONDecodeError as exc:
            raise PlotError(f"log {str(path)!r} line {lineno}: not JSON ({exc.msg})") from None
        except ValueError as exc:
            raise PlotError(f"log {str(path)!r} line {lineno}: not JSON ({exc})") from None
        if not isinstance(rec, dict):
            raise PlotError(f"log {str(path)!r} line {lineno}: expected a JSON object")
        records.append(rec)
    keys = dict.fromkeys(k for rec in records for k in rec)
    return {k: [rec.get(k) for rec in records] for k in keys}


def _float(v: Any, field: str, i: int) -> float:
    if v is None or v == "":
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        raise PlotError(f"log field {field!r}, generation row {i + 1}: "
                        f"expected a number, got {v!r}") from None


def _bool(v: Any, i: int) -> bool:
    if isinstance(v, bool | np.bool_):
        return bool(v)
    s = str(v).strip().lower()
    if s in _TRUE:
        return True
    if s in _FALSE:
        return False
    raise PlotError(f"log field 'feasible', generation row {i + 1}: expected true/false, "
                    f"got {v!r}")


def read_log(log: LogSource) -> dict[str, np.ndarray]:
    """The plotted fields of a run log as arrays (field -> array over generations).

    ``log``: a :class:`~pymoo_sgr.ConvergenceCallback`, its ``.data`` dict, or the path of
    the CSV (``.csv``) / JSON-lines (any other suffix) file it writes. Returns
    ``REQUIRED`` fields: n_gen (int), IK, LtS, UND, LoS, LEN, penalty (float; IK and LEN
    in cm, UND in %), feasible (bool); and the extra objectives (TRAVEL, cm, a registered
    plugin's) the log has. Raises
    PlotError naming a missing field or a bad value.
    """
    if isinstance(getattr(log, "data", None), Mapping):  # a ConvergenceCallback
        cols: Mapping[str, Sequence[Any]] = log.data
        where = type(log).__name__
    elif isinstance(log, str | Path):
        cols = _rows_from_file(Path(log))
        where = f"log file {str(log)!r}"
    elif isinstance(log, Mapping):
        cols, where = log, "log data"
    else:
        raise PlotError("log: expected a ConvergenceCallback, its .data dict or a CSV/JSONL "
                        f"path, got {type(log).__name__}")
    missing = [k for k in REQUIRED if k not in cols]
    if missing:
        raise PlotError(f"{where}: missing field(s) {', '.join(missing)} "
                        f"(expected the columns of ConvergenceCallback: {', '.join(REQUIRED)})")
    fields = (*REQUIRED, *(k for k in optional_fields() if k in cols))
    sizes = {k: len(cols[k]) for k in fields}
    if len(set(sizes.values())) != 1:
        raise PlotError(f"{where}: fields have different lengths {sizes}")
    n = sizes["n_gen"]
    if n == 0:
        raise PlotError(f"{where}: no generations recorded")
    out = {k: np.array([_float(v, k, i) for i, v in enumerate(cols[k])])
           for k in fields if k != "feasible"}
    out["feasible"] = np.array([_bool(v, i) for i, v in enumerate(cols["feasible"])])
    gen = out["n_gen"]
    if not np.all(np.isfinite(gen) & (gen == np.round(gen))):
        raise PlotError(f"{where}: field 'n_gen' must hold whole numbers")
    out["n_gen"] = gen.astype(np.int64)
    if np.any(out["IK"] < 0):
        i = int(np.flatnonzero(out["IK"] < 0)[0])
        raise PlotError(f"{where}: field 'IK', generation row {i + 1}: negative distance "
                        f"{out['IK'][i]!r} cm")
    return out


def _infeasible_runs(gen: np.ndarray, feasible: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) generation of every run of consecutive infeasible generations."""
    runs, start = [], None
    for k, ok in enumerate(feasible):
        if not ok and start is None:
            start = k
        if start is not None and (ok or k == len(feasible) - 1):
            runs.append((int(gen[start]), int(gen[k if not ok else k - 1])))
            start = None
    return runs


def plot_convergence(log: LogSource, *, title: str | None = None, ik_floor: float = 1e-3,
                     figsize: tuple[float, float] = (12.0, 7.0),
                     fig: Figure | None = None) -> Figure:
    """Best IK per generation on a log scale, and LtS, UND, LoS, LEN, penalty below it
    (and each extra objective the log has: TRAVEL, a plugin's).

    Generations whose best design is infeasible are shaded in every panel. IK = 0 cannot
    sit on a log axis: such generations are drawn at a floor (``ik_floor`` cm, or a
    tenth of the smallest positive IK if that is lower) with a triangle marker, and the
    legend says so. ``log`` as for :func:`read_log`. Returns the Figure.
    """
    data = read_log(log)
    if not (math.isfinite(ik_floor) and ik_floor > 0):
        raise PlotError(f"ik_floor: expected a positive number of cm, got {ik_floor!r}")
    if fig is None:
        fig = Figure(figsize=figsize, layout="constrained")
    elif fig.axes:
        raise PlotError("fig: expected an empty figure, it already has axes")
    gen, ik, feas = data["n_gen"], data["IK"], data["feasible"]
    shown = [(f, label) for f, label in panels() if f in data]
    gs = fig.add_gridspec(2, len(shown), height_ratios=(1.6, 1.0))
    ax_ik = fig.add_subplot(gs[0, :])
    axes = [ax_ik] + [fig.add_subplot(gs[1, k], sharex=ax_ik) for k in range(len(shown))]

    positive = ik[ik > 0]
    floor = min(ik_floor, float(positive.min()) / 10) if positive.size else ik_floor
    zero = ik == 0
    ax_ik.plot(gen, np.where(zero, floor, ik), "-o", markersize=3, color=_style.PALETTE[0],
               label="best IK", gid="conv-IK")
    if zero.any():
        ax_ik.plot(gen[zero], np.full(zero.sum(), floor), "v", color=_style.PALETTE[2],
                   markersize=6, linestyle="none", gid="conv-IK-zero",
                   label=f"IK = 0 (drawn at the floor {floor:.3g} cm)")
    ax_ik.set_yscale("log")
    ax_ik.set_ylabel("IK (cm, log scale)")
    ax_ik.set_title(title or "Convergence: the best design of each generation")

    for ax, (field, label) in zip(axes[1:], shown, strict=True):
        ax.plot(gen, data[field], "-", color=_style.PALETTE[1], linewidth=1.4,
                gid=f"conv-{field}")
        ax.set_ylabel(label)
        ax.set_xlabel("generation")
        if field == "penalty":
            ax.set_yscale("symlog", linthresh=1.0)
    for k, (g0, g1) in enumerate(_infeasible_runs(gen, feas)):
        for ax in axes:
            ax.axvspan(g0 - 0.5, g1 + 0.5, color=_style.INFEASIBLE_COLOR, alpha=0.12,
                       linewidth=0, label="infeasible best" if k == 0 and ax is ax_ik else None,
                       gid="infeasible")
    ax_ik.legend(loc="upper right", fontsize="small")
    return fig
