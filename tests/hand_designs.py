"""A design small enough to work out on paper, shared by the plan and tolerance tests.

Four links of 20, 30, 40 and 50 cm hang straight down from the home base (every genotype
angle 0), so the nodes are at z = 0, 20, 50, 90, 140. Both targets' orientation segments
run through node 3 at (0, 0, 50), so ε = 3 for both, and joint 3 is re-aimed:

* target A = node 3 + (30, 0, 40) = (30, 0, 90): 50 cm away, so link 3 (40 cm) is fully
  everted and link 4 everts 10 cm (n̄ = 4); θε = (0, atan(30/40)) = (0, 36.87°).
* target B = (0, 0, 89.9), straight below node 3: 39.9 cm away, so link 3 everts 39.9 cm
  (n̄ = 3); θε = (0, 0).

Optionally a thin post (radius 1 cm) stands on the axis below B, its top at z = 90.2,
0.3 cm below B's tip.
"""

from __future__ import annotations

import numpy as np

from pymoo_sgr import Cylinder, SGRProblem, Target, Task, orientation_from_direction

LINKS = (20.0, 30.0, 40.0, 50.0)
NODE3 = np.array([0.0, 0.0, 50.0])
A = NODE3 + np.array([30.0, 0.0, 40.0])
B = np.array([0.0, 0.0, 89.9])
POST_TOP = 90.2
THETA_A = float(np.degrees(np.arctan2(30.0, 40.0)))  # 36.869... deg


def _through_node3(t: np.ndarray) -> Target:
    """A target approached from node 3: its orientation segment runs back through it."""
    return Target(position=tuple(t.tolist()),
                  orientation=orientation_from_direction(t - NODE3),
                  segment_end=tuple((t + 1.25 * (NODE3 - t)).tolist()))


def hand_task(post: bool = False) -> Task:
    obstacles = (Cylinder(x=0.0, y=0.0, z_base=140.0, radius=1.0,
                          height=140.0 - POST_TOP),) if post else ()
    return Task(targets=(_through_node3(A), _through_node3(B)), obstacles=obstacles,
                name="hand", n_links=4, length_bounds=(10.0, 70.0))


def hand_design(post: bool = False, **options):
    problem = SGRProblem(hand_task(post), **options)
    x = np.zeros(problem.n_var)
    x[-4:] = LINKS
    return problem.decode(x)
