"""The robust search: a design that keeps clear of the obstacles when it is built with
cutting and steering errors.

The plain search (:func:`~pymoo_sgr.search.design_robot`) lays links right along the
obstacles' surfaces, where the exact model makes them best, so a built robot hits them
often. The robust search runs the plain search on *margin tasks* — the task with every
obstacle grown by a margin that grows with its distance from the home base (the lever
arm of the steering errors) — and measures each design it finds on the task itself:

1. κ = 0 (the task as given), then κ = 1.5, 3, 4.5 (:data:`MARGIN_SCALES`): obstacle k
   is grown by m_k = κ·(σ_θ·ρ_k + σ_L) cm (σ_θ in radians, ρ_k its distance from the
   home base in cm), at most 80 % of the room between it and the home base or any
   target (so that they stay outside); the z-limits are narrowed alike (ρ: the farthest
   target). The targets keep their orientation segments.
2. Each design, decoded on the task itself, gets P(no collision) from the tolerance
   analysis with ``samples`` (10 000) copies and a seed of its own, independent of the
   search's (derived from the seed with :data:`ROBUST_SEED_TAG`).
3. The search stops at the first κ whose design is feasible with P ≥ p, or whose P is
   not above the best of the κ before it (wider margins stopped helping), and returns, of
   the feasible designs with P ≥ p found so far, the best by Rank Partitioning. When
   none reaches p, the most robust feasible one is refined
   (:mod:`~pymoo_sgr.search.robust_refine`: each target's joints turned toward fewer
   collisions, on copies of its own seed) and measured as in 2.; if that reaches p it
   is returned, else the feasible design (any design, if none is feasible) with the
   highest P, and the search says so (``meta.robust.reached`` False).
4. It also says how robust any design of the task can be at most
   (:func:`~pymoo_sgr.collision_floor.collision_floor`: targets that sit just above an
   obstacle's top get a floor under their collision probability from the first steered
   joint's errors alone): ``meta.robust.ceiling``, and the summary says when no design
   can reach p.

So it costs one to four plain searches (and a refinement of seconds) and is
deterministic for a seed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from pymoo_sgr.advice import DEFAULT_P
from pymoo_sgr.collision_floor import collision_floor
from pymoo_sgr.core.validation import Problems, show
from pymoo_sgr.problem import SGRProblem
from pymoo_sgr.robustness import DEFAULT_SAMPLES, tolerance
from pymoo_sgr.search.budget import SearchError
from pymoo_sgr.search.robust_refine import refine_robust
from pymoo_sgr.survival.rank_partitioning import Ranking, scored
from pymoo_sgr.task import Cylinder, Target, Task
from pymoo_sgr.task.model import Fabrication

#: The margin scales κ tried in turn (see the module docstring).
MARGIN_SCALES = (0.0, 1.5, 3.0, 4.5)
#: The share of the room between an obstacle and the home base or a target a margin
#: may take.
_ROOM = 0.8
#: Mixed into the seed for the tolerance estimate (independent of the search's streams).
ROBUST_SEED_TAG = 0x0B057


@dataclass(frozen=True)
class RobustSettings:
    """What "robust" means: σ_L (cm), σ_θ (deg) of the building errors, the probability
    ``p`` of no collision to reach, the copies of the estimate, and whether the last
    step turns the joints of the most robust design when no try reaches ``p``."""

    sigma_length: float
    sigma_angle: float
    p: float = DEFAULT_P
    samples: int = DEFAULT_SAMPLES
    #: when no try reaches p, refine the most robust feasible one (robust_refine)
    refine: bool = True


def resolve_robust(robust: Any, task: Task) -> RobustSettings | None:
    """None (the plain search) for None/False; for True the task's ``fabrication`` (or
    the defaults 0.5 cm, 1 deg) and p = 0.99; a mapping may give any of sigma_length,
    sigma_angle, p_no_collision, samples; a :class:`RobustSettings` as it is. One
    SearchError names a bad entry."""
    if robust is None or robust is False:
        return None
    if isinstance(robust, RobustSettings):
        return robust
    fab = task.fabrication or Fabrication()
    if robust is True:
        return RobustSettings(fab.sigma_length, fab.sigma_angle)
    p = Problems(lambda probs: SearchError(probs[0]), first=True)
    if not p.keys("robust", robust, (), ("sigma_length", "sigma_angle", "p_no_collision",
                                         "samples"), top="robust"):
        raise SearchError(f"robust: expected True, False, None or a mapping, got {show(robust)}")
    sl = p.number("robust.sigma_length", robust.get("sigma_length", fab.sigma_length),
                  minimum=0.0, magnitude="length")
    sa = p.number("robust.sigma_angle", robust.get("sigma_angle", fab.sigma_angle),
                  minimum=0.0, magnitude="angle")
    pr = p.number("robust.p_no_collision", robust.get("p_no_collision", DEFAULT_P),
                  what="a probability in (0, 1)")
    if pr is not None and not 0.0 < pr < 1.0:
        p.add("robust.p_no_collision", f"expected a probability in (0, 1), got {show(pr)}")
    n = p.integer("robust.samples", robust.get("samples", DEFAULT_SAMPLES), 10_000, "samples")
    return RobustSettings(sl, sa, pr, n)  # type: ignore[arg-type]


def _room(o: Cylinder, point: tuple[float, float, float]) -> float:
    """max(dr, dz): how far ``point`` lies outside the obstacle, measured as the grown
    cylinder sees it (a margin m < this keeps the point outside)."""
    dr = max(math.hypot(point[0] - o.x, point[1] - o.y) - o.radius, 0.0)
    ztop, zbot = o.z_range
    dz = max(ztop - point[2], point[2] - zbot, 0.0)
    return max(dr, dz)


def _distance(o: Cylinder, point: tuple[float, float, float]) -> float:
    """The distance from ``point`` to the solid cylinder (cm)."""
    dr = max(math.hypot(point[0] - o.x, point[1] - o.y) - o.radius, 0.0)
    ztop, zbot = o.z_range
    return math.hypot(dr, max(ztop - point[2], point[2] - zbot, 0.0))


def margin_task(task: Task, kappa: float, settings: RobustSettings,
                segment_ends: np.ndarray) -> Task:
    """The task with obstacles grown and z-limits narrowed by the margins of scale
    ``kappa`` (see the module docstring); targets keep ``segment_ends``."""
    if kappa == 0.0:
        return task
    per_cm = math.radians(settings.sigma_angle)
    home = task.home_base.position
    points = [home, *(t.position for t in task.targets)]
    d = task.collision_margin
    grown = []
    for o in task.obstacles:
        room = min(_room(o, p) for p in points) - d
        m = min(kappa * (per_cm * _distance(o, home) + settings.sigma_length),
                _ROOM * max(room, 0.0))
        zt, zb = o.z_range
        grown.append(Cylinder(x=o.x, y=o.y, z_base=zb + m, radius=o.radius + m,
                              height=o.height + 2 * m))
    zmin, zmax = task.z_limits
    reach = max(math.dist(home, t.position) for t in task.targets)
    mz = kappa * (per_cm * reach + settings.sigma_length)
    top = min(p[2] for p in points) - zmin - d
    bottom = zmax - max(p[2] for p in points) - d
    z_limits = (zmin + min(mz, _ROOM * max(top, 0.0)), zmax - min(mz, _ROOM * max(bottom, 0.0)))
    targets = tuple(Target(position=t.position, orientation=t.orientation,
                           segment_end=tuple(float(v) for v in segment_ends[i]))
                    for i, t in enumerate(task.targets))
    return replace(task, obstacles=tuple(grown), z_limits=z_limits, targets=targets)


def robust_seed(seed: int) -> int:
    """The tolerance estimate's seed for a search seed (independent of its streams)."""
    return int(np.random.SeedSequence([int(seed), ROBUST_SEED_TAG]).generate_state(1)[0])


def refine_seed(seed: int) -> int:
    """The seed of the refinement's copies (independent of the search's streams and of
    the tolerance estimate's)."""
    return int(np.random.SeedSequence([int(seed), ROBUST_SEED_TAG, 1]).generate_state(1)[0])


def robust_search(task: Task, settings: RobustSettings, seed: int,
                  plain: Callable[..., Any], **search: Any) -> Any:
    """The robust search (see the module docstring). ``plain`` is the plain search
    (:func:`~pymoo_sgr.search.design_robot`), called with the margin task, ``seed`` and
    ``search`` (workers, budget, progress); returns its SearchResult for the chosen
    design, decoded on ``task``, with ``meta.robust`` and the provenance of every try."""
    problem = SGRProblem(task)
    ends = problem.segment_ends
    tol_seed = robust_seed(seed)
    t0 = time.perf_counter()
    floor = collision_floor(task, settings.sigma_length, settings.sigma_angle)
    tries: list[dict[str, Any]] = []
    found: list[tuple[Any, Any, float]] = []  # (design, search result, P)
    for kappa in MARGIN_SCALES:
        result = plain(margin_task(task, kappa, settings, ends), seed=seed, **search)
        design = problem.decode(result.design.x)
        p_clear = tolerance(design, samples=settings.samples,
                            sigma_length=settings.sigma_length,
                            sigma_angle=settings.sigma_angle,
                            seed=tol_seed).p_collision_free
        before = max((f[2] for f in found), default=None)
        found.append((design, result, p_clear))
        tries.append({"margin_scale": kappa, "feasible": bool(design.feasible),
                      "p_no_collision": p_clear,
                      "objectives": {k: float(v) for k, v in design.objectives.items()},
                      "penalty": float(design.penalty),
                      "wall_time_s": result.provenance["wall_time_s"]})
        if design.feasible and p_clear >= settings.p:
            break
        if before is not None and p_clear <= before:
            break  # a wider margin did not help: the margins have done what they can
    robust = [k for k, (d, _, p) in enumerate(found) if d.feasible and p >= settings.p]
    kappas = list(MARGIN_SCALES[:len(found)])
    if not robust and settings.refine:
        feasible = [k for k, (d, _, _) in enumerate(found) if d.feasible]
        if feasible:  # the most robust feasible design, its joints turned (robust_refine)
            src = max(feasible, key=lambda k: (found[k][2], -k))
            t1 = time.perf_counter()
            x, _ = refine_robust(problem, found[src][0].x, settings.sigma_length,
                                 settings.sigma_angle, refine_seed(seed))
            if not np.array_equal(x, found[src][0].x):
                design = problem.decode(x)
                p_clear = tolerance(design, samples=settings.samples,
                                    sigma_length=settings.sigma_length,
                                    sigma_angle=settings.sigma_angle,
                                    seed=tol_seed).p_collision_free
                found.append((design, found[src][1], p_clear))
                kappas.append(MARGIN_SCALES[src])
                tries.append({"margin_scale": MARGIN_SCALES[src], "refined": True,
                              "feasible": bool(design.feasible), "p_no_collision": p_clear,
                              "objectives": {k: float(v) for k, v in
                                             design.objectives.items()},
                              "penalty": float(design.penalty),
                              "wall_time_s": round(time.perf_counter() - t1, 3)})
                robust = [len(found) - 1] if design.feasible and p_clear >= settings.p else []
    if robust:
        pick = robust[Ranking().best(None, scored(
            [np.array(list(found[k][0].objectives.values())) for k in robust],
            [found[k][0].penalty for k in robust]))]
    else:
        feasible = [k for k, (d, _, _) in enumerate(found) if d.feasible] or list(
            range(len(found)))
        pick = max(feasible, key=lambda k: (found[k][2], -k))
    design, result, p_clear = found[pick]
    wall = time.perf_counter() - t0
    info = {"sigma_length": settings.sigma_length, "sigma_angle": settings.sigma_angle,
            "p_target": settings.p, "p_no_collision": p_clear, "samples": settings.samples,
            "seed": tol_seed, "reached": bool(robust), "margin_scale": kappas[pick],
            "refined": bool(tries[pick].get("refined", False)),
            "ceiling": floor.as_dict(), "tries": tries, "wall_time_s": round(wall, 3)}
    provenance = {**result.provenance, "robust": info, "wall_time_s": round(wall, 3)}
    design = replace(design, meta={**design.meta, **result.provenance, "robust": info,
                                   "wall_time_s": round(wall, 3)})
    return replace(result, design=design, provenance=provenance)
