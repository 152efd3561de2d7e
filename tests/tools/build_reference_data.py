"""Build the compact reference files under tests/data/ from ../shared/reference/.

The original's oracle records (JSON, ~13 MB) and stored study runs are converted to
compressed npz files holding exactly the fields the tests compare. Run from the project
root: ``python tests/tools/build_reference_data.py [path/to/shared/reference]``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data"
TARGET_FLAGS = ("no_cut", "epsilon_tip", "g8_original_vector_bug", "und_fp_fragile",
                "optimize_angle_flip")
RECORD_FLAGS = ("und_fp_fragile", "ik_round_halfway")
#: stored runs shipped per task (the slow test replays all 1 400 from ../shared)
N_STORED = 300


def oracle_arrays(path: Path) -> dict[str, np.ndarray]:
    """The oracle JSON of one task as flat arrays."""
    d = json.loads(path.read_text())
    recs = d["records"]
    pts = [r["outputs"]["per_target"] for r in recs]
    a = {
        "genes": np.array([r["genes"] for r in recs], dtype=np.float64),
        "end_points": np.array(d["task"]["end_points"], dtype=np.float64),
        "kind": np.array([r["kind"] for r in recs]),
        "g": np.array([[p["g"] for p in pt] for pt in pts], dtype=np.float64),
    }
    for key in ("ik_raw", "lts", "und", "los", "length", "penalty"):
        a[key] = np.array([r["outputs"][key] for r in recs], dtype=np.float64)
    for key in ("epsilon", "final_angle_x", "final_angle_y", "last_index", "cut_length"):
        a[key] = np.array([[p[key] for p in pt] for pt in pts], dtype=np.float64)
    for f in TARGET_FLAGS:
        a["tflag_" + f] = np.array([[bool(p["flags"].get(f, False)) for p in pt]
                                    for pt in pts])
    for f in RECORD_FLAGS:
        a["rflag_" + f] = np.array([bool(r["flags"].get(f, False)) for r in recs])
    return a


def main(ref: Path) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for k in (1, 2, 3):
        oracle = oracle_arrays(ref / f"oracle_task{k}.json")
        np.savez_compressed(OUT / f"oracle_task{k}.npz", **oracle)
        s = np.load(ref / f"stored_runs_task{k}.npz")
        idx = np.random.default_rng(k).choice(len(s["genes"]), N_STORED, replace=False)
        idx.sort()
        keep = ("genes", "extra", "ik_raw", "penalty", "lts", "und", "los", "length")
        np.savez_compressed(OUT / f"stored_runs_task{k}.npz", index=idx,
                            **{key: s[key][idx] for key in keep})
    for f in sorted(OUT.glob("*.npz")):
        print(f"{f.name}: {f.stat().st_size / 1e6:.2f} MB")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT.parent / "shared" / "reference")
