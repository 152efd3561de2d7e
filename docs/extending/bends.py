"""BENDS: how much a design bends, as one more objective for pymoo-sgr.

The sum of |θx| + |θy| (degrees) over every joint of every configuration as built:
fewer and gentler bends are easier to steer. Name this module in PYMOO_SGR_PLUGINS
(``PYMOO_SGR_PLUGINS=bends``) and ask for the objective by its name.
"""

import numpy as np

from pymoo_sgr import Objective, register_objective


def bends(inputs):
    """(N,) degrees: one number per design of the population.

    ``inputs.joint_angles`` is (N designs, targets, links, 2) degrees: θx and θy of each
    joint of each configuration as built (re-aimed at ε, cut at n̄).
    """
    return np.abs(inputs.joint_angles).sum(axis=(1, 2, 3))


register_objective(Objective(
    name="BENDS",
    unit="deg",
    decimals=1,
    compute=bends,
    help="the sum of |joint angles| over every configuration",
))
