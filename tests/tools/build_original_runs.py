"""Build the package's table of the original's stored study runs from ../shared/reference/.

One row per stored run (1 400 per paper task, N = 500, G = 350): the best design's five
objectives as the original computed them (IK before the penalty), its static penalty, the
algorithm label and the run's wall time on the authors' computers. The labels are certain
for GA only (the only elitist algorithm); PSO, DE and BBBC were inferred from the stored
parameter indices. ``pymoo-sgr study compare`` pools a study's runs with these.

Run from the project root: ``python tests/tools/build_original_runs.py [path/to/reference]``.
"""

from __future__ import annotations

import csv
import io
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "pymoo_sgr" / "study" / "reference" / "original_runs.csv"
#: (CSV column, stored array) in the order of the table
FIELDS = (("IK", "ik_raw"), ("LtS", "lts"), ("UND", "und"), ("LoS", "los"),
          ("LEN", "length"), ("penalty", "penalty"), ("runtime_s", "runtime_s"))


def _num(v: float) -> str:
    """Shortest exact text of a float (integers without a decimal point)."""
    v = float(v)
    return str(int(v)) if v.is_integer() else repr(v)


def build(ref: Path) -> str:
    """The CSV text of the three tasks' stored runs."""
    buf = io.StringIO(newline="")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["task", "index", "algorithm", *(name for name, _ in FIELDS)])
    for k in (1, 2, 3):
        s = np.load(ref / f"stored_runs_task{k}.npz")
        labels = s["algorithm_guess"]
        for i in range(len(labels)):
            w.writerow([k, i, str(labels[i]), *(_num(s[key][i]) for _, key in FIELDS)])
    return buf.getvalue()


def main(ref: Path) -> None:
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(build(ref), encoding="utf-8")
    print(f"{OUT.relative_to(ROOT)}: {OUT.stat().st_size / 1e3:.0f} kB")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT.parent / "shared" / "reference")
