"""What the replication page's number modules share: constants, formatting and the study.

The setting ids that the paper's claims name, the test's α and the "top" fraction; the
text formats of the page's numbers (:func:`_f`, :func:`_pct`, :func:`_n`, :func:`_table`);
the Bonferroni–Dunn pairs of one task's test keyed by setting ids (:func:`_pairs`); and
:func:`study_data`, the runs as the package's StudyData. Imported by
tests/tools/replication_numbers.py (the run facts, the comparison with the original, the
analysis and the best designs) and tests/tools/replication_claims.py (the paper's claims);
it imports neither, so the three modules have no cycle.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

#: The paper's per-algorithm setting numbers that its claims name, as the package's ids.
PSO4, PSO13, DE6, DE15, BBBC_ID, BBBC_ORIGINAL = 16, 25, 45, 54, 58, 59
ALPHA = 0.05
FRACTION = 0.15


def study_data(rows: Sequence[Mapping[str, Any]], runs: int, where: Path = Path(".")) -> Any:
    """A StudyData of ``rows`` (the paper tasks in order, the settings present)."""
    from pymoo_sgr.algorithms import known_settings
    from pymoo_sgr.study.data import StudyData
    from pymoo_sgr.task import paper_task

    keys = sorted({r["task_key"] for r in rows})
    tasks = [{"key": k, "slug": k.replace(":", "-"), "name": paper_task(k).name,
              "position": n} for n, k in enumerate(keys, 1)]
    known = known_settings()
    settings = [{"id": i, "algorithm": known[i].algorithm, "name": known[i].name}
                for i in sorted({r["setting_id"] for r in rows})]
    return StudyData(where, {}, tasks, settings, runs, [dict(r) for r in rows])


# ---------------------------------------------------------------------------- helpers
def _f(v: float, digits: int = 1) -> str:
    return f"{v:.{digits}f}"


def better_pair(a: float, b: float, fmt: str = "{:.1f}", lower: bool = True) -> str:
    """``"a / b"`` with the better of the two in bold (the lower one by default; neither
    when they are equal as shown)."""
    ta, tb = fmt.format(a), fmt.format(b)
    if ta == tb:
        return f"{ta} / {tb}"
    a_wins = (a < b) == lower
    return f"**{ta}** / {tb}" if a_wins else f"{ta} / **{tb}**"


#: The verdict of a "no significant difference" claim that the test does not reject: with
#: few blocks of runs that is weak evidence, not a confirmation.
NOT_CONTRADICTED = "Not contradicted (low power)"


def _pct(v: float) -> str:
    return f"{100 * v:.0f} %"


def _n(v: int) -> str:
    """An integer with a thin space between thousands (1 740)."""
    return f"{v:,}".replace(",", " ")


def _span(values: Sequence[float], fmt: str = "{:g}") -> str:
    """"a–b" for the least and the largest of ``values`` as ``fmt`` writes them, or "a"
    when the two read the same."""
    lo, hi = fmt.format(min(values)), fmt.format(max(values))
    return lo if lo == hi else f"{lo}–{hi}"


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    from pymoo_sgr.study.markdown import markdown_table

    return markdown_table(header, rows)


def _pairs(tf: Any) -> dict[tuple[int, int], dict[str, Any]]:
    out = {}
    for r in tf.pairwise.rows():
        i, j = tf.setting_ids[int(r["i"])], tf.setting_ids[int(r["j"])]
        out[(i, j)] = out[(j, i)] = r
    return out
