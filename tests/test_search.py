"""The search (pymoo_sgr.search): the landing move by hand, determinism for a seed (one
worker or two), a refinement that never makes a design worse, and the command line's
default path end to end with the tiny budget."""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import math

import numpy as np
import pytest
from pymoo.core.callback import Callback
from pymoo.core.evaluator import Evaluator
from pymoo.core.population import Population
from pymoo.optimize import minimize
from scipy.optimize import brentq

from conftest import run_cli
from pymoo_sgr import Cylinder, Ranking, SGRProblem, Target, Task, load_design, paper_task
from pymoo_sgr.model.material_loss import bend_length
from pymoo_sgr.search import (
    LOG_FIELDS,
    ReachSampler,
    SamplerBudget,
    SearchBudget,
    SearchError,
    TargetSplit,
    TargetwiseRefinement,
    design_robot,
)
from pymoo_sgr.search.landing import FIXED_JOINT, LANDED, NO_CROSSING, OUT_OF_BOUNDS, land
from pymoo_sgr.survival.rank_partitioning import PENALTY_KEY


def _line_task(bounds=(-60.0, 60.0), obstacles=(), **kwargs) -> Task:
    """One target at (60, 0, 60) whose segment runs along x to (−60, 0, 60); 3 links."""
    return Task(targets=(Target((60.0, 0.0, 60.0), (0.0, 90.0), (-60.0, 0.0, 60.0)),),
                obstacles=tuple(obstacles), n_links=3, angle_bounds_x=bounds,
                angle_bounds_y=bounds, name="line", **kwargs)


def _x(problem, lengths, angles=None):
    psi = np.zeros((3, 3))
    psi[-1] = lengths
    if angles is not None:
        psi[:2] = angles
    return problem.x_from_psi(psi)[None]


def test_landing_by_hand():
    # node 2 = (0, 0, 30); link 2 of 50 cm reaches the line z = 60 at x = ±40 (3-4-5):
    # θy = ±atan(4/3), at τ = 1/6 (nearer the target) and 5/6 of the segment
    problem = SGRProblem(_line_task())
    x = _x(problem, [30.0, 50.0, 40.0])
    for tau, sign in ((0.2, 1.0), (0.7, -1.0)):
        X, status = land(problem, x, 3, tau=tau)
        assert status[0, 0] == LANDED
        psi = problem.psi_from_x(X[0])
        assert psi[0, 1] == 0.0
        assert psi[1, 1] == pytest.approx(sign * math.degrees(math.atan(4 / 3)), abs=1e-12)
        ev = problem.evaluation(X)
        assert ev.eps[0, 0] == 3 and ev.ik[0, 0] == 0.0
        np.testing.assert_array_equal(np.delete(X[0], [0, 2]), np.delete(x[0], [0, 2]))
    # within ±45° neither crossing is allowed; a 20 cm link does not reach the line
    assert land(SGRProblem(_line_task((-45.0, 45.0))), x, 3)[1][0, 0] == OUT_OF_BOUNDS
    assert land(problem, _x(problem, [30.0, 25.0, 40.0]), 3)[1][0, 0] == NO_CROSSING
    # node 2 would need the fixed first joint; node 0 means "leave it"
    X, status = land(problem, x, np.array([[2]]))
    assert status[0, 0] == FIXED_JOINT and (X == x).all()
    assert (land(problem, x, 0)[0] == x).all()


def test_landing_off_the_segment_and_with_two_joints():
    problem = SGRProblem(_line_task())
    x = _x(problem, [30.0, 50.0, 40.0])
    X, status = land(problem, x, 3, tau=0.2, offset=1.5, omega=0.3)
    assert status[0, 0] == LANDED and problem.evaluation(X).ik[0, 0] == 1.5
    # two joints: node 4 onto the segment point at τ = 0.3 (x = 24), at any φ where the
    # joints allow it
    x = _x(problem, [30.0, 20.0, 20.0])
    for phi in np.linspace(0.0, 6.0, 13):
        X, status = land(problem, x, 4, joints=2, tau=0.3, phi=phi)
        assert status[0, 0] == LANDED
        nodes = problem.decode(X[0]).configurations[0].nodes
        np.testing.assert_allclose(nodes[3], [24.0, 0.0, 60.0], atol=1e-9)


@pytest.mark.parametrize("task_id", [1, 3])
def test_landing_random_designs_keeps_everything_else(task_id):
    problem = SGRProblem(paper_task(task_id))
    rng = np.random.default_rng(task_id)
    X = problem.xl + (problem.xu - problem.xl) * rng.random((300, problem.n_var))
    ev = problem.evaluation(X)
    X2, status = land(problem, X, ev.eps)
    ok = status == LANDED
    assert ok.any()
    ev2 = problem.evaluation(X2)
    assert (ev2.ik[ok] == 0.0).all() and (ev2.eps[ok] == ev.eps[ok]).all()
    split = TargetSplit(problem)
    for i in range(0, 300, 37):  # only the two angles of joint ε−1 change, where landed
        changed = split.rows(X2[i]) != split.rows(X[i])
        for t in range(problem.n_targets):
            cols = np.flatnonzero(changed[t].any(axis=0))
            assert set(cols) <= ({ev.eps[i, t] - 2} if ok[i, t] else set())
    np.testing.assert_array_equal(split.lengths(X2), split.lengths(X))


def test_landing_with_material_lost_in_bends_by_hand():
    # r = 2 cm: link 1 runs straight (node 2 = (0, 0, 30)); link 2 of 50 cm material,
    # bent by θy, reaches b(θy, 50, 2), so node 3 is on the line z = 60 where
    # b(θ, 50, 2)·cos θ = 30 — solved here by bisection, by the landing in closed form
    # plus its fixed-point iteration
    problem = SGRProblem(_line_task(body_radius=2.0))
    x = _x(problem, [30.0, 50.0, 40.0])
    theta = math.degrees(brentq(lambda a: bend_length(math.degrees(a), 50.0, 2.0)
                                * math.cos(a) - 30.0, 0.1, 1.4, xtol=1e-15))
    assert theta < math.degrees(math.atan(4 / 3)) - 1.0  # the shorter reach bends less
    for tau, sign in ((0.2, 1.0), (0.7, -1.0)):
        X, status = land(problem, x, 3, tau=tau)
        assert status[0, 0] == LANDED
        psi = problem.psi_from_x(X[0])
        assert psi[0, 1] == 0.0 and psi[1, 1] == pytest.approx(sign * theta, abs=1e-9)
        ev = problem.evaluation(X)
        assert ev.eps[0, 0] == 3 and ev.ik[0, 0] == 0.0
        node = problem.decode(X[0]).configurations[0].nodes[2]
        np.testing.assert_allclose(node[2], 60.0, atol=1e-10)
    # two joints: node 4 onto the segment point at τ = 0.4 (x = 12); both links' lengths
    # are what their own bends leave
    x = _x(problem, [30.0, 20.0, 20.0])
    landed = 0
    for phi in np.linspace(0.0, 6.0, 13):
        X, status = land(problem, x, 4, joints=2, tau=0.4, phi=phi)
        if status[0, 0] == LANDED:
            landed += 1
            nodes = problem.decode(X[0]).configurations[0].nodes
            np.testing.assert_allclose(nodes[3], [12.0, 0.0, 60.0], atol=1e-10)
    assert landed >= 8


@pytest.mark.parametrize("task_id", [1, 3])
def test_landing_with_material_lost_in_bends_is_exact(task_id):
    """With body radius 2 cm the landed node lies on its segment (or at the offset asked)
    as the evaluation builds the robot: for the sampler's samples, as the search lands
    them, and for random designs, of which only the landed joint's two angles change."""
    problem = SGRProblem(dataclasses.replace(paper_task(task_id), body_radius=2.0))
    split = TargetSplit(problem)
    sampler = ReachSampler(split, 1, SamplerBudget(per_dim=80, cap=600, span=2))
    L = np.r_[25.0, 42.0, 70.0, 66.0, np.full(problem.n_links - 4, 40.0)]
    landed = {0.0: [0, 0], 1.25: [0, 0]}  # landings, of which node k is node ε
    for t, sub in enumerate(split.subs):
        for k in range(sampler.first_node(t, L), sampler.first_node(t, L) + 3):
            X = split.sub_x(t, sampler.samples(k)[0], L)
            for offset, count in landed.items():
                Xk, status = land(sub, X, k, offset=offset)
                ev = sub.evaluation(Xk[status[:, 0] == LANDED])
                on = ev.eps[:, 0] == k  # with an offset an earlier node may be nearer
                assert (ev.ik[on, 0] == offset).all()
                count[0] += len(on)
                count[1] += on.sum()
    assert landed[0.0][0] >= 40 and landed[0.0][1] == landed[0.0][0]
    assert landed[1.25][1] > 0.5 * landed[1.25][0] >= 20
    rng = np.random.default_rng(task_id)
    X = problem.xl + (problem.xu - problem.xl) * rng.random((1000, problem.n_var))
    nodes = rng.integers(3, 8, (1000, problem.n_targets))
    X2, status = land(problem, X, nodes)
    ok = status == LANDED
    ev = problem.evaluation(X2)
    assert ok.sum() >= 10 and (ev.ik[ok] == 0.0).all() and (ev.eps[ok] == nodes[ok]).all()
    for i in range(1000):
        changed = split.rows(X2[i]) != split.rows(X[i])
        for t in range(problem.n_targets):
            cols = np.flatnonzero(changed[t].any(axis=0))
            assert set(cols) <= ({nodes[i, t] - 2} if ok[i, t] else set())


def test_first_node_counts_what_the_bends_leave():
    # the fixed first joint bends link 1 by 30°: with r = 2 it reaches b(30°, 30, 2)
    # = 29.0012 cm, so links 1 and 2 (30 and 30.5 cm) no longer carry node 3 as far as
    # the segment (60 cm from the home base); without loss they do
    def first(r):
        task = _line_task(first_joint_angle=(30.0, 0.0), body_radius=r)
        return ReachSampler(TargetSplit(SGRProblem(task)), 1).first_node(0, lengths)

    lengths = np.array([30.0, 30.5, 40.0])
    assert bend_length(30.0, 30.0, 2.0) + 30.5 < 60.0 < 60.5
    assert (first(0.0), first(2.0)) == (3, 4)


def _landing_digest(task_id: int) -> str:
    problem = SGRProblem(paper_task(task_id))
    rng = np.random.default_rng(10 + task_id)
    N, T = 400, problem.n_targets
    X = problem.xl + (problem.xu - problem.xl) * rng.random((N, problem.n_var))
    nodes = rng.integers(3, 9, (N, T))
    h = hashlib.sha256()
    for kw in ({}, {"tau": rng.random((N, T))},
               {"offset": rng.random((N, T)), "omega": 6.0 * rng.random((N, T))},
               {"offset": rng.random((N, T))},
               {"joints": 2, "tau": rng.random((N, T)), "phi": 6.0 * rng.random((N, T))}):
        X2, status = land(problem, X, nodes, **kw)
        h.update(X2.tobytes())
        h.update(status.tobytes())
    return h.hexdigest()[:16]


@pytest.mark.parametrize(("task_id", "landing", "search"), [
    (1, "11eba26cd0634810", "04d079889459ae71"),
    (2, "1ceacf5ac799ccb0", "551026f75653b327"),
    (3, "94ee7cd6abf296a0", None),
])
def test_without_a_body_radius_landing_and_search_are_as_before(task_id, landing, search):
    """r = 0: every landing (one joint, offsets, two joints) and the tiny search's design
    bit for bit as before the landing knew material loss (digests pinned from then)."""
    assert _landing_digest(task_id) == landing
    if search is not None:
        x = design_robot(f"paper:{task_id}", seed=1, workers=1, budget="tiny").design.x
        assert hashlib.sha256(np.ascontiguousarray(x).tobytes()).hexdigest()[:16] == search


def test_search_with_material_lost_in_bends_lands_on_the_segments():
    # before the landing counted the bends, every landed node missed its segment by about
    # the body radius (2 cm here) and the search's designs had IK > 0
    task = dataclasses.replace(paper_task(1), body_radius=2.0)
    budget = SearchBudget(runs=1, pop_size=8, n_gen=3, samples=SamplerBudget(
        per_dim=40, cap=200, span=3), refine_gen=4, refine_patience=3, per_target=32,
        length_moves=16)
    design = design_robot(task, seed=1, workers=1, budget=budget).design
    assert design.feasible and design.objectives["IK"] == 0.0
    assert design.objectives["LtS"] == 6  # the paper GA run's with r = 2 (N = G = 500)
    for c in design.configurations:  # as built, node ε is on the segment
        t, b = c.segment
        q = c.nodes[c.eps - 1]
        s = np.clip((q - t) @ (b - t) / ((b - t) @ (b - t)), 0.0, 1.0)
        assert np.linalg.norm(q - (t + s * (b - t))) < 1e-9


def test_target_split_reproduces_each_configuration():
    problem = SGRProblem(paper_task(2))
    split = TargetSplit(problem)
    rng = np.random.default_rng(0)
    X = problem.xl + (problem.xu - problem.xl) * rng.random((20, problem.n_var))
    full = problem.evaluation(X)
    for t, sub in enumerate(split.subs):
        rows = np.stack([split.rows(x)[t] for x in X])
        sx = split.sub_x(t, rows, split.lengths(X))
        L = np.broadcast_to(split.lengths(X)[:, None, :], (len(X), 1, problem.n_links))
        np.testing.assert_array_equal(sx, sub.x_from_psi(np.concatenate([rows, L], axis=1)))
        one = sub.evaluation(sx)
        np.testing.assert_array_equal(one.phenotype[:, 0], full.phenotype[:, t])
        np.testing.assert_array_equal(one.g[:, 0], full.g[:, t])
    np.testing.assert_array_equal(
        split.assemble(np.stack([split.rows(x) for x in X]), split.lengths(X)), X)


def test_sampler_is_a_function_of_the_lengths_and_its_seed():
    problem = SGRProblem(paper_task(1))
    budget = SamplerBudget(per_dim=50, cap=200, span=2)
    L = np.full(problem.n_links, 40.0)
    a = ReachSampler(TargetSplit(problem), 7, budget).solve(L)
    b = ReachSampler(TargetSplit(problem), 7, budget).solve(L)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(TargetSplit(problem).lengths(a), L)


@pytest.mark.parametrize(("seed", "budget", "message"), [
    (None, None, "seed: expected an integer >= 0"),  # fresh entropy: not reproducible
    (-1, None, "seed: expected an integer >= 0"),
    (True, None, "seed: expected an integer >= 0"),
    (1.5, None, "seed: expected an integer >= 0"),
    (1, 5, "budget: expected a SamplerBudget"),
])
def test_sampler_arguments_are_checked(seed, budget, message):
    with pytest.raises(SearchError, match=message):
        ReachSampler(TargetSplit(SGRProblem(paper_task(1))), seed, budget)


class _Incumbents(Callback):
    """The refinement's own design (its ``pop``: one individual) after each generation —
    not ``opt``, which the algorithm's best-so-far keeps from getting worse anyway."""

    def __init__(self):
        super().__init__()
        self.pops = []

    def notify(self, algorithm):
        assert len(algorithm.pop) == 1
        self.pops.append(algorithm.pop.copy())


@pytest.mark.parametrize(("task_id", "seed", "start"), [
    (1, 1, "sampled"), (2, 2, "sampled"), (1, 3, "random"), (3, 4, "random")])
def test_refinement_never_makes_a_design_worse(task_id, seed, start):
    problem = SGRProblem(paper_task(task_id))
    split = TargetSplit(problem)
    ranking = Ranking()
    sampler = ReachSampler(split, seed, SamplerBudget(per_dim=40, cap=160, span=2))
    rng = np.random.default_rng(seed)
    lo, hi = problem.task.length_bounds
    if start == "sampled":
        x0 = sampler.solve(rng.uniform(lo, hi, problem.n_links))
    else:
        x0 = problem.xl + (problem.xu - problem.xl) * rng.random(problem.n_var)
    log = _Incumbents()
    res = minimize(problem, TargetwiseRefinement(x0, sampler, per_target=24, length_moves=12),
                   ("n_gen", 6), seed=seed, callback=log)
    first = Population.new(X=x0[None])
    Evaluator().eval(problem, first)
    chain = [first, *log.pops]
    for a, b in zip(chain, chain[1:], strict=False):
        assert not ranking.better(problem, a, b)[0]  # never worse, generation by generation
    assert not ranking.better(problem, first, res.opt)[0]
    if start == "sampled":  # a landed design has every target on its segment to improve on
        assert res.algorithm.improvements >= 1


def test_refinement_with_nothing_to_propose_stops_after_its_patience():
    problem = SGRProblem(paper_task(1))
    sampler = ReachSampler(TargetSplit(problem), 1, SamplerBudget(per_dim=8, cap=8, span=1))
    x0 = problem.xl.copy()  # every joint at its lower bound: node ε is node 2, fixed
    algo = TargetwiseRefinement(x0, sampler, per_target=4, length_moves=0, patience=2)
    res = minimize(problem, algo, ("n_gen", 50), seed=1)
    assert res.algorithm.n_gen <= 4 and res.algorithm.improvements == 0  # not 50
    np.testing.assert_array_equal(res.X, x0)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"per_target": 2.7}, "per_target: expected an integer >= 1"),
    ({"per_target": 0}, "per_target: expected an integer >= 1"),
    ({"length_moves": True}, "length_moves: expected an integer >= 0"),
    ({"length_moves": -1}, "length_moves: expected an integer >= 0"),
    ({"patience": 0}, "patience: expected an integer >= 1"),
    ({"patience": "5"}, "patience: expected an integer >= 1"),
])
def test_refinement_options_are_checked(kwargs, message):
    """Not int(2.7) = 2 proposals, nor patience 0 (stop after the first generation)."""
    problem = SGRProblem(paper_task(1))
    sampler = ReachSampler(TargetSplit(problem), 1, SamplerBudget(per_dim=8, cap=8, span=1))
    with pytest.raises(SearchError, match=message):
        TargetwiseRefinement(problem.xl.copy(), sampler, **kwargs)


def _ranked(rows):
    pop = Population.new(F=np.array([[r[k] for k in ("IK", "LtS", "UND", "LoS", "LEN")]
                                     for r in rows]))
    pop.set(PENALTY_KEY, np.array([r["penalty"] for r in rows]))
    return pop


def test_same_design_with_one_and_two_workers():
    one = design_robot("paper:1", seed=5, workers=1, budget="tiny")
    two = design_robot("paper:1", seed=5, workers=2, budget="tiny")
    np.testing.assert_array_equal(one.design.x, two.design.x)
    assert one.log == two.log
    strip = {"workers", "wall_time_s"}
    assert {k: v for k, v in one.provenance.items() if k not in strip} == \
        {k: v for k, v in two.provenance.items() if k not in strip}
    assert two.provenance["workers"] == 2
    # the log is the best so far: it never gets worse
    pop = _ranked(one.log)
    ranking = Ranking()
    for i in range(1, len(pop)):
        assert not ranking.better(None, pop[[i - 1]], pop[[i]])[0]
    assert one.design.objectives["LEN"] == pytest.approx(one.log[-1]["LEN"])
    other = design_robot("paper:1", seed=6, workers=1, budget="tiny")
    assert not np.array_equal(other.design.x, one.design.x)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"seed": -1}, "seed: expected an integer >= 0"),
    ({"seed": True}, "seed: expected an integer >= 0"),
    ({"seed": "1"}, "seed: expected an integer >= 0"),
    ({"workers": 0}, "workers: expected an integer >= 1 or 'auto'"),
    ({"workers": "two"}, "workers: expected an integer >= 1 or 'auto'"),
    ({"budget": "huge"}, "budget: expected one of default, tiny"),
    ({"progress": 3}, "progress: expected None, True/False or a callable"),
])
def test_bad_arguments_are_one_clear_error(kwargs, message):
    with pytest.raises(SearchError, match=message):
        design_robot("paper:1", **{"workers": 1, "budget": "tiny", **kwargs})


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"runs": 0}, "budget.runs: expected an integer >= 1"),
    ({"n_gen": 2.5}, "budget.n_gen: expected an integer >= 1"),
    ({"prob_mut": 1.5}, "budget.prob_mut: expected a probability"),
    ({"samples": SamplerBudget(per_dim=0)}, "budget.samples.per_dim"),
    ({"samples": 5}, "budget.samples: expected a SamplerBudget"),
])
def test_bad_budgets(kwargs, message):
    with pytest.raises(SearchError, match=message):
        SearchBudget(**kwargs)


def test_search_runs_on_a_task_of_ones_own():
    task = Task(targets=(Target((80.0, 20.0, 100.0), (0.0, 60.0)),
                         Target((60.0, -50.0, 110.0), (20.0, 40.0))),
                obstacles=(Cylinder(40.0, 0.0, 150.0, 10.0, 150.0),), n_links=8, name="mine")
    seen = []
    res = design_robot(task, seed=2, workers=1, budget="tiny", progress=seen.append)
    assert res.design.task.name == "mine" and len(res.design.configurations) == 2
    assert seen and seen[-1].done == seen[-1].total and seen[-1].runs_done == 2
    assert res.provenance["algorithm"] == "search" and res.design.meta["seed"] == 2


def test_cli_default_is_the_search_end_to_end(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, "optimize", "paper:1", "--budget", "tiny", "--workers", "1",
                             "--display", "progress")
    assert code == 0, err
    folder = tmp_path / "designs" / "paper-task-1-search-seed1"
    assert "wrote designs/paper-task-1-search-seed1/design.json" in out
    assert "the search: 2 runs on 1 worker" in out
    assert "search |" in err and "100%" in err  # pymoo's progress bar ran to the end
    for name in ("design.json", "cutlist.csv", "design.png", "log.csv"):
        assert (folder / name).stat().st_size > 0, name
    design = load_design(folder / "design.json", verify=True)
    meta = design.meta
    assert (meta["algorithm"], meta["seed"], meta["budget"]["runs"]) == ("search", 1, 2)
    assert meta["command"] == "pymoo-sgr optimize paper:1 --budget tiny --workers 1 " \
        "--display progress"
    assert len(meta["runs"]) == 2 and meta["best_run"] in (1, 2)
    with (folder / "log.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == LOG_FIELDS
    assert float(rows[-1]["LEN"]) == pytest.approx(design.objectives["LEN"])
    # the same design from Python, and the log draws
    again = design_robot("paper:1", seed=1, workers=1, budget="tiny")
    np.testing.assert_array_equal(again.design.x, design.x)
    code, out, _ = run_cli(capsys, "plot", str(folder / "design.json"), "--log",
                           str(folder / "log.csv"), "--out", str(tmp_path / "d.png"))
    assert code == 0 and (tmp_path / "d_convergence.png").exists()


def test_search_progress_lines_for_logs(tmp_path, capsys):
    """--display lines: a plain line every tenth of the work, ending at 100 % with the
    best design (no bar, no escape codes: fit for a log file)."""
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--budget", "tiny", "--workers", "1",
                           "--display", "lines", "--out", str(tmp_path / "d"), "--no-plot")
    assert code == 0, err
    lines = [ln for ln in err.splitlines() if ln.startswith("search:")]
    assert 2 <= len(lines) <= 11 and "\x1b" not in err
    assert lines[-1].startswith("search: 100 %  runs 2/2  best 0.")
    assert " feasible " in lines[-1] or " infeasible " in lines[-1]


@pytest.mark.parametrize(("argv", "message"), [
    (["--pop", "10"], "--pop applies to a paper algorithm"),
    (["--gen", "3", "--alpha", "0.4"], "--alpha, --gen apply to a paper algorithm"),
    (["--threads", "2"], "--threads applies to a paper algorithm"),
    (["-a", "ga", "--budget", "tiny"], "--budget applies to the search only"),
    (["--setting", "3", "--workers", "2"], "--workers applies to the search only"),
    (["--budget", "huge"], "invalid choice"),
    (["--workers", "0"], "argument --workers: expected a positive integer"),
])
def test_cli_search_usage_errors_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(capsys, "optimize", "paper:1", *argv)
    assert code == 2 and message in err, err
    assert not (tmp_path / "designs").exists()


def test_progress_printer_ends_once_with_every_run_counted():
    """The last snapshot (all work done, every run finished) ends the progress: a line
    (or the bar's end) with runs n/n, and nothing after it."""
    import io

    from pymoo_sgr.search import ProgressPrinter, SearchProgress

    def snap(done, runs_done):
        return SearchProgress(done=done, total=10, runs_done=runs_done, runs=2,
                              best_F=np.array([0.0, 6, 25, 2, 196.1]), best_penalty=0.0,
                              elapsed=1.0)

    for bar in (False, True):
        out = io.StringIO()
        show = ProgressPrinter(stream=out, bar=bar)
        for s in (snap(5, 0), snap(10, 1), snap(10, 2), snap(10, 2)):
            show(s)
        text = out.getvalue()
        if bar:
            assert "search |" in text and "100%" in text
        else:
            lines = text.splitlines()
            assert lines[-1].startswith("search: 100 %  runs 2/2  best 0.000 / 6 / 25 / 2 / "
                                        "196.10 feasible")
            assert sum("runs 2/2" in ln for ln in lines) == 1
        n = len(out.getvalue())
        show(snap(10, 2))
        assert len(out.getvalue()) == n  # ended: nothing more
