"""Trunk sharing: a mutation that lets configurations share their first joints' angles.

Between two targets the robot retracts to the first joint where the two configurations
differ (see :mod:`pymoo_sgr.model.plan`). Random continuous angles never coincide, so with the
paper's operators every move retracts to joint 2 and the order of the targets hardly
matters. This operator copies the angles (θx and θy) of joints 1..m of one configuration
(the donor) into some of the others, so that they share links 1..m as long as they evert
them and re-aim only after joint m. An option beside the paper's operators, not one of
them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pymoo.core.mutation import Mutation

from pymoo_sgr.operators.mutation.random_reset import RandomResetMutation
from pymoo_sgr.operators.schedule import OperatorSettingsError


def _int(name: str, v: Any, least: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < least:
        raise OperatorSettingsError(f"{name} must be an integer >= {least}, got {v!r}")
    return int(v)


def _probability(name: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not 0 <= v <= 1:
        raise OperatorSettingsError(f"{name} must be a number in [0, 1], got {v!r}")
    return float(v)


#: How trunk sharing picks the configurations that take the donor's trunk.
PAIRINGS = ("random", "nearest")


def share_trunks(psi: NDArray, random_state: np.random.Generator, max_depth: int = 5,
                 p_join: float = 0.5, pairing: str = "random") -> NDArray:
    """ψ (N, 2|t|+1, n) with, in each individual, a trunk shared (a copy).

    Per individual: a donor target d and a depth m uniform in 2..min(max_depth, n). With
    ``pairing="random"`` each other target joins with probability ``p_join`` (at least
    one does); with ``"nearest"`` the one target whose joints 1..m are nearest the
    donor's (the least change) joins. The joining targets get the donor's θx and θy of
    joints 1..m. Joint 1 is copied too (it is the same anyway when the task fixes it).
    With one target nothing changes. All draws from ``random_state``.
    """
    if pairing not in PAIRINGS:
        raise OperatorSettingsError(f"pairing must be one of {PAIRINGS}, got {pairing!r}")
    max_depth, p_join = _int("max_depth", max_depth, 2), _probability("p_join", p_join)
    psi = np.array(psi, dtype=float)
    N, rows, n = psi.shape
    T = (rows - 1) // 2
    if T < 2 or n < 2 or N == 0:
        return psi
    donor = random_state.integers(0, T, N)
    depth = random_state.integers(2, min(max_depth, n) + 1, N)
    k = np.arange(N)
    angles = psi[:, :2 * T].reshape(N, T, 2, n)             # (θx, θy) rows per target
    trunk = angles[k, donor]                                  # (N, 2, n)
    within = np.arange(n) < depth[:, None, None, None]        # joints 1..m (N, 1, 1, n)
    if pairing == "random":
        join = random_state.random((N, T)) < p_join
        one = (donor + random_state.integers(1, T, N)) % T  # a target other than the donor
    else:
        dist = (((angles - trunk[:, None]) ** 2) * within).sum(axis=(2, 3))
        dist[k, donor] = np.inf
        join = np.zeros((N, T), dtype=bool)
        one = np.argmin(dist, axis=1)
    join[k, one] = True
    join[k, donor] = False
    mask = join[:, :, None, None] & within
    psi[:, :2 * T] = np.where(mask, trunk[:, None], angles).reshape(N, 2 * T, n)
    return psi


class TrunkSharingMutation(Mutation):
    """The paper's mutation, then trunk sharing on some of the offspring.

    Each offspring first goes through ``mutation`` (default: the paper's
    :class:`RandomResetMutation` with the dynamic probability); then, with probability
    ``prob``, one of its configurations (the donor, at random) lends the angles of its
    joints 1..m (m uniform in 2..``max_depth``) to each other configuration with
    probability ``p_join`` (at least one; ``pairing="random"``) or to the one nearest it
    in those joints (``pairing="nearest"``, the smallest change), see
    :func:`share_trunks`. Configurations that
    share joints 1..m share links 1..m as built (while they evert them and re-aim after
    joint m), so moving between their targets retracts only past joint m: a shorter
    visiting plan. On the paper's tasks good designs re-aim at joint 3-5, hence the
    default depth of at most 5.

    Needs an :class:`~pymoo_sgr.SGRProblem` (its ``psi_from_x`` / ``x_from_psi`` give
    the genes' layout). ``last_prob`` is the inner mutation's (what the log records as
    p_mut).
    """

    def __init__(self, prob: float = 0.5, mutation: Mutation | None = None,
                 max_depth: int = 5, p_join: float = 0.5, pairing: str = "random",
                 **kwargs: Any) -> None:
        prob, p_join = _probability("prob", prob), _probability("p_join", p_join)
        if mutation is not None and not isinstance(mutation, Mutation):
            raise OperatorSettingsError(f"mutation must be a pymoo Mutation, got "
                                        f"{type(mutation).__name__}")
        if pairing not in PAIRINGS:
            raise OperatorSettingsError(f"pairing must be one of {PAIRINGS}, got {pairing!r}")
        super().__init__(prob=prob, **kwargs)
        self.mutation = RandomResetMutation(prob="dynamic") if mutation is None else mutation
        self.max_depth = _int("max_depth", max_depth, 2)
        self.p_join = p_join
        self.pairing = pairing

    @property
    def last_prob(self) -> float | None:
        """The inner mutation's probability used last (None before the first call)."""
        return getattr(self.mutation, "last_prob", None)

    def do(self, problem: Any, pop: Any, inplace: bool = True, *args: Any,
           random_state: Any = None, **kwargs: Any) -> Any:
        if not (hasattr(problem, "psi_from_x") and hasattr(problem, "x_from_psi")):
            raise OperatorSettingsError("trunk sharing needs an SGRProblem (psi_from_x, "
                                        "x_from_psi)")
        pop = self.mutation.do(problem, pop, inplace, *args, random_state=random_state,
                               **kwargs)
        return super().do(problem, pop, True, *args, random_state=random_state, **kwargs)

    def _do(self, problem: Any, X: NDArray, *args: Any, random_state: Any = None,
            **kwargs: Any) -> NDArray:
        X = np.asarray(X, dtype=float)
        if len(X) == 0:
            return X
        psi = share_trunks(problem.psi_from_x(X), random_state, self.max_depth, self.p_join,
                           self.pairing)
        return problem.x_from_psi(psi)
