"""A small study: four of the paper's settings (one per algorithm) on paper Tasks 1 and 2,
run on a local Dask cluster (or serially), then analysed into a report.

Usage: python examples/small_study.py [--out small_study] [--runs 3] [--pop 50] [--gen 20]
           [--workers K | --serial]
Interrupt it and run it again: finished runs are kept. The paper's study is
`pymoo-sgr study run DIR` with the defaults (58 settings × 50 runs × 3 tasks, N = G = 500).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from pymoo_sgr.study import StudySpec, analyze, format_status, run_study, study_status


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("small_study"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--pop", type=int, default=50)
    ap.add_argument("--gen", type=int, default=20)
    ap.add_argument("--workers", type=int, default=None, help="local workers (default: one "
                    "per core)")
    ap.add_argument("--serial", action="store_true", help="no Dask: run in this process")
    args = ap.parse_args(argv)

    spec = StudySpec(tasks=["paper:1", "paper:2"],
                     settings=[4, 13, 43, 58],  # GA dynamic, PSO, DE best/1, BBBC
                     runs=args.runs, pop_size=args.pop, n_gen=args.gen)
    summary = run_study(args.out, spec, workers=args.workers, serial=args.serial)
    print(format_status(study_status(args.out)))
    report = analyze(args.out)
    print(f"{summary.done}/{summary.total} runs; report: {report}")
    return report


if __name__ == "__main__":
    main()
