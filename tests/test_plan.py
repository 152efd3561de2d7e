"""The visiting plan: a hand-worked design, Held–Karp against brute force, the heuristic,
the pairwise lengths against a plain walk, the design file, the picture, bad input."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hand_designs import LINKS, THETA_A, hand_design
from pymoo_sgr import SGRProblem, load_design, paper_task, save_design
from pymoo_sgr.model.phenotype import as_built
from pymoo_sgr.model.plan import (
    METHOD_CLOSED,
    METHOD_EXACT,
    METHOD_HEURISTIC,
    PlanError,
    plan_totals,
    plan_visits,
    shared_lengths,
    shortest_visit,
    transition_lengths,
)


def _arrays(design):
    return (np.stack([c.joint_angles for c in design.configurations]),
            np.stack([c.everted_lengths for c in design.configurations]))


# --- the hand-worked design (see hand_designs.py) ----------------------------------------
def test_hand_design_is_what_the_paper_calculation_assumes():
    d = hand_design()
    a, b = d.configurations
    assert (a.eps, a.n_bar, b.eps, b.n_bar) == (3, 4, 3, 3)
    np.testing.assert_allclose(a.everted_lengths, [20, 30, 40, 10], atol=1e-12)
    np.testing.assert_allclose(b.everted_lengths, [20, 30, 39.9, 0], atol=1e-12)
    np.testing.assert_allclose(a.joint_angles, [[0, 0], [0, 0], [0, THETA_A], [0, 0]],
                               atol=1e-12)
    np.testing.assert_allclose(b.joint_angles, 0.0, atol=1e-12)


def test_hand_plan():
    # T_A = 100, T_B = 89.9; they share links 1 and 2 (50 cm), joint 3 differs.
    # B then A: 89.9 + (39.9 + 50) = 179.8; A then B: 100 + (50 + 39.9) = 189.9.
    plan = hand_design().visiting_plan()
    # two targets share one length, so the order only decides which comes last
    assert plan.order == (1, 0) and plan.exact and plan.method == METHOD_CLOSED
    retract, grow, total = transition_lengths(*_arrays(hand_design()))
    _, best, used = shortest_visit(retract + grow, total, 0 * total, method="exact")
    assert used == METHOD_EXACT and plan.total == pytest.approx(best, abs=1e-12)
    first, second = plan.steps
    assert first.target == 1 and first.retract == 0.0
    assert first.grow == pytest.approx(89.9, abs=1e-12)
    assert first.joints == ()  # B is straight: nothing to steer from home
    assert second.target == 0
    assert second.retract == pytest.approx(39.9, abs=1e-12)
    assert second.grow == pytest.approx(50.0, abs=1e-12)
    assert [j.joint for j in second.joints] == [3]
    assert (second.joints[0].theta_x, second.joints[0].theta_y) == pytest.approx((0.0, THETA_A))
    assert plan.total == pytest.approx(179.8, abs=1e-12)
    assert plan.retract_home == 0.0 and not plan.return_home
    text = str(plan)
    assert "1. target 2: grow 89.90 cm; no joint re-steered" in text
    assert "2. target 1: retract 39.90 cm, grow 50.00 cm; joint 3 to (0.00, 36.87) deg" in text


def test_hand_plan_returning_home():
    # both orders cost 179.8 + 100 = 189.9 + 89.9 = 279.8 when the robot returns home
    plan = hand_design().visiting_plan(return_home=True)
    assert plan.return_home and plan.total == pytest.approx(279.8, abs=1e-9)
    assert plan.retract_home == pytest.approx((100.0, 89.9)[plan.order[-1]], abs=1e-12)
    assert "then retract" in str(plan)


def test_hand_shared_lengths_and_angle_tolerance():
    d = hand_design()
    A = np.stack([c.joint_angles for c in d.configurations])
    E = np.stack([c.everted_lengths for c in d.configurations])
    np.testing.assert_allclose(shared_lengths(A, E), [[100, 50], [50, 89.9]], atol=1e-12)
    # joint 3 of B nudged by 1e-10 deg still counts as B's; joint 2 nudged breaks the trunk
    A2 = A.copy()
    A2[1, 1, 0] = 1e-10
    np.testing.assert_allclose(shared_lengths(A2, E)[0, 1], 50.0)
    np.testing.assert_allclose(shared_lengths(A2, E, angle_tol=0.0)[0, 1], 20.0)


# --- the pairwise lengths against the walk in words -------------------------------------
def _walk(Ai, Ei, Aj, Ej, tol):
    s = 0.0
    for m in range(len(Ei)):
        if np.any(np.abs(Ai[m] - Aj[m]) > tol):
            break
        s += min(Ei[m], Ej[m])
        if Ei[m] != Ej[m]:
            break
    return s


@st.composite
def robots(draw, max_targets=6):
    """As-built angles and everted lengths of a robot whose configurations copy joint
    angles (and so share trunks) from each other."""
    T = draw(st.integers(1, max_targets))
    n = draw(st.integers(1, 6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    lens = rng.uniform(10, 50, n)
    A = np.round(rng.uniform(-45, 45, (T, n, 2)))
    E = np.tile(lens, (T, 1))
    for i in range(1, T):
        k = draw(st.integers(0, n))
        A[i, :k] = A[draw(st.integers(0, i - 1)), :k]
    if draw(st.booleans()):  # as built: full links, one partial, then folded
        for i in range(T):
            nbar = draw(st.integers(1, n))
            E[i, nbar - 1] = draw(st.sampled_from([lens[nbar - 1], 0.5 * lens[nbar - 1]]))
            E[i, nbar:] = 0.0
            A[i, nbar:] = 0.0
    else:  # any lengths, often equal: the walk must stop after a differing length
        E = rng.choice([10.0, 20.0, 30.0], (T, n))
    return A, E


@settings(max_examples=200, deadline=None)
@given(robots())
def test_shared_lengths_follow_the_walk(robot):
    A, E = robot
    s = shared_lengths(A, E)
    T = len(E)
    want = np.array([[_walk(A[i], E[i], A[j], E[j], 1e-9) for j in range(T)]
                     for i in range(T)])
    np.testing.assert_allclose(s, want, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(s, s.T)


@settings(max_examples=200, deadline=None)
@given(robots(), st.booleans())
def test_plan_is_the_held_karp_optimum(robot, home):
    # the closed form (every pair sharing one length) included
    A, E = robot
    plan = plan_visits(A, E, return_home=home)
    retract, grow, total = transition_lengths(A, E)
    _, best, _ = shortest_visit(retract + grow, total, total if home else 0 * total,
                                method="exact")
    assert plan.exact and plan.method in (METHOD_EXACT, METHOD_CLOSED)
    assert plan.total == pytest.approx(best, rel=1e-12, abs=1e-9)
    assert sorted(plan.order) == list(range(len(E)))


# --- the order: exact against brute force, the heuristic ---------------------------------
def _brute(C, start, finish):
    return min(start[p[0]] + sum(C[a, b] for a, b in itertools.pairwise(p)) + finish[p[-1]]
               for p in itertools.permutations(range(len(start))))


def _cost(C, start, finish, order):
    return start[order[0]] + sum(C[a, b] for a, b in itertools.pairwise(order)) + \
        finish[order[-1]]


@st.composite
def instances(draw, lo=1, hi=7, symmetric=False):
    T = draw(st.integers(lo, hi))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    C = rng.uniform(0, 100, (T, T)).round(draw(st.sampled_from([0, 3])))
    if symmetric:
        C = np.triu(C) + np.triu(C, 1).T
    start = rng.uniform(0, 100, T)
    finish = rng.uniform(0, 100, T) if draw(st.booleans()) else np.zeros(T)
    return C, start, finish


@settings(max_examples=200, deadline=None)
@given(instances())
def test_held_karp_is_the_brute_force_optimum(inst):
    C, start, finish = inst
    order, total, used = shortest_visit(C, start, finish, method="exact")
    assert used == METHOD_EXACT and sorted(order.tolist()) == list(range(len(start)))
    assert total == pytest.approx(_brute(C, start, finish), rel=1e-12, abs=1e-9)
    assert total == pytest.approx(_cost(C, start, finish, order), rel=1e-12)


@settings(max_examples=150, deadline=None)
@given(instances(lo=1, hi=8, symmetric=True))
def test_heuristic_is_a_valid_order_between_optimum_and_identity(inst):
    C, start, finish = inst
    order, total, used = shortest_visit(C, start, finish, method="heuristic")
    T = len(start)
    assert used == METHOD_HEURISTIC and sorted(order.tolist()) == list(range(T))
    assert total == pytest.approx(_cost(C, start, finish, order), rel=1e-12)
    assert total <= _cost(C, start, finish, list(range(T))) + 1e-9
    assert total >= shortest_visit(C, start, finish, method="exact")[1] - 1e-9


def _transitions(design):
    return transition_lengths(*_arrays(design))


def _order_cost(retract, grow, total, order, home):
    return (total[order[0]] + sum(retract[i, j] + grow[i, j]
                                  for i, j in itertools.pairwise(order))
            + (total[order[-1]] if home else 0.0))


@settings(max_examples=25, deadline=None)
@given(st.integers(13, 24), st.integers(1, 5), st.integers(0, 2**32 - 1), st.booleans())
def test_many_targets_use_the_heuristic(T, n, seed, home):
    rng = np.random.default_rng(seed)
    A = np.round(rng.uniform(-1.5, 1.5, (T, n, 2)))  # many equal angles: shared trunks
    E = np.tile(rng.uniform(10, 50, n), (T, 1))
    E[np.arange(T), rng.integers(0, n, T)] *= 0.5
    plan = plan_visits(A, E, return_home=home)
    assert plan.method in (METHOD_HEURISTIC, METHOD_CLOSED)
    assert plan.exact == (plan.method == METHOD_CLOSED)
    assert sorted(plan.order) == list(range(T))
    identity = _order_cost(*transition_lengths(A, E), list(range(T)), home)
    assert plan.total <= identity + 1e-9
    assert plan.total == pytest.approx(_order_cost(*transition_lengths(A, E), plan.order,
                                                   home), rel=1e-12)


def test_steps_add_up_to_the_total_and_re_steer_only_what_changes():
    problem = SGRProblem(paper_task(3))
    d = problem.decode(np.random.default_rng(2).uniform(problem.xl, problem.xu))
    retract, grow, total = _transitions(d)
    for home in (False, True):
        plan = d.visiting_plan(return_home=home)
        assert plan.total == pytest.approx(
            sum(s.retract + s.grow for s in plan.steps) + plan.retract_home, rel=1e-12)
        assert plan.total == pytest.approx(_order_cost(retract, grow, total, plan.order,
                                                       home), rel=1e-12)
        for i, j, step in zip(plan.order, plan.order[1:], plan.steps[1:], strict=False):
            assert (step.target, step.retract, step.grow) == (j, retract[i, j], grow[i, j])
    prev = None
    for s in d.visiting_plan().steps:
        c = d.configurations[s.target]
        for j in s.joints:
            assert c.everted_lengths[j.joint - 1] > 0
            assert (j.theta_x, j.theta_y) == tuple(c.joint_angles[j.joint - 1])
            if prev is not None:
                assert np.any(prev.joint_angles[j.joint - 1] != c.joint_angles[j.joint - 1])
        prev = c


# --- batched totals (the future TRAVEL objective) ----------------------------------------
def test_plan_totals_of_a_population_match_each_design():
    problem = SGRProblem(paper_task(2))
    X = np.random.default_rng(0).uniform(problem.xl, problem.xu, (12, problem.n_var))
    X[1:6, :problem.n_var // 2] = X[0, :problem.n_var // 2]  # some shared angles
    ev = problem.evaluate_psi(problem.psi_from_x(X), nodes=False)
    A, E = as_built(problem.psi_from_x(X), ev.eps, ev.theta_eps, ev.nbar, ev.l_cut)
    for home in (False, True):
        totals = plan_totals(A, E, return_home=home)
        for i in range(len(X)):
            d = problem.decode(X[i])
            np.testing.assert_array_equal(A[i], [c.joint_angles for c in d.configurations])
            np.testing.assert_array_equal(E[i], [c.everted_lengths for c in d.configurations])
            assert totals[i] == d.visiting_plan(return_home=home).total
    assert np.all(plan_totals(A, E, method="heuristic") >= plan_totals(A, E) - 1e-9)


# --- design file, picture, bad input ------------------------------------------------------
def test_design_file_stores_the_plan_and_loads_without_it(tmp_path):
    d = hand_design()
    path = save_design(d, tmp_path / "d.json")
    data = json.loads(path.read_text())
    plan = data["visiting_plan"]
    assert plan["order"] == [2, 1] and plan["method"] == "closed-form" and plan["exact"]
    assert plan["total"] == d.visiting_plan().total
    assert plan["steps"][1]["joints"] == [{"joint": 3, "angles": [0.0, THETA_A]}]
    del data["visiting_plan"]
    (tmp_path / "old.json").write_text(json.dumps(data))
    old = load_design(tmp_path / "old.json", verify=True)
    assert old.visiting_plan() == d.visiting_plan()


def test_picture_numbers_the_targets_in_visiting_order():
    from pymoo_sgr.plot import PlotError, plot_design

    fig = plot_design(hand_design(), visit_order=True, views="iso")
    labels = {t.get_gid(): t.get_text() for t in fig.axes[0].texts if t.get_gid()}
    assert labels["label-1"].strip() == "T2 · visit 1"
    assert labels["label-0"].strip() == "T1 · visit 2"
    assert "visiting order T2 → T1 (179.80 cm of retract + grow)" in fig._suptitle.get_text()
    plain = plot_design(hand_design(), views="iso")
    assert {t.get_text().strip() for t in plain.axes[0].texts} >= {"T1", "T2"}
    with pytest.raises(PlotError, match="visit_order"):
        plot_design(hand_design(), visit_order="yes")


@pytest.mark.parametrize("kwargs, message", [
    ({"return_home": "no"}, "return_home: expected True or False"),
    ({"return_home": 1}, "return_home"),
    ({"angle_tol": -1.0}, "angle_tol: expected a finite number"),
    ({"angle_tol": float("nan")}, "angle_tol"),
    ({"angle_tol": True}, "angle_tol"),
    ({"angle_tol": "1e-9"}, "angle_tol"),
])
def test_bad_options(kwargs, message):
    with pytest.raises(PlanError, match=message):
        hand_design().visiting_plan(**kwargs)


def test_bad_arrays_and_methods():
    A = np.zeros((2, 3, 2))
    E = np.ones((2, 3))
    with pytest.raises(PlanError, match="joint angles: expected shape"):
        plan_visits(A[:, :2], E)
    with pytest.raises(PlanError, match="negative"):
        plan_visits(A, -E)
    with pytest.raises(PlanError, match="non-finite"):
        plan_visits(A, E * np.nan)
    with pytest.raises(PlanError, match="method"):
        plan_visits(A, E, method="fast")
    with pytest.raises(PlanError, match="up to 16"):
        shortest_visit(np.zeros((17, 17)), np.zeros(17), np.zeros(17), method="exact")
    with pytest.raises(PlanError, match="everted lengths: expected shape"):
        plan_totals(A, E)
    assert plan_visits(A, E).total == 3.0  # identical configurations: grow once
    assert LINKS == (20.0, 30.0, 40.0, 50.0)


# --- the command line ---------------------------------------------------------------------
def test_optimize_prints_and_stores_the_plan(tmp_path, capsys):
    from pymoo_sgr.cli import main

    out_dir = tmp_path / "run"
    code = main(["optimize", "paper:2", "-a", "ga",
                 "--pop", "10", "--gen", "2", "--out", str(out_dir),
                 "--display", "none", "--no-plot", "--threads", "1"])
    out = capsys.readouterr().out
    assert code == 0
    design = load_design(out_dir / "design.json", verify=True)
    plan = design.visiting_plan()
    assert str(plan) in out and out.index("Design for") < out.index("Visiting plan")
    stored = json.loads((out_dir / "design.json").read_text())["visiting_plan"]
    assert stored == json.loads(json.dumps(plan.to_dict()))


def test_plot_command_numbers_targets_in_visiting_order(tmp_path, capsys):
    from pymoo_sgr.cli import main

    path = save_design(hand_design(), tmp_path / "d.json")
    assert main(["plot", str(path), "--visit-order", "--out", str(tmp_path / "d.png")]) == 0
    assert (tmp_path / "d.png").stat().st_size > 0
    assert "wrote" in capsys.readouterr().out
