"""Time SGRProblem's evaluation: paper tasks at N = 500 / 100, and a scaling table.

Prints the median wall time of ``problem.evaluate`` on populations of random genotypes,
on one core (numba kernels; first-call compilation excluded). Issue target: Task 3,
N = 500 ≤ 15 ms. Last, the same evaluation with material lost in bends (body radius
r = 2 cm) against r = 0, timed alternately, CPU and wall time (target: ratio ≤ 1.3); and
the same with the wrinkling check g10 on (pressure 10 kPa, body mass 0.1 g/cm, tip 5 g,
r = 2 cm) against off (r = 2 cm alone), timed alternately (target: ratio ≤ 1.3).
Run: ``python benchmarks/bench_evaluate.py [--repeat 21] [--material-loss-only]
[--statics-only]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from pymoo_sgr import SGRProblem, Task, paper_task, wall  # noqa: E402


def median_ms(problem: SGRProblem, n: int, repeat: int, seed: int = 0) -> float:
    X = np.random.default_rng(seed).uniform(problem.xl, problem.xu, (n, problem.n_var))
    problem.evaluate(X[:2])  # compile / load the cached kernels
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        problem.evaluate(X)
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def numpy_partial_ms(problem: SGRProblem, n: int, repeat: int, seed: int = 0) -> dict:
    """Time a pure-numpy version of three of the kernels' stages (no g8 sweep at all).

    Forward kinematics, node–segment distances and every link × cylinder test, batched
    over the population and targets: the part numpy vectorises well. It already exceeds
    the whole numba evaluation, which is why the kernels are numba.
    """
    X = np.random.default_rng(seed).uniform(problem.xl, problem.xu, (n, problem.n_var))
    psi = problem.psi_from_x(X)
    T = problem.n_targets
    ax = np.radians(psi[:, 0:2 * T:2])  # (N, T, n)
    ay = np.radians(psi[:, 1:2 * T:2])
    lens = psi[:, -1]
    cyl = problem._scene.cyls
    t, b = problem._scene.targets, problem._scene.ends

    def fk():
        ca, sa, cb, sb = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay)
        M = np.stack([np.stack([cb, 0 * cb, sb], -1), np.stack([sa * sb, ca, -sa * cb], -1),
                      np.stack([-ca * sb, sa, ca * cb], -1)], -2)  # (N, T, n, 3, 3)
        R = np.broadcast_to(np.eye(3), M.shape[:2] + (3, 3)).copy()
        P = np.zeros(M.shape[:3] + (3,))
        P = np.concatenate([np.zeros(M.shape[:2] + (1, 3)), P], axis=2)
        for j in range(M.shape[2]):
            R = R @ M[:, :, j]
            P[:, :, j + 1] = P[:, :, j] + lens[:, None, j, None] * R[..., 2]
        return P

    def dist(P):
        ab = b - t
        s = np.clip(np.einsum("ntjc,tc->ntj", P - t[None, :, None], ab)
                    / np.einsum("tc,tc->t", ab, ab)[None, :, None], 0, 1)
        return np.linalg.norm(P - (t[None, :, None] + s[..., None] * ab[None, :, None]), axis=-1)

    def links(P):
        A, B = P[:, :, :-1, None, :], P[:, :, 1:, None, :]
        ztop, zbot = cyl[:, 2], cyl[:, 3]
        dz = B[..., 2] - A[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            t0 = (ztop - A[..., 2]) / dz
            t1 = (zbot - A[..., 2]) / dz
        lo = np.clip(np.minimum(t0, t1), 0, 1)
        hi = np.clip(np.maximum(t0, t1), 0, 1)
        Pc = A[..., :2] + lo[..., None] * (B[..., :2] - A[..., :2]) - cyl[:, :2]
        Qc = A[..., :2] + hi[..., None] * (B[..., :2] - A[..., :2]) - cyl[:, :2]
        e = Qc - Pc
        ee = np.maximum((e * e).sum(-1), 1e-300)
        s = np.clip(-(Pc * e).sum(-1) / ee, 0, 1)
        c = Pc + s[..., None] * e
        return ((c * c).sum(-1) <= cyl[:, 4] ** 2) & (lo <= hi)

    out = {}
    for name in ("FK", "distances", "link-cylinder"):
        times = []
        for _ in range(repeat):
            t0_ = time.perf_counter()
            if name == "FK":
                fk()
            elif name == "distances":
                P = fk()
                t0_ = time.perf_counter()
                dist(P)
            else:
                P = fk()
                t0_ = time.perf_counter()
                links(P)
            times.append(time.perf_counter() - t0_)
        out[name] = 1e3 * float(np.median(times))
    return out


def material_loss_ms(task: Task, n: int, rounds: int, radius: float = 2.0,
                     seed: int = 0) -> dict[str, tuple[float, float]]:
    """Median ms of one evaluate() without (r = 0) and with material lost in bends.

    The two problems are timed alternately, one evaluate() each per round, so a change in
    the machine's load hits both alike (the ratio is what counts). Returns
    {"cpu": (r=0, r>0), "wall": (r=0, r>0)}: the calling thread's CPU time (what the
    kernel costs, little disturbed by other processes on a loaded machine) and the wall
    time."""
    return alternate_ms(task, dataclasses.replace(task, body_radius=radius), n, rounds, seed)


def alternate_ms(task_a: Task, task_b: Task, n: int, rounds: int,
                 seed: int = 0) -> dict[str, tuple[float, float]]:
    """Median ms of one evaluate() of ``task_a``'s and ``task_b``'s problems (same n_var)
    on the same N random genotypes, timed alternately (see :func:`material_loss_ms`)."""
    plain, lossy = SGRProblem(task_a), SGRProblem(task_b)
    X = np.random.default_rng(seed).uniform(plain.xl, plain.xu, (n, plain.n_var))
    for p in (plain, lossy):
        p.evaluate(X[:2])  # compile / load the cached kernels
    cpu: dict[int, list[float]] = {0: [], 1: []}
    wall: dict[int, list[float]] = {0: [], 1: []}
    for _ in range(rounds):
        for k, p in enumerate((plain, lossy)):
            c0, t0 = time.thread_time(), time.perf_counter()
            p.evaluate(X)
            wall[k].append(time.perf_counter() - t0)
            cpu[k].append(time.thread_time() - c0)
    med = lambda d: (1e3 * float(np.median(d[0])), 1e3 * float(np.median(d[1])))  # noqa: E731
    return {"cpu": med(cpu), "wall": med(wall)}


def material_loss_table(repeat: int) -> None:
    """r = 0 against r = 2 cm on the paper tasks (N = 500), with the load average."""
    print(f"\nmaterial lost in bends: median ms of one evaluate(), N = 500, r = 0 and "
          f"r = 2 cm timed alternately ({3 * repeat} rounds); load average before: "
          + ", ".join(f"{v:.2f}" for v in os.getloadavg()))
    print(f"{'task':>6} {'cpu r=0':>8} {'cpu r=2':>8} {'ratio':>6} {'wall r=0':>9} "
          f"{'wall r=2':>9} {'ratio':>6}")
    for k in (1, 2, 3):
        m = material_loss_ms(paper_task(k), 500, 3 * repeat)
        (c0, c1), (w0, w1) = m["cpu"], m["wall"]
        print(f"{k:>6} {c0:>8.2f} {c1:>8.2f} {c1 / c0:>6.3f} {w0:>9.2f} {w1:>9.2f} "
              f"{w1 / w0:>6.3f}")
    print("load average after: " + ", ".join(f"{v:.2f}" for v in os.getloadavg()))


def statics_table(repeat: int) -> None:
    """g10 off (r = 2 cm) against on (10 kPa, 0.1 g/cm, 5 g) on the paper tasks, N = 500."""
    print(f"\nwrinkling check g10: median ms of one evaluate(), N = 500, r = 2 cm without "
          f"and with pressure 10 kPa, body 0.1 g/cm, tip 5 g, timed alternately "
          f"({3 * repeat} rounds); load average before: "
          + ", ".join(f"{v:.2f}" for v in os.getloadavg()))
    print(f"{'task':>6} {'cpu off':>8} {'cpu on':>8} {'ratio':>6} {'wall off':>9} "
          f"{'wall on':>9} {'ratio':>6}")
    for k in (1, 2, 3):
        off = dataclasses.replace(paper_task(k), body_radius=2.0)
        on = dataclasses.replace(off, pressure=10.0, body_mass=0.1, tip_mass=5.0)
        m = alternate_ms(off, on, 500, 3 * repeat)
        (c0, c1), (w0, w1) = m["cpu"], m["wall"]
        print(f"{k:>6} {c0:>8.2f} {c1:>8.2f} {c1 / c0:>6.3f} {w0:>9.2f} {w1:>9.2f} "
              f"{w1 / w0:>6.3f}")
    print("load average after: " + ", ".join(f"{v:.2f}" for v in os.getloadavg()))


def scaled_task(base: Task, n_targets: int, n_links: int, n_obstacles: int) -> Task:
    """Task 3 with |t|, n and |o| changed (targets and obstacles repeated / cut)."""
    targets = (base.targets * 4)[:n_targets]
    extra = wall((-150.0, -150.0), (-150.0, 150.0), radius=5.0, height=150.0)
    obstacles = (base.obstacles + extra * 8)[:n_obstacles]
    return Task(targets=targets, obstacles=obstacles, name=f"scaled-{n_targets}-{n_links}",
                n_links=n_links, length_bounds=base.length_bounds,
                angle_bounds_x=base.angle_bounds_x, angle_bounds_y=base.angle_bounds_y,
                z_limits=base.z_limits)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--material-loss-only", action="store_true",
                    help="only the r = 0 / r = 2 cm comparison")
    ap.add_argument("--statics-only", action="store_true",
                    help="only the wrinkling check off / on comparison")
    args = ap.parse_args()
    if args.material_loss_only:
        material_loss_table(args.repeat)
        return
    if args.statics_only:
        statics_table(args.repeat)
        return
    print("paper tasks: median time of one evaluate() of N random genotypes (ms)")
    print(f"{'task':>6} {'|t|':>4} {'|o|':>4} {'n_var':>6} {'N=100':>8} {'N=500':>8}"
          f" {'µs/config':>10}")
    for k in (1, 2, 3):
        p = SGRProblem(paper_task(k))
        t100 = median_ms(p, 100, args.repeat)
        t500 = median_ms(p, 500, args.repeat)
        per = 1e3 * t500 / (500 * p.n_targets)
        print(f"{k:>6} {p.n_targets:>4} {len(p.task.obstacles):>4} {p.n_var:>6} "
              f"{t100:>8.2f} {t500:>8.2f} {per:>10.2f}")
    base = paper_task(3)
    parts = numpy_partial_ms(SGRProblem(base), 500, max(3, args.repeat // 4))
    print("\npure numpy, Task 3, N = 500, three stages only (ms): "
          + ", ".join(f"{k} {v:.1f}" for k, v in parts.items())
          + f"; sum {sum(parts.values()):.1f} (the numba evaluation above does everything)")
    print("\nscaling (Task 3 geometry, extra obstacles in a far wall): ms per evaluate(),"
          " ratio to the first row, and the ratio linear growth would give")
    print(f"{'N':>6} {'|t|':>4} {'n':>4} {'|o|':>4} {'ms':>8} {'ratio':>6} {'linear':>7}")
    rows = [(500, 4, 20, 16), (250, 4, 20, 16), (1000, 4, 20, 16), (500, 8, 20, 16),
            (500, 4, 40, 16), (500, 4, 20, 32), (500, 4, 20, 64)]
    ref = None
    for N, T, n, o in rows:
        p = SGRProblem(scaled_task(base, T, n, o))
        ms = median_ms(p, N, max(5, args.repeat // 3))
        ref = ref or ms
        linear = (N / 500) * (T / 4) * (n / 20) * (o / 16)
        print(f"{N:>6} {T:>4} {n:>4} {o:>4} {ms:>8.2f} {ms / ref:>6.2f} {linear:>7.2f}")
    material_loss_table(args.repeat)
    statics_table(args.repeat)


if __name__ == "__main__":
    main()
