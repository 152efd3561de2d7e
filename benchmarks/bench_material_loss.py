"""Material lost in bends on paper Task 1: what today's design misses, and the cure.

1. Today's design (body radius 0, the paper's model) built with a 2 cm body: the paper's
   GA (setting 1, α = 0.5, p_m = 0.2) at N = 100, G = 100 finds a design; its cut list
   (material lengths) and its joint angles are then built by a robot whose bends take
   material (``material_loss.built_nodes``). Per target: IK as designed, IK of the built
   robot (its node ε to the orientation segment), how far its tip misses the target,
   and how much reach its bends cost; then the same x re-evaluated by the loss model
   (re-aimed and regrown as the model allows, feasibility included).
2. The same optimisation with ``body_radius`` 2 cm: feasible? IK? LEN (material)?

Run: ``python benchmarks/bench_material_loss.py [--seeds 1 2 3 4 5] [--radius 2]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
from pymoo.optimize import minimize

from pymoo_sgr import SGRProblem, paper_settings, paper_task
from pymoo_sgr.model.material_loss import built_nodes


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Distance of p to the segment a→b (cm)."""
    ab = b - a
    s = np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0) if ab @ ab > 0 else 0.0
    return float(np.linalg.norm(p - (a + s * ab)))


def optimise(problem: SGRProblem, seed: int, pop: int, gen: int):
    setting = paper_settings()[0]
    res = minimize(problem, setting.build(pop_size=pop), ("n_gen", gen), seed=seed)
    return problem.decode(res.X)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--radius", type=float, default=2.0)
    ap.add_argument("--pop", type=int, default=100)
    ap.add_argument("--gen", type=int, default=100)
    args = ap.parse_args()
    r = args.radius
    task0 = paper_task(1)
    task_r = dataclasses.replace(task0, body_radius=r)
    p0, pr = SGRProblem(task0), SGRProblem(task_r)

    print(f"1. today's design (r = 0) built with a {r:g} cm body — paper Task 1, "
          f"GA setting 1, N = {args.pop}, G = {args.gen}")
    print("   per target: IK as designed; the built robot's IK (node ε to the segment), "
          "how far its tip misses the target, the reach its bends cost (cm); then the same "
          "x evaluated by the loss model (re-aimed and regrown): IK and feasibility")
    print(f"{'seed':>4} {'target':>6} {'IK':>7} {'IK built':>9} {'tip miss':>9} "
          f"{'reach lost':>10} {'IK (model)':>10} {'feasible':>8}")
    misses, iks = [], []
    for seed in args.seeds:
        d0 = optimise(p0, seed, args.pop, args.gen)
        again = pr.decode(d0.x)
        for c, c_r in zip(d0.configurations, again.configurations, strict=True):
            q = built_nodes(c.joint_angles, c.everted_lengths, r)
            t = np.asarray(task0.targets[c.target].position)
            ik = segment_distance(q[c.eps - 1], *c.segment)
            miss = float(np.linalg.norm(q[c.n_bar] - t))
            lost = float(np.sum(c.everted_lengths)
                         - np.sum(np.linalg.norm(np.diff(q, axis=0), axis=1)))
            misses.append(miss)
            iks.append(ik)
            print(f"{seed:>4} {c.target + 1:>6} {c.ik:>7.3f} {ik:>9.3f} {miss:>9.2f} "
                  f"{lost:>10.2f} {c_r.ik:>10.3f} {str(again.feasible):>8}")
    print(f"     built with r = {r:g}: tip misses its target by {np.mean(misses):.2f} cm on "
          f"average (max {np.max(misses):.2f}); IK of node ε {np.mean(iks):.3f} cm on "
          "average (the design's own IK stays below 0.5 cm)")

    print(f"\n2. designed with the loss model (body_radius = {r:g} cm), same GA and budget")
    print(f"{'seed':>4} {'feasible':>8} {'IK':>7} {'LEN (material)':>14} {'time':>6}")
    for seed in args.seeds:
        t0 = time.perf_counter()
        d = optimise(pr, seed, args.pop, args.gen)
        dt = time.perf_counter() - t0
        print(f"{seed:>4} {str(d.feasible):>8} {d.objectives['IK']:>7.3f} "
              f"{d.objectives['LEN']:>14.2f} {dt:>5.1f}s")


if __name__ == "__main__":
    main()
