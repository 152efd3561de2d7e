"""SGRProblem's pymoo interface: shapes, x ↔ ψ, extra outputs, decode, options, errors."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.core.evaluator import Evaluator
from pymoo.core.population import Population

from conftest import DATA, all_outputs, load_npz
from pymoo_sgr import CONSTRAINTS, OBJECTIVES, SGRError, SGRProblem, paper_task


@pytest.fixture(scope="module")
def problem1():
    return SGRProblem(paper_task(1))


def _random_x(problem, n, seed=0):
    return np.random.default_rng(seed).uniform(problem.xl, problem.xu, (n, problem.n_var))


@pytest.mark.parametrize("k, T", [(1, 2), (2, 4), (3, 8)])
def test_dimensions(k, T):
    p = SGRProblem(paper_task(k))
    assert (p.n_obj, p.n_ieq_constr) == (5, 9 * T)
    assert p.n_var == (2 * T + 1) * 20 - 2 * T
    full = SGRProblem(paper_task(k), fixed_in_x=True)
    assert full.n_var == (2 * T + 1) * 20  # the paper's 100 / 180 / 340
    assert len(OBJECTIVES) == 5 and len(CONSTRAINTS) == 9


def test_bounds_layout(problem1):
    psi_lo = problem1.psi_from_x(problem1.xl)
    psi_hi = problem1.psi_from_x(problem1.xu)
    assert np.all(psi_lo[:-1, 1:] == -45) and np.all(psi_hi[:-1, 1:] == 45)
    assert np.all(psi_lo[-1] == 25) and np.all(psi_hi[-1] == 70)
    assert np.all(psi_lo[:-1, 0] == 0) and np.all(psi_hi[:-1, 0] == 0)
    assert np.all(problem1.xl < problem1.xu)  # no collapsed bounds by default


def test_x_psi_round_trip(problem1):
    X = _random_x(problem1, 7)
    psi = problem1.psi_from_x(X)
    assert psi.shape == (7, 5, 20)
    np.testing.assert_array_equal(problem1.x_from_psi(psi), X)
    np.testing.assert_array_equal(problem1.x_from_psi(psi[3]), X[3])
    # x order: target 1 θx (joints 2..n), target 1 θy, target 2 ..., then lengths
    np.testing.assert_array_equal(X[0, :19], psi[0, 0, 1:])
    np.testing.assert_array_equal(X[0, 19:38], psi[0, 1, 1:])
    np.testing.assert_array_equal(X[0, -20:], psi[0, -1])


def test_x_from_psi_rejects_moved_fixed_joint(problem1):
    psi = problem1.psi_from_x(_random_x(problem1, 1)[0])
    psi[2, 0] = 5.0
    with pytest.raises(SGRError, match="first-joint"):
        problem1.x_from_psi(psi)
    with pytest.raises(SGRError, match="psi: expected shape"):
        problem1.x_from_psi(psi[:, :10])


def test_fixed_in_x_gives_same_results(problem1):
    full = SGRProblem(paper_task(1), fixed_in_x=True)
    psi = problem1.psi_from_x(_random_x(problem1, 50))
    a = all_outputs(problem1, problem1.x_from_psi(psi))
    b = all_outputs(full, full.x_from_psi(psi))
    for key in ("F", "G", "sgr_penalty", "sgr_eps"):
        np.testing.assert_array_equal(a[key], b[key])
    assert np.all(full.xl[full.xl == full.xu] == 0)


def test_extra_outputs(problem1):
    X = _random_x(problem1, 30)
    out = all_outputs(problem1, X)
    assert out["F"].shape == (30, 5) and out["G"].shape == (30, 18)
    assert out["sgr_eps"].shape == (30, 2)
    ev = problem1.evaluation(X)  # the same, typed
    assert ev.eps.dtype == np.int64 and ev.nbar.dtype == np.int64 and ev.reached.dtype == bool
    for key, typed in (("sgr_eps", ev.eps), ("sgr_n_bar", ev.nbar), ("sgr_reached", ev.reached),
                       ("sgr_theta_eps", ev.theta_eps), ("sgr_l_cut", ev.l_cut),
                       ("F", ev.F), ("G", ev.G), ("sgr_penalty", ev.penalty)):
        np.testing.assert_array_equal(out[key], typed)
    # asked for nothing but F: the phenotype is not computed into the output
    only_f = problem1.evaluate(X, return_values_of=["F"], return_as_dictionary=True)
    assert sorted(only_f) == ["F", "G", "sgr_penalty"]
    assert out["sgr_theta_eps"].shape == (30, 2, 2)
    assert out["sgr_l_cut"].shape == (30, 2) and out["sgr_penalty"].shape == (30,)
    assert np.all((out["sgr_eps"] >= 2) & (out["sgr_eps"] <= 21))
    # objectives are consistent with the phenotype
    np.testing.assert_array_equal(out["F"][:, 1], (out["sgr_eps"] - 1).sum(axis=1))
    np.testing.assert_array_equal(out["F"][:, 3],
                                  (out["sgr_n_bar"] - out["sgr_eps"] + 1).sum(axis=1))


def test_penalty_layout_target_major(problem1):
    """G[:, 9 i + k − 1] is g_k of target i; the penalty weighs ceil(g1..g5) and g6..g9."""
    ref = load_npz(DATA / "oracle_task1.npz")
    X = problem1.x_from_psi(ref["genes"])
    out = all_outputs(problem1, X)
    G = out["G"].reshape(len(X), 2, 9)
    ok = ~(ref["tflag_no_cut"] | ref["tflag_epsilon_tip"]).any(axis=1)
    np.testing.assert_array_equal(np.ceil(G[ok, :, :5]), ref["g"][ok, :, :5])
    expected = 100 * (np.ceil(G[..., :5]).sum(axis=(1, 2)) + G[..., 5:].sum(axis=(1, 2)))
    np.testing.assert_allclose(out["sgr_penalty"], expected)
    assert np.any(out["sgr_penalty"] > 0) and np.any(out["sgr_penalty"] == 0)


def test_population_carries_penalty_and_phenotype_on_request(problem1):
    X = _random_x(problem1, 10)
    pop = Population.new(X=X)
    Evaluator().eval(problem1, pop)  # what an optimisation does: F, G and the penalty only
    assert pop.get("sgr_penalty").shape == (10,)
    np.testing.assert_array_equal(pop.get("CV")[:, 0] == 0, pop.get("sgr_penalty") == 0)
    assert all(v is None for v in pop.get("sgr_eps"))
    pop = Population.new(X=X)
    Evaluator(evaluate_values_of=["F", "G", "sgr_eps", "sgr_theta_eps"]).eval(problem1, pop)
    assert pop.get("sgr_theta_eps").shape == (10, 2, 2)
    assert pop[0].get("sgr_eps").shape == (2,)
    full = all_outputs(problem1, X)
    np.testing.assert_array_equal(pop.get("sgr_eps"), full["sgr_eps"])
    np.testing.assert_array_equal(pop.get("F"), full["F"])
    lean = problem1.evaluate(X, return_values_of=["F", "G"], return_as_dictionary=True)
    assert sorted(lean) == ["F", "G", "sgr_penalty"]
    np.testing.assert_array_equal(lean["G"], full["G"])


def test_decode_matches_evaluate(problem1):
    X = _random_x(problem1, 20, seed=3)
    out = all_outputs(problem1, X)
    for i in range(20):
        d = problem1.decode(X[i])
        np.testing.assert_array_equal(d.F, out["F"][i])
        np.testing.assert_array_equal(d.G, out["G"][i])
        assert d.penalty == out["sgr_penalty"][i]
        assert d.feasible == (out["sgr_penalty"][i] == 0)
        for c in d.configurations:
            t = c.target
            assert (c.eps, c.n_bar) == (out["sgr_eps"][i, t], out["sgr_n_bar"][i, t])
            np.testing.assert_array_equal(c.joint_angles[c.eps - 1], out["sgr_theta_eps"][i, t])
            assert np.all(c.joint_angles[c.eps:] == 0)
            assert np.all(c.everted_lengths[c.n_bar:] == 0)
            assert c.everted_lengths[c.n_bar - 1] == c.l_cut
            if c.reached:  # the tip is at the target
                np.testing.assert_allclose(c.nodes[c.n_bar], problem1.task.targets[t].position,
                                           atol=1e-9)
        assert "Design for paper-task-1" in d.summary()
        assert len(d.used_link_lengths) == max(c.n_bar for c in d.configurations)


def test_decode_of_a_feasible_stored_design():
    p = SGRProblem(paper_task(1))
    ref = load_npz(DATA / "stored_runs_task1.npz")
    i = int(np.flatnonzero(ref["penalty"] == 0)[0])
    d = p.decode(p.x_from_psi(ref["genes"][i]))
    assert d.feasible and d.penalty == 0
    assert abs(d.objectives["IK"] - ref["ik_raw"][i]) <= 1.5e-3
    assert d.objectives["LEN"] == pytest.approx(ref["length"][i], abs=1.5e-3)


def test_bad_x_is_rejected_clearly(problem1):
    X = _random_x(problem1, 3)
    X[1, 4] = np.nan
    with pytest.raises(SGRError, match=r"x\[1, 4\]: not a finite number"):
        problem1.evaluate(X)
    X = _random_x(problem1, 3)
    X[2, -3] = 0.0
    with pytest.raises(SGRError, match=r"link length l_18"):
        problem1.evaluate(X)
    with pytest.raises(SGRError, match="decode takes one"):
        problem1.decode(_random_x(problem1, 2))


@pytest.mark.parametrize("kwargs, match", [
    ({"R": -1}, "R:"), ({"R": float("nan")}, "R:"), ({"sweep_step": 0}, "sweep_step"),
    ({"round_decimals": 1.5}, "round_decimals"),
])
def test_bad_options(kwargs, match):
    with pytest.raises(SGRError, match=match):
        SGRProblem(paper_task(1), **kwargs)


def test_options_change_what_they_should():
    base = SGRProblem(paper_task(3))
    X = _random_x(base, 300, seed=5)
    a = all_outputs(base, X)
    exact = all_outputs(SGRProblem(paper_task(3), round_decimals=None), X)
    assert np.max(np.abs(exact["F"][:, 0] - a["F"][:, 0])) <= 5e-4 + 1e-12
    sweep = all_outputs(SGRProblem(paper_task(3), full_sweep_at_eps=True), X)
    g8 = a["G"].reshape(300, -1, 9)[..., 7]
    g8s = sweep["G"].reshape(300, -1, 9)[..., 7]
    assert np.all(g8s >= g8) and np.any(g8s > g8)  # the full sweep checks strictly more
    heavy = all_outputs(SGRProblem(paper_task(3), R=1000), X)
    np.testing.assert_allclose(heavy["sgr_penalty"], 10 * a["sgr_penalty"])


def test_task_spec_strings():
    assert SGRProblem("paper:2").n_targets == 4


@pytest.mark.parametrize("k", [1, 3])
def test_threads_give_bit_identical_results(k):
    base = SGRProblem(paper_task(k))
    X = np.random.default_rng(11).uniform(base.xl, base.xu, (37, base.n_var))
    ref = all_outputs(base, X)
    for threads in (2, 5, "auto"):
        out = all_outputs(SGRProblem(paper_task(k), threads=threads), X)
        for key, v in ref.items():
            np.testing.assert_array_equal(out[key], v, err_msg=f"{key}, threads={threads}")
    one = all_outputs(SGRProblem(paper_task(k), threads=8), X[:1])
    np.testing.assert_array_equal(one["F"], ref["F"][:1])


@pytest.mark.parametrize("bad", [0, -1, 1.5, "many", True, None])
def test_threads_validated(bad):
    with pytest.raises(SGRError, match="threads: expected an integer >= 1 or 'auto'"):
        SGRProblem(paper_task(1), threads=bad)


@pytest.mark.parametrize("k", [1, 3])
def test_objectives_and_penalty_from_the_configurations(k):
    """The kernel's F and penalty are the SPEC's aggregates of its per-target results."""
    p = SGRProblem(paper_task(k))
    X = _random_x(p, 60, seed=k)
    ev = p.evaluate_psi(p.psi_from_x(X), nodes=False)
    out = all_outputs(p, X)
    np.testing.assert_array_equal(out["F"], ev.F)
    np.testing.assert_array_equal(out["G"], ev.G)
    np.testing.assert_allclose(ev.F[:, 0], ev.ik.mean(axis=1), rtol=1e-14)
    np.testing.assert_array_equal(ev.F[:, 1], (ev.eps - 1).sum(axis=1))
    und = 100.0 * ev.und.mean(axis=1)
    frac = und - np.floor(und)
    clear = np.abs(frac - 0.5) > 1e-9  # halves are decided by the summation order
    np.testing.assert_array_equal(ev.F[clear, 2], np.floor(und[clear] + 0.5))
    np.testing.assert_array_equal(ev.F[:, 3], (ev.nbar - ev.eps + 1).sum(axis=1))
    lens = p.psi_from_x(X)[:, -1, :]
    before = np.array([[lens[i, :nb - 1].sum() for nb in row] for i, row in enumerate(ev.nbar)])
    np.testing.assert_allclose(ev.F[:, 4], (before + ev.l_cut).max(axis=1), rtol=1e-14)
    Gt = np.maximum(ev.g, 0.0)
    terms = np.ceil(Gt[..., :5]).sum(axis=(1, 2)) + Gt[..., 5:].sum(axis=(1, 2))
    np.testing.assert_allclose(ev.penalty, p.R * terms, rtol=1e-13)
    assert np.any(ev.penalty > 0)


def test_evaluate_psi_checks_its_shape(problem1):
    psi = problem1.psi_from_x(_random_x(problem1, 3))
    with pytest.raises(SGRError, match="psi: expected shape"):
        problem1.evaluate_psi(psi[0])


def test_the_kernel_lets_other_python_threads_run():
    """The evaluation kernel releases the GIL (numba nogil): while one thread is inside it,
    another thread keeps running Python code — what a Dask worker with several threads
    needs. Without nogil the main thread would be frozen for the whole kernel call."""
    import sys
    import threading
    import time

    from pymoo_sgr.model.evaluate import Outputs, _evaluate_kernel

    problem = SGRProblem(paper_task(3))
    x = _random_x(problem, 8000, seed=2)
    N, T, n = len(x), problem.n_targets, problem.n_links
    out = Outputs(np.empty((N, 5)), np.empty(N), np.empty((N, T, 8)), np.empty((N, T)),
                  np.empty((N, T, 9)), np.empty((1, 1, n + 1, 3)), False)
    args = (x, problem._src_x, problem._psi_lo, problem._scene, out)
    _evaluate_kernel(x[:2], *args[1:4], Outputs(*(a[:2] if a.ndim else a for a in out[:5]),
                                                 out.nodes, False))  # compiled / loaded
    window: list[float] = []

    def work() -> None:
        window.append(time.perf_counter())
        _evaluate_kernel(*args)
        window.append(time.perf_counter())

    worker = threading.Thread(target=work)
    stamps: list[float] = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    worker.join()
    # Python hands the GIL over every switch interval (5 ms): around the call's start and
    # end the main thread may run even if the kernel held the GIL. A kernel holding it
    # freezes the main thread from then until it returns, near t1 — so look at the first
    # half of the call, after a margin.
    margin = 2 * sys.getswitchinterval()
    t0, t1 = window
    assert t1 - t0 > 4 * margin  # long enough to tell
    inside = [s for s in stamps if t0 + margin < s < (t0 + t1) / 2]
    assert len(inside) > 100
    np.testing.assert_array_equal(out.F, problem.evaluation(x).F)
