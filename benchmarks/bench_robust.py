"""The robust search against the default search and the paper's rank 1, and its cost.

For each task (the paper's, by default 1–3): ``pymoo-sgr optimize TASK --robust --seed 1``
(the defaults: σ_L 0.5 cm, σ_θ 1°, P ≥ 0.99) in a new process, then
``pymoo-sgr tolerance design.json --seed 99`` (10 000 copies, a seed the search did not
use) on its design. The robust search's first step (margin scale 0) *is* the default
search, bit for bit (same task, seed and budget), so the default search's design, its
P(no collision) and its wall time are read from that step (``meta.robust.tries[0]``)
instead of running it twice. Printed per task: P(no collision) (the search's own
estimate, and the tolerance command's with the other seed), the five objectives of the
robust design beside the default search's and the paper's rank 1, and the time ratio
robust / default. The machine's load average (1 min) is printed with every row: the
times are wall times on a shared machine.

    nice -n 10 python benchmarks/bench_robust.py [--tasks 1 2 3] [--budget tiny]
        [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from bench_run import PAPER  # noqa: E402

from pymoo_sgr import OBJECTIVES  # noqa: E402

#: The ratio the robust search should stay within: its wall time over the default's.
MAX_RATIO = 5.0
#: The tolerance command's seed (the search's own estimate uses another).
CHECK_SEED = 99


def _cells(o: dict) -> str:
    return (f"{o['IK']:.3f} | {o['LtS']:.0f} | {o['UND']:.0f} % | {o['LoS']:.0f} | "
            f"{o['LEN']:.2f}")


def run_task(task: str, budget: str = "default") -> dict:
    """The robust search on ``task`` (with the search's ``budget``) and the tolerance
    check of its design."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        cmd = [sys.executable, "-m", "pymoo_sgr.cli", "optimize", task, "--robust",
               "--seed", "1", "--budget", budget, "--out", str(out), "--no-plot",
               "--display", "none"]
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        load1 = os.getloadavg()[0]
        design = json.loads((out / "design.json").read_text())
        check = subprocess.run([sys.executable, "-m", "pymoo_sgr.cli", "tolerance",
                                str(out / "design.json"), "--seed", str(CHECK_SEED),
                                "--out", str(Path(tmp) / "t.png")],
                               check=True, capture_output=True, text=True).stdout
    p_check = float(re.search(r"P\(no collision\)\s*=\s*([0-9.]+)", check).group(1))
    robust = design["meta"]["robust"]
    return {"task": task, "wall_cli_s": wall, "load": (load0, load1), "robust": robust,
            "objectives": design["objectives"], "feasible": design["feasible"],
            "p_check": p_check}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", nargs="+", default=["1", "2", "3"],
                    help="paper task numbers or task files (default 1 2 3)")
    ap.add_argument("--json", type=Path, help="also write the rows to this JSON file")
    ap.add_argument("--budget", default="default", choices=("default", "tiny"),
                    help="the search's budget (default: default; tiny: a quick trial)")
    args = ap.parse_args()
    rows = []
    print("| task | design | P(no collision) | IK | LtS | UND | LoS | LEN | feasible | "
          "wall | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    # warm-up: numba's caches filled (by the worker processes too) before anything is timed
    subprocess.run([sys.executable, "-m", "pymoo_sgr.cli", "optimize", "paper:1", "--budget",
                    "tiny", "--workers", "2", "--robust", "--p-no-collision", "0.01",
                    "--out", tempfile.mkdtemp(), "--no-plot", "--display", "none"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for t in args.tasks:
        spec = f"paper:{t}" if t.isdigit() else t
        r = run_task(spec, args.budget)
        rows.append(r)
        rb = r["robust"]
        first = rb["tries"][0]
        load = f"{r['load'][0]:.1f}–{r['load'][1]:.1f}"
        print(f"| {t} | default search | {first['p_no_collision']:.4f} | "
              f"{_cells(first['objectives'])} | {'yes' if first['feasible'] else 'no'} | "
              f"{first['wall_time_s']:.0f} s | {load} |")
        print(f"| {t} | robust (margin scale {rb['margin_scale']:g}"
              f"{', refined' if rb.get('refined') else ''}, {len(rb['tries'])} tries) | "
              f"{rb['p_no_collision']:.4f} (seed {CHECK_SEED}: "
              f"{r['p_check']:.4f}) | {_cells(r['objectives'])} | "
              f"{'yes' if r['feasible'] else 'no'} | {rb['wall_time_s']:.0f} s "
              f"(× {rb['wall_time_s'] / first['wall_time_s']:.2f}) | {load} |")
        if t.isdigit() and int(t) in PAPER:
            paper = dict(zip(OBJECTIVES, PAPER[int(t)], strict=True))
            print(f"| {t} | paper rank 1 | – | {_cells(paper)} | yes | – | – |")
        sys.stdout.flush()
    for r in rows:
        rb = r["robust"]
        ratio = rb["wall_time_s"] / rb["tries"][0]["wall_time_s"]
        ceiling = rb.get("ceiling") or {}
        bound = (f"; any design at most about {ceiling['p_all']:.4f} (one target alone "
                 f"{ceiling['p_one']:.4f})" if ceiling.get("targets") else "")
        print(f"{r['task']}: P ≥ {rb['p_target']:g} {'reached' if rb['reached'] else 'NOT reached'}"
              f" (check {r['p_check']:.4f}){bound}; time ratio {ratio:.2f} "
              f"({'within' if ratio <= MAX_RATIO else 'ABOVE'} {MAX_RATIO:g}); tries: "
              + ", ".join(f"κ={x['margin_scale']:g}{' refined' if x.get('refined') else ''}: "
                          f"P={x['p_no_collision']:.4f}{'' if x['feasible'] else ' infeasible'}"
                          f" ({x['wall_time_s']:.0f} s)" for x in rb["tries"]))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
