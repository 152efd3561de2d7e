"""Random test tasks: a documented generator of tasks unlike the paper's, for trying a
search on tasks it was not built on (``pymoo-sgr tasks random --seed S``).

:func:`random_task` draws, from one seed, every part of a task (cm, degrees; z down):

* the link budget n (``links``, 4–17 by default) and the length bounds: lmin 10–30 cm,
  lmax 15–45 cm above it;
* the joint bounds: ±20–60° per bending axis, the two axes drawn apart, now and then
  lopsided (one side up to 40 % narrower);
* the home base at the origin, tilted by up to 30° about x and y (half of the tasks
  untilted), with the first joint fixed pointing along the base's axis;
* the z-limits: the ceiling 5–40 cm above the base, the floor 90–200 cm below it;
* 1–6 targets (``targets``) above the floor, each 30–85 % of the robot's mean reach
  (n·(lmin + lmax)/2) from the base, on any side within ±110° of +x; its approach
  direction the line from the base to the target turned by up to 60°;
* hard targets on purpose: with probability 0.3 a target is placed at 85–100 % of the
  longest reach, or below the lowest of the links' reach, or with an approach direction
  turned up to 150° (pointing back at the robot). Such tasks often have no feasible
  design: the generator makes feasible and infeasible tasks alike;
* 0–8 vertical cylinders (``cylinders``): pillars under some targets (their top 3–10 cm
  below the target, as in the paper's tasks), the rest standing on the floor between the
  base and the targets, 3–15 cm in radius, of any height up to the ceiling.

A draw that the package's task validation rejects (a target inside a cylinder or out of
any design's reach) is drawn again from the same generator, so every task returned
passes :func:`~pymoo_sgr.task.validate_task`, and the same seed always gives the same
task. Segment ends are left to the package (computed from the task).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.errors import TaskError
from ..core.validation import Problems
from .model import Cylinder, HomeBase, Target, Task
from .schema import validate_task

__all__ = ["RANDOM_LINKS", "RANDOM_TARGETS", "random_task"]

#: The default ranges (inclusive) of the number of targets and of links.
RANDOM_TARGETS = (1, 6)
RANDOM_LINKS = (4, 17)
#: At most this many cylinders per task.
RANDOM_CYLINDERS = 8
#: Draws per task before giving up (each rejected by validation is drawn again).
_ATTEMPTS = 200


def _count(p: Problems, name: str, v: object, default: tuple[int, int], least: int,
           most: int) -> tuple[int, int] | None:
    """A count or an inclusive (lo, hi) range of counts, within [least, most]."""
    if v is None:
        return default
    pair = v if isinstance(v, tuple | list) else (v, v)
    if len(pair) != 2:
        p.add(name, f"expected an integer or a (lo, hi) pair, got {v!r}")
        return None
    lo = p.integer(f"{name}", pair[0], least, most)
    hi = p.integer(f"{name}", pair[1], least, most)
    if lo is None or hi is None:
        return None
    if lo > hi:
        p.add(name, f"expected lo <= hi, got ({lo}, {hi})")
        return None
    return lo, hi


def random_task(seed: int, targets: int | tuple[int, int] | None = None,
                links: int | tuple[int, int] | None = None) -> Task:
    """A random task from ``seed`` (an integer >= 0); see the module docstring.

    targets, links: a fixed number or an inclusive (lo, hi) range (default
    :data:`RANDOM_TARGETS`, :data:`RANDOM_LINKS`; targets 1–20, links 3–40).
    """
    p = Problems(lambda probs: TaskError(probs))
    seed = p.integer("seed", seed, 0, 2**63 - 1)
    t_range = _count(p, "targets", targets, RANDOM_TARGETS, 1, 20)
    l_range = _count(p, "links", links, RANDOM_LINKS, 3, 40)
    p.raise_if_any()
    rng = np.random.default_rng(np.random.SeedSequence(int(seed)))
    for _ in range(_ATTEMPTS):
        task = _draw(rng, int(seed), t_range, l_range)
        try:
            return validate_task(task)
        except TaskError:
            continue
    raise TaskError([f"seed {seed}: no valid task in {_ATTEMPTS} draws"])  # pragma: no cover


def _rot(rx: float, ry: float) -> np.ndarray:
    a, b = math.radians(rx), math.radians(ry)
    Rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    Ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    return Rx @ Ry


def _orientation(u: np.ndarray) -> tuple[float, float]:
    """(rx, ry) deg whose approach direction Rx(rx)·Ry(ry)·e_z is the unit vector u."""
    ry = math.degrees(math.asin(max(-1.0, min(1.0, float(u[0])))))
    rx = math.degrees(math.atan2(-float(u[1]), float(u[2])))
    return round(rx, 3), round(ry, 3)


def _turned(rng: np.random.Generator, u: np.ndarray, most: float) -> np.ndarray:
    """u turned by an angle up to ``most`` degrees in a random direction."""
    e = np.cross(u, rng.normal(size=3))
    e /= np.linalg.norm(e)
    a = math.radians(rng.uniform(0.0, most))
    v = math.cos(a) * u + math.sin(a) * e
    return v / np.linalg.norm(v)


def _draw(rng: np.random.Generator, seed: int, t_range: tuple[int, int],
          l_range: tuple[int, int]) -> Task:
    n = int(rng.integers(l_range[0], l_range[1] + 1))
    lmin = round(float(rng.uniform(10.0, 30.0)), 1)
    lmax = round(lmin + float(rng.uniform(15.0, 45.0)), 1)
    bounds = []
    for _ in range(2):
        a = round(float(rng.uniform(20.0, 60.0)), 1)
        lo, hi = -a, a
        if rng.random() < 0.25:  # lopsided
            cut = round(a * float(rng.uniform(0.0, 0.4)), 1)
            lo, hi = (lo + cut, hi) if rng.random() < 0.5 else (lo, hi - cut)
        bounds.append((lo, hi))
    tilt = (0.0, 0.0) if rng.random() < 0.5 else (
        round(float(rng.uniform(-30.0, 30.0)), 1), round(float(rng.uniform(-30.0, 30.0)), 1))
    ceiling = -round(float(rng.uniform(5.0, 40.0)), 1)
    floor = round(float(rng.uniform(90.0, 200.0)), 1)
    mean_reach = n * 0.5 * (lmin + lmax)
    longest = n * lmax
    n_t = int(rng.integers(t_range[0], t_range[1] + 1))
    targets, spots = [], []
    for _ in range(n_t):
        hard = rng.random() < 0.3
        kind = int(rng.integers(3)) if hard else -1
        frac = rng.uniform(0.85, 1.0) * longest / mean_reach if kind == 0 else \
            rng.uniform(0.3, 0.85)
        dist = float(frac * mean_reach)
        z = float(rng.uniform(0.15, 0.95) * floor)
        z = min(z, 0.98 * dist)
        if kind == 1:  # close below the base, under where the links can fold back
            dist = float(rng.uniform(0.5, 1.0) * lmin)
            z = min(float(rng.uniform(0.5, 1.0) * dist), floor - 1.0)
        horiz = math.sqrt(max(dist * dist - z * z, 0.0))
        phi = math.radians(float(rng.uniform(-110.0, 110.0)))
        pos = np.array([horiz * math.cos(phi), horiz * math.sin(phi), z])
        u = pos / max(np.linalg.norm(pos), 1e-9)
        u = _turned(rng, u, 150.0 if kind == 2 else 60.0)
        targets.append(Target(tuple(round(float(c), 2) for c in pos), _orientation(u)))
        spots.append(pos)
    cylinders = []
    n_c = int(rng.integers(0, RANDOM_CYLINDERS + 1))
    for _ in range(n_c):
        r = round(float(rng.uniform(3.0, 15.0)), 1)
        if spots and rng.random() < 0.4:  # a pillar under a target
            s = spots[int(rng.integers(len(spots)))]
            top = float(s[2]) + float(rng.uniform(3.0, 10.0))
            if top >= floor:
                continue
            cylinders.append(Cylinder(round(float(s[0]), 2), round(float(s[1]), 2), floor,
                                      r, round(floor - top, 2)))
            continue
        s = spots[int(rng.integers(len(spots)))] if spots else np.array([50.0, 0.0, 0.0])
        w = float(rng.uniform(0.25, 0.8))
        x, y = w * float(s[0]), w * float(s[1])
        x += float(rng.normal(0.0, 10.0))
        y += float(rng.normal(0.0, 10.0))
        height = round(float(rng.uniform(0.2, 1.0)) * (floor - ceiling), 2)
        cylinders.append(Cylinder(round(x, 2), round(y, 2), floor, r, height))
    return Task(targets=tuple(targets), obstacles=tuple(cylinders),
                name=f"random-{seed}",
                description=f"random task of seed {seed} (pymoo-sgr tasks random)",
                n_links=n, length_bounds=(lmin, lmax), angle_bounds_x=bounds[0],
                angle_bounds_y=bounds[1], first_joint_fixed=True,
                first_joint_angle=(0.0, 0.0), home_base=HomeBase((0.0, 0.0, 0.0), tilt),
                z_limits=(ceiling, floor), body_radius=0.0)
