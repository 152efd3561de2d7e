"""SGRProblem: the soft-growing-robot design problem as a vectorised pymoo Problem."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from .core.errors import SGRError
from .core.options import RANGES
from .core.validation import MAX_ANGLE, Problems, is_integer, limit, limit_hint, show
from .design import Design, decode_design
from .model.constraints import n_constraints
from .model.evaluate import Evaluation, Scene, evaluate_population, make_scene
from .model.geometry import collision_cylinders, collision_z_limits, orientation_segments
from .model.kinematics import rotation_xy
from .model.objective_registry import ObjectiveInputs, compute_extras, resolve_extra_objectives
from .model.objectives import OBJECTIVES, TRAVEL
from .survival.rank_partitioning.key import RankKey
from .survival.rank_partitioning.penalty import OBJECTIVES_KEY, PENALTY_KEY
from .survival.rank_partitioning.survival import check_mating
from .task import Task, resolve_task, validate_task

#: Where ``SGRProblem(task, constraints=False)`` gives G on request (pymoo's "G" then has
#: no columns).
CONSTRAINTS_KEY = "sgr_G"
#: The phenotype outputs SGRProblem gives on request (per individual and target).
PHENOTYPE_KEYS = ("sgr_eps", "sgr_n_bar", "sgr_theta_eps", "sgr_l_cut", "sgr_reached")


def _threads(threads: int | str) -> int:
    if isinstance(threads, str) and threads == "auto":
        import numba

        return int(numba.config.NUMBA_NUM_THREADS)
    if not is_integer(threads) or threads < 1:  # type: ignore[operator]
        raise SGRError(f"threads: expected an integer >= 1 or 'auto', got {show(threads)}")
    return int(threads)  # type: ignore[call-overload]


def _floats(x: Any, kind: str) -> np.ndarray:
    """x as a float array, or an SGRError naming ``kind`` (strings, ragged lists, ...)."""
    try:
        return np.asarray(x, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise SGRError(f"{kind}: expected an array of numbers, got {show(x)}") from None


#: pymoo Problem keywords SGRProblem passes on (the others it sets itself).
PYMOO_KEYWORDS = ("requires_kwargs", "replace_nan_values_by", "exclude_from_serialization",
                  "callback", "strict")


def _check_keywords(kwargs: dict[str, Any]) -> None:
    """An unknown keyword is an error naming it (pymoo's Problem would keep it silently)."""
    unknown = sorted(k for k in kwargs if k not in PYMOO_KEYWORDS)
    if unknown:
        raise SGRError(f"{unknown[0]}: not an option of SGRProblem (its options: R, "
                       "fixed_in_x, round_decimals, full_sweep_at_eps, sweep_step, threads, "
                       f"travel, objectives, rank_key, constraints; passed on to pymoo's Problem: "
                       f"{', '.join(PYMOO_KEYWORDS)})")


def _options(R: Any, fixed_in_x: Any, round_decimals: Any, full_sweep_at_eps: Any,
             sweep_step: Any, travel: Any = False, rank_key: Any = False,
             constraints: Any = True, objectives: Any = ()) -> dict[str, Any]:
    """The constructor's options checked for type and range (one SGRError naming the
    first bad one); ``bool("no")`` is True, so booleans must be booleans."""
    p = Problems(lambda probs: SGRError(probs[0]), first=True)
    r, step, dec = (RANGES[k][:2] for k in ("R", "sweep_step", "round_decimals"))
    return {
        "R": p.number("R", R, minimum=r[0], maximum=r[1]),
        "fixed_in_x": p.boolean("fixed_in_x", fixed_in_x),
        "round_decimals": None if round_decimals is None else p.integer(
            "round_decimals", round_decimals, int(dec[0]), int(dec[1]), integral_float=True),
        "full_sweep_at_eps": p.boolean("full_sweep_at_eps", full_sweep_at_eps),
        "sweep_step": p.number("sweep_step", sweep_step, what="a number of degrees",
                               minimum=step[0], maximum=step[1]),
        "travel": (travel := p.boolean("travel", travel)),
        "rank_key": p.boolean("rank_key", rank_key),
        "constraints": p.boolean("constraints", constraints),
        "objectives": resolve_extra_objectives(objectives, travel),
    }


class SGRProblem(Problem):
    """The paper's 5-objective design problem, evaluated a population at a time.

    Decision vector x: for each target i in turn, the θx of its joints then
    their θy (degrees), then the n link lengths l_1..l_n shared by all configurations
    (cm). The fixed first-joint angles are left out of x by default
    (``fixed_in_x=False``: n_var = (2|t|+1)·n − 2|t|), because several pymoo operators
    divide by xu − xl; with ``fixed_in_x=True`` x is the paper's ψ flattened row by row
    (n_var = (2|t|+1)·n) and the fixed genes get collapsed bounds xl = xu.

    Objectives F (minimised, in Rank Partitioning priority order): IK (cm), LtS, UND (%),
    LoS, LEN (cm) — raw, without penalty — and, with ``travel=True``, a sixth column
    TRAVEL (cm): the total retract + grow length of the design's visiting plan (the
    open path from home, exactly :meth:`Design.visiting_plan` ``.total``); more extra
    objectives, registered ones (:mod:`pymoo_sgr.model.objective_registry`, a plugin's
    too), with ``objectives=(name, ...)``, one column each after LEN; the names are
    :attr:`objective_names`. Constraints G (≤ 0 feasible): g1..g9 of every
    target, target-major: ``G[:, 9*i + k - 1]`` is g_k of target i; a task with a
    ``pressure`` adds g10 (the robot holds its own weight without wrinkling,
    :func:`pymoo_sgr.statics`) to every target: ``G[:, 10*i + k - 1]``.
    Extra outputs: the static penalty ``sgr_penalty`` (N,) = R·Σ terms, always
    (the ranking reads it from each individual), and, only when asked for, the phenotype
    (:data:`PHENOTYPE_KEYS`): ``sgr_eps`` and ``sgr_n_bar`` (N, |t|) 1-based node/link
    numbers, ``sgr_theta_eps`` (N, |t|, 2) deg, ``sgr_l_cut`` (N, |t|) cm, ``sgr_reached``
    (N, |t|) — e.g. ``evaluate(X, return_values_of=["F", *SGRProblem.PHENOTYPE_KEYS],
    return_as_dictionary=True)`` or ``Evaluator(evaluate_values_of=["F", "G", "sgr_eps"])``
    (pymoo returns every output as float64); an optimisation stores just F, G and
    ``sgr_penalty`` on each individual. :meth:`evaluation` returns all of it typed.

    A task with ``body_radius`` r > 0 is evaluated with the material lost in bends
    (:mod:`pymoo_sgr.model.material_loss`): x still holds material link lengths, but every
    distance (nodes, IK, re-aim, growth, UND, collisions, steering) uses the effective
    lengths the bends leave; ``sgr_l_cut`` and LEN stay material (what to cut). Its
    collision checks (g7, g8) keep the body, and the task's ``clearance`` on top, away
    from the obstacles and the z-limits (:attr:`~pymoo_sgr.Task.collision_margin`).

    Options:
        R: static penalty weight (paper: 100).
        travel: add the sixth objective TRAVEL (default False: the paper's five); the
            same as ``objectives=("TRAVEL",)``.
        objectives: extra objectives by name, in order, each one more column of F after
            LEN (default none): ``"TRAVEL"`` or a plugin's (see "Extending pymoo-sgr" in
            the docs). An unknown name is an error listing the registered ones.
        rank_key: present Rank Partitioning as one number (default False): F is then one
            column (``n_obj == 1``), a key that orders designs exactly as the paper's Rank
            Partitioning with the static penalty (see
            :class:`~pymoo_sgr.survival.rank_partitioning.RankKey` for its resolution), so
            that pymoo's own single-objective algorithms (DE, PSO, CMAES, GA, ...) rank by
            it. The five objectives stay available as ``sgr_objectives`` (N, 5) on every
            individual (and from :meth:`decode`, ``return_values_of``); not with
            ``travel=True`` or any extra objective.
        constraints: give pymoo the constraints G (default True). With False the problem
            has no constraints for pymoo (``n_ieq_constr == 0``), so the static penalty
            inside the objectives is the only constraint handling, as in the paper (pymoo's
            algorithms otherwise put feasible designs first and compare infeasible ones by
            their summed violation); G stays available as ``sgr_G`` through
            ``return_values_of``, and from :meth:`evaluation` and :meth:`decode`.
        fixed_in_x: keep the fixed first-joint angles in x (see above).
        round_decimals: round node–segment distances to this many decimals before
            choosing ε, as the original does (3); None for exact distances.
        full_sweep_at_eps: check the whole steering sweep toward the re-aimed link at
            joint ε (g8); the original checks only the straight stub (default False).
        sweep_step: angular step of the steering sweep in degrees (3).
        threads: numba threads that share the population's evaluation: 1 (default, the
            calling thread only), an integer, or ``"auto"`` (numba's thread count, one per
            core unless NUMBA_NUM_THREADS says otherwise). Results do not depend on it.
            More than one starts numba's threading layer; GNU OpenMP's is not fork-safe,
            so start child processes with "spawn" (as dask does) when using it.
    """

    def __init__(
        self,
        task: Task | str,
        R: float = 100.0,
        fixed_in_x: bool = False,
        round_decimals: int | None = 3,
        full_sweep_at_eps: bool = False,
        sweep_step: float = 3.0,
        threads: int | str = 1,
        travel: bool = False,
        rank_key: bool = False,
        constraints: bool = True,
        objectives: tuple[str, ...] | list[str] = (),
        **kwargs: Any,
    ) -> None:
        _check_keywords(kwargs)
        task = validate_task(resolve_task(task))
        opts = _options(R, fixed_in_x, round_decimals, full_sweep_at_eps, sweep_step, travel,
                        rank_key, constraints, objectives)
        if opts["rank_key"] and opts["objectives"]:
            raise SGRError("rank_key: Rank Partitioning as one number covers the paper's five "
                           "objectives; it cannot be combined with travel=True or another "
                           f"extra objective ({', '.join(opts['objectives'])})")
        #: The extra objectives, in F's column order after LEN (TRAVEL, a plugin's, ...).
        self.extra_objectives: tuple[str, ...] = opts["objectives"]
        #: TRAVEL is one of them.
        self.travel: bool = TRAVEL in self.extra_objectives
        #: F is Rank Partitioning's one-number key (see the ``rank_key`` option).
        self.rank_key: bool = opts["rank_key"]
        #: pymoo sees the constraints G (see the ``constraints`` option).
        self.constraints: bool = opts["constraints"]
        self._key = RankKey.of_task(task)
        #: The objectives' names in F's column order.
        self.objective_names: tuple[str, ...] = (*OBJECTIVES, *self.extra_objectives)
        self.threads = _threads(threads)
        self.task = task
        self.R = opts["R"]
        self.fixed_in_x = opts["fixed_in_x"]
        self.round_decimals = opts["round_decimals"]
        self.full_sweep_at_eps = opts["full_sweep_at_eps"]
        self.sweep_step = opts["sweep_step"]

        n, T = task.n_links, task.n_targets
        self.n_links, self.n_targets = n, T
        self._ends = orientation_segments(task)
        self._scene = make_scene(
            targets=np.array([t.position for t in task.targets], dtype=float),
            ends=self._ends, cyls=collision_cylinders(task),
            home_position=np.asarray(task.home_base.position, dtype=float),
            home_rotation=rotation_xy(*task.home_base.orientation),
            bounds=np.array([*task.angle_bounds_x, *task.angle_bounds_y], dtype=float),
            lmin=task.length_bounds[0], zlim=collision_z_limits(task),
            penalty_weight=self.R, round_decimals=self.round_decimals,
            full_sweep=self.full_sweep_at_eps, sweep_step=self.sweep_step,
            body_radius=task.body_radius, pressure=task.pressure,
            body_mass=task.body_mass, tip_mass=task.tip_mass)

        # ψ bounds, then the mask of ψ entries that are decision variables
        lo = np.empty((2 * T + 1, n))
        hi = np.empty((2 * T + 1, n))
        lo[0:2 * T:2], hi[0:2 * T:2] = task.angle_bounds_x
        lo[1:2 * T:2], hi[1:2 * T:2] = task.angle_bounds_y
        lo[-1], hi[-1] = task.length_bounds
        self._psi_fixed = np.zeros((2 * T + 1, n), dtype=bool)
        if task.first_joint_fixed:
            self._psi_fixed[:-1, 0] = True
            fx, fy = task.first_joint_angle
            lo[0:2 * T:2, 0] = hi[0:2 * T:2, 0] = fx
            lo[1:2 * T:2, 0] = hi[1:2 * T:2, 0] = fy
        self._psi_lo = lo
        self._in_x = np.ones_like(self._psi_fixed) if self.fixed_in_x else ~self._psi_fixed
        # the kernel's map of ψ to the columns of x (−1: the fixed value from _psi_lo),
        # and the trivial map for a flattened ψ
        self._src_x = np.full(lo.shape, -1, dtype=np.int64)
        self._src_x[self._in_x] = np.arange(int(self._in_x.sum()))
        self._src_psi = np.arange(lo.size, dtype=np.int64).reshape(lo.shape)
        kwargs.setdefault("requires_kwargs", True)  # pymoo then hands _evaluate the algorithm
        super().__init__(
            n_var=int(self._in_x.sum()),
            n_obj=1 if self.rank_key else len(self.objective_names),
            n_ieq_constr=n_constraints(task.checks_wrinkling) * T if self.constraints else 0,
            xl=lo[self._in_x],
            xu=hi[self._in_x],
            vtype=float,
            **kwargs,
        )

    # --- x <-> ψ -----------------------------------------------------------------------
    def psi_from_x(self, x: np.ndarray) -> np.ndarray:
        """ψ ((2|t|+1) × n, deg and cm) of one x (n_var,) or a stack (N, n_var)."""
        x = _floats(x, "x")
        if x.ndim not in (1, 2) or x.shape[-1] != self.n_var:
            raise SGRError(f"x: expected shape ({self.n_var},) or (N, {self.n_var}), "
                           f"got {x.shape}")
        lead = x.shape[:-1]
        if self._in_x.all():
            return x.reshape(*lead, *self._psi_lo.shape).copy()
        # x = ψ row by row without the fixed first-joint column of the 2|t| angle rows
        rows, n = self._psi_lo.shape
        psi = np.empty((*lead, rows, n))
        psi[..., :-1, 0] = self._psi_lo[:-1, 0]
        psi[..., :-1, 1:] = x[..., :(rows - 1) * (n - 1)].reshape(*lead, rows - 1, n - 1)
        psi[..., -1, :] = x[..., (rows - 1) * (n - 1):]
        return psi

    def x_from_psi(self, psi: np.ndarray) -> np.ndarray:
        """x of one ψ ((2|t|+1) × n) or a stack (N, 2|t|+1, n).

        Fixed first-joint angles that are left out of x must equal the task's fixed
        value; a different value raises SGRError instead of being dropped silently.
        """
        psi = np.asarray(psi, dtype=float)
        shape = self._psi_lo.shape
        if psi.shape[-2:] != shape or psi.ndim not in (2, 3):
            raise SGRError(f"psi: expected shape {shape} or (N, *{shape}), got {psi.shape}")
        dropped = self._psi_fixed & ~self._in_x
        if np.any(psi[..., dropped] != self._psi_lo[dropped]):
            raise SGRError("psi: the first-joint angles (column 1) differ from the task's "
                           f"fixed first_joint_angle {tuple(self.task.first_joint_angle)}")
        return psi[..., self._in_x].copy()

    # --- evaluation --------------------------------------------------------------------
    def _run(self, x: np.ndarray, src: np.ndarray, nodes: bool) -> Evaluation:
        return evaluate_population(x, src, self._psi_lo, self._scene, store_nodes=nodes,
                                   threads=self.threads)

    def evaluate_psi(self, psi: np.ndarray, nodes: bool = True) -> Evaluation:
        """Every result (see ``Evaluation``) for a stack of ψ (N, 2|t|+1, n), first-joint
        angles as given; ``nodes=False`` leaves ``Evaluation.nodes`` None. ψ is checked
        as x is (see :meth:`_check_x`)."""
        return self._run(self._check_x(psi, "psi"), self._src_psi, nodes)

    #: The phenotype outputs (see the class docstring).
    PHENOTYPE_KEYS = PHENOTYPE_KEYS

    def evaluation(self, X: np.ndarray) -> Evaluation:
        """Every result of the evaluation kernel (see ``Evaluation``: F, G, penalty and the
        phenotype with its integer and boolean fields typed) for X (n_var,) or (N, n_var).
        """
        x = _floats(X, "x")
        return self._run(self._check_x(x[None] if x.ndim == 1 else x), self._src_x,
                         nodes=False)

    def _check_x(self, x: Any, kind: str = "x") -> np.ndarray:
        """x (N, n_var) — or with ``kind="psi"`` a stack of ψ (N, 2|t|+1, n) — as a float
        matrix for the kernel (ψ flattened row by row), checked: every entry finite,
        joint angles within ±360°, link lengths positive and within the ``length`` limit.
        The one check of every evaluation path (evaluate, evaluate_psi, decode).

        Raises:
            SGRError: naming the entry, e.g. ``x[1, 4]: not a finite number (nan)``.
        """
        a = _floats(x, kind)
        if kind == "psi":
            if a.ndim != 3 or a.shape[1:] != self._psi_lo.shape:
                raise SGRError(f"psi: expected shape (N, *{self._psi_lo.shape}), "
                               f"got {a.shape}")
            a, src = a.reshape(a.shape[0], -1), self._src_psi
        elif a.ndim != 2 or a.shape[1] != self.n_var:
            raise SGRError(f"x: expected shape (N, {self.n_var}), got {a.shape}")
        else:
            src = self._src_x
        n = self.n_links

        def where(i: int, j: int) -> str:
            return f"x[{i}, {j}]" if kind == "x" else f"psi[{i}, {j // n}, {j % n}]"

        big = limit("length")
        lo, hi = self._entry_bounds(kind, src, a.shape[1], big)
        if ((a >= lo) & (a <= hi)).all():  # one pass; NaN fails it too
            return a
        # something is off: find the first problem, in the order of the messages below
        bad = ~np.isfinite(a)
        if bad.any():
            i, j = np.argwhere(bad)[0]
            raise SGRError(f"{where(i, j)}: not a finite number ({float(a[i, j])!r}); "
                           f"{int(bad.sum())} such entries in the population")
        lens = a[:, src[-1]]
        if not ((lens > 0) & (lens <= big)).all():
            i, j = np.argwhere((lens <= 0) | (lens > big))[0]
            what = "is not positive" if lens[i, j] <= 0 else (
                f"is longer than {big:g} cm ({limit_hint('length')})")
            raise SGRError(f"{kind}[{i}]: link length l_{j + 1} = {float(lens[i, j])!r} cm "
                           f"{what}")
        cols = src[:-1][src[:-1] >= 0]
        far = np.abs(a[:, cols]) > MAX_ANGLE
        if far.any():
            i, k = np.argwhere(far)[0]
            raise SGRError(f"{where(i, int(cols[k]))}: joint angle {float(a[i, cols[k]])!r} "
                           f"deg is larger in magnitude than {MAX_ANGLE:g} deg")
        return a

    def _entry_bounds(self, kind: str, src: np.ndarray, width: int, big: float
                      ) -> tuple[np.ndarray, np.ndarray]:
        """Per column of the kernel's matrix: the least and the largest value
        :meth:`_check_x` accepts (angles within ±MAX_ANGLE, lengths in (0, big]), cached
        per kind and length limit."""
        key = (kind, width, big)
        cache = self.__dict__.setdefault("_bounds_cache", {})
        if key not in cache:
            lo, hi = np.full(width, -MAX_ANGLE), np.full(width, MAX_ANGLE)
            lens = src[-1][src[-1] >= 0]
            lo[lens], hi[lens] = np.nextafter(0.0, 1.0), big
            cache.clear()
            cache[key] = (lo, hi)
        return cache[key]

    @property
    def scene(self) -> Scene:
        """The task and the options as the evaluation kernel sees them (``evaluate.Scene``)."""
        return self._scene

    @property
    def psi_columns(self) -> np.ndarray:
        """(2|t|+1, n) integers: the column of x holding each entry of ψ, −1 where the entry
        is a fixed first-joint angle left out of x (see :meth:`psi_from_x`)."""
        return self._src_x.copy()

    @property
    def segment_ends(self) -> np.ndarray:
        """(|t|, 3) cm: the far end of each target's orientation segment (its
        ``segment_end``, or the one computed from the task)."""
        return self._ends.copy()

    @property
    def options(self) -> dict[str, Any]:
        """The constructor options that define the results (besides the task; ``threads``
        only changes the speed)."""
        return {"R": self.R, "fixed_in_x": self.fixed_in_x,
                "round_decimals": self.round_decimals,
                "full_sweep_at_eps": self.full_sweep_at_eps, "sweep_step": self.sweep_step,
                **self._objective_options()}

    def _objective_options(self) -> dict[str, Any]:
        """The extra objectives as options: ``travel: true`` for TRAVEL alone (as files
        of earlier versions have it), else ``objectives: [...]``; nothing for none."""
        extras = self.extra_objectives
        if extras == (TRAVEL,):
            return {"travel": True}
        return {"objectives": list(extras)} if extras else {}

    def _objectives(self, x: np.ndarray, ev: Evaluation) -> np.ndarray:
        """F of x (N, n_var) from its evaluation: the kernel's five, then the extra
        objectives' columns (each computed for the whole population)."""
        if not self.extra_objectives:
            return ev.F
        inputs = ObjectiveInputs(x=x, psi=self.psi_from_x(x), evaluation=ev, problem=self)
        return np.column_stack([ev.F, *compute_extras(self.extra_objectives, inputs)])

    def _evaluate(self, x: np.ndarray, out: dict, *args: Any, algorithm: Any = None,
                  **kwargs: Any) -> None:
        """F, G and the static penalty always; the phenotype outputs only when asked for
        (pymoo hands ``_evaluate`` an ``out`` keyed by what was requested). An algorithm
        whose mating cannot compare five objectives is stopped here, before any work
        (see :func:`~pymoo_sgr.survival.rank_partitioning.check_mating`)."""
        check_mating(algorithm)
        ev = self.evaluation(x)
        F = self._objectives(x, ev)
        out[PENALTY_KEY] = ev.penalty
        if self.rank_key:
            out["F"], out[OBJECTIVES_KEY] = self._key(F, ev.penalty)[:, None], F
        else:
            out["F"] = F
        if self.constraints:
            out["G"] = ev.G
        elif CONSTRAINTS_KEY in out:
            out[CONSTRAINTS_KEY] = ev.G
        for key, field in zip(PHENOTYPE_KEYS, ("eps", "nbar", "theta_eps", "l_cut",
                                               "reached"), strict=True):
            if key in out:  # typed copies, made only when asked for
                out[key] = getattr(ev, field)

    def decode(self, x: np.ndarray) -> Design:
        """The Design of one decision vector: everything a person needs to build it."""
        x = _floats(x, "x")
        if x.ndim != 1:
            raise SGRError(f"x: decode takes one decision vector ({self.n_var},), "
                           f"got shape {x.shape}")
        ev = self._run(self._check_x(x[None]), self._src_x, nodes=True)
        F = self._objectives(x[None], ev)[0]
        return decode_design(self.task, x, self.psi_from_x(x), ev, self._ends,
                             problem=self.options,
                             objectives=dict(zip(self.objective_names, map(float, F),
                                                 strict=True)))
