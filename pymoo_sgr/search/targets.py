"""One configuration at a time: the design problem split target by target.

A design's objectives are sums (LtS, LoS), means (IK, UND) and a maximum (LEN) of
per-configuration values, and its constraints and penalty are per configuration; the
configurations only share the link lengths. With the lengths held fixed, each target
is therefore a small problem of its own: :class:`TargetSplit` holds, for one
:class:`~pymoo_sgr.SGRProblem`, one single-target SGRProblem per target (same options,
the same orientation segment) and moves configurations between the two.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pymoo_sgr.problem import SGRProblem


class TargetSplit:
    """The full problem and its single-target problems.

    ``problem``: the SGRProblem of the whole task. ``subs[t]``: the SGRProblem of target
    t alone (its orientation segment fixed to the full problem's, so every number of that
    configuration is the same in both). Angle rows are (…, 2, n): θx then θy of joints
    1..n in degrees (the rows of ψ that belong to one configuration).
    """

    def __init__(self, problem: SGRProblem) -> None:
        self.problem = problem
        task = problem.task
        ends = problem.segment_ends
        self.subs = tuple(
            SGRProblem(replace(task, targets=(replace(tg, segment_end=tuple(
                float(c) for c in ends[i])),)), **problem.options)
            for i, tg in enumerate(task.targets))
        self.n_links, self.n_targets = problem.n_links, problem.n_targets
        self._length_cols = problem.psi_columns[-1]
        cols = self.subs[0].psi_columns  # the same layout for every target's problem
        self._sub_cols = (cols, cols >= 0)

    def rows(self, x: np.ndarray) -> np.ndarray:
        """Angle rows of every configuration of one x: (|t|, 2, n), and nothing else."""
        psi = self.problem.psi_from_x(x)
        return psi[:-1].reshape(self.n_targets, 2, self.n_links)

    def lengths(self, x: np.ndarray) -> np.ndarray:
        """The link lengths (n,) of one x (or (N, n) of a stack)."""
        return np.asarray(x)[..., self._length_cols]

    def assemble(self, rows: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """x of the full problem from angle rows (|t|, 2, n) and lengths (n,); stacks of
        both ((N, |t|, 2, n), (N, n)) give (N, n_var)."""
        rows, lengths = np.asarray(rows, float), np.asarray(lengths, float)
        lead = rows.shape[:-3]
        psi = np.concatenate([rows.reshape(*lead, 2 * self.n_targets, self.n_links),
                              lengths[..., None, :]], axis=-2)
        return self.problem.x_from_psi(psi)

    def sub_x(self, t: int, rows: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """x of target t's own problem from angle rows (S, 2, n) and lengths (n,) or
        (S, n): (S, n_var_t). The fixed first-joint angles in ``rows`` are not checked
        (they are left out of x)."""
        rows = np.asarray(rows, float)
        S = rows.shape[0]
        cols, mask = self._sub_cols
        X = np.empty((S, self.subs[t].n_var))
        X[:, cols[:2][mask[:2]]] = rows[:, mask[:2]]
        X[:, cols[2]] = np.broadcast_to(np.asarray(lengths, float), (S, self.n_links))
        return X

    def sub_rows(self, t: int, X: np.ndarray) -> np.ndarray:
        """Angle rows (S, 2, n) of target t's problem's X (S, n_var_t)."""
        return self.subs[t].psi_from_x(np.atleast_2d(X))[:, :2]
