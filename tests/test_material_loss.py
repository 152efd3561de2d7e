"""Material lost in bends: the model by hand, its inverse and properties, a two-link robot
on paper, r = 0 bit for bit, the task-file key and its bad inputs, and an optimisation."""

from __future__ import annotations

import dataclasses
import hashlib
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from pymoo_sgr import SGRProblem, Target, Task, TaskError, paper_task, validate_task
from pymoo_sgr.model.material_loss import (
    MaterialLossError,
    bend_length,
    body_radius_problem,
    built_nodes,
    effective_lengths,
    largest_body_radius,
    material_lengths,
    unbend_length,
)
from pymoo_sgr.task import dumps_task, loads_task, task_from_dict, task_to_dict
from test_properties import tasks

S3 = math.sqrt(3.0)


# --- the model by hand --------------------------------------------------------------------

@pytest.mark.parametrize("theta, w, r, expected", [
    (90.0, 10.0, 2.0, math.sqrt(68.0)),          # (10 − 2)² + 2²
    (-90.0, 10.0, 2.0, math.sqrt(68.0)),         # the sign of the bend does not matter
    (60.0, 10.0, 2.0, math.sqrt(104 - 20 * S3)),  # (10 − √3)² + 1²
    (30.0, 5.0, 4.0, math.sqrt(37 - 16 * S3)),    # (5 − 2)² + (4 − 2√3)²
    (0.0, 7.5, 3.0, 7.5),                        # no bend, no loss
    (45.0, 7.5, 0.0, 7.5),                       # no body, no loss
])
def test_one_bend_by_hand(theta, w, r, expected):
    assert bend_length(theta, w, r) == pytest.approx(expected, rel=1e-15)
    # the numpy (and kernel) form: a bend about x alone, and about y alone
    for angles in ([theta, 0.0], [0.0, theta]):
        assert effective_lengths(np.array([angles]), np.array([w]), r)[0] == pytest.approx(
            expected, rel=1e-15)
    assert unbend_length(theta, expected, r) == pytest.approx(w, rel=1e-14)


def test_both_axes_by_hand():
    # x first: √68; then y: (√68 − 2)² + 2² = 76 − 4√68
    got = effective_lengths(np.array([[90.0, 90.0]]), np.array([10.0]), 2.0)[0]
    assert got == pytest.approx(math.sqrt(76 - 4 * math.sqrt(68.0)), rel=1e-15)
    # the inverse undoes y, then x
    assert material_lengths(np.array([[90.0, 90.0]]), np.array([got]), 2.0)[0] == \
        pytest.approx(10.0, rel=1e-14)
    # for small bends the loss is about r·(|θx| + |θy|) in radians
    w, r, a = 30.0, 2.0, 1.0
    small = effective_lengths(np.array([[a, -a]]), np.array([w]), r)[0]
    assert w - small == pytest.approx(r * 2 * math.radians(a), rel=1e-2)


def test_shorter_than_the_bend_itself():
    """A bend of θ reaches at least r·(1 − cos θ); for less the inverse gives the material
    with no straight part, r·sin θ (the cut's documented limit)."""
    r = 2.0
    assert bend_length(90.0, r, r) == pytest.approx(r)  # w = r·sin 90°: only the bend
    assert unbend_length(90.0, 0.5, r) == pytest.approx(r)
    assert unbend_length(60.0, 0.0, r) == pytest.approx(r * S3 / 2)


def test_a_rest_shorter_than_the_bend_passes_the_target():
    """Link 1 (10.5 cm) hangs past a target at z = 10: link 2 is re-aimed straight back
    (θx = 180°). A U-turn of a 2 cm body spans 2r = 4 cm on its own, more than the 0.5 cm
    left: the least material is cut (none, the bend only) and the tip ends 4 cm back, past
    the target; the joint limits fail (and would without the body too)."""
    task = validate_task(Task(targets=(Target((0.0, 0.0, 10.0)),), n_links=2,
                              length_bounds=(5.0, 11.0), body_radius=2.0))
    c = SGRProblem(task).decode(np.array([0.0, 0.0, 10.5, 6.0])).configurations[0]
    assert c.eps == 2 and c.n_bar == 2 and abs(c.joint_angles[1, 0]) == 180.0
    assert c.l_cut == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(c.nodes[2], [0.0, 0.0, 10.5 - 4.0], atol=1e-12)
    assert max(c.constraints[0], c.constraints[1]) == 135.0  # |θx| − 45°


def test_numpy_form_broadcasts_and_checks():
    angles = np.zeros((4, 3, 2))
    angles[..., 1] = 30.0
    out = effective_lengths(angles, np.array([10.0, 20.0, 30.0]), 1.0)
    assert out.shape == (4, 3)
    np.testing.assert_array_equal(out[0], out[3])
    np.testing.assert_array_equal(effective_lengths(angles, np.full(3, 5.0), 0.0), 5.0)
    with pytest.raises(ValueError, match="radius"):
        effective_lengths(angles, np.ones(3), -1.0)
    with pytest.raises(ValueError, match="angles"):
        effective_lengths(np.zeros((3, 3)), np.ones(3), 1.0)


@pytest.mark.parametrize("radius", [True, "2", None, float("nan"), 10**400])
def test_a_radius_that_is_not_a_number_is_one_error_naming_it(radius):
    """No silent coercion (``float(True)`` is 1, ``float("2")`` is 2) and no bare
    TypeError: every form says which input is wrong."""
    angles = np.zeros((3, 2))
    for f in (effective_lengths, material_lengths, built_nodes):
        with pytest.raises(MaterialLossError, match=r"^radius: expected a finite number"):
            f(angles, np.ones(3), radius)


# --- properties -------------------------------------------------------------------------

theta = st.floats(-179.0, 179.0, allow_nan=False)
theta90 = st.floats(-90.0, 90.0, allow_nan=False)
radius = st.floats(0.01, 10.0, allow_nan=False)


@settings(max_examples=500, deadline=None)
@given(th=theta, r=radius, a=st.floats(1.0001, 50.0), b=st.floats(1.0001, 50.0))
def test_bend_grows_with_the_material_beyond_r(th, r, a, b):
    w1, w2 = sorted((a * r, b * r))
    assert bend_length(th, w1, r) <= bend_length(th, w2, r)
    if w2 - w1 > 1e-9 * w2:
        assert bend_length(th, w1, r) < bend_length(th, w2, r)


@settings(max_examples=500, deadline=None)
@given(tx=theta90, ty=theta90, r=radius, k=st.floats(2.0, 100.0))
def test_round_trips_and_never_longer(tx, ty, r, k):
    """For w ≥ 2r every bend up to 90° keeps a straight part on both axes, so the inverse
    undoes the model and a bent link never reaches farther than its material."""
    w = k * r
    angles = np.array([[tx, ty]])
    e = effective_lengths(angles, np.array([w]), r)[0]
    assert e <= w * (1 + 1e-15)
    assert material_lengths(angles, np.array([e]), r)[0] == pytest.approx(w, rel=1e-10)
    back = effective_lengths(angles, material_lengths(angles, np.array([w]), r), r)[0]
    assert back == pytest.approx(w, rel=1e-10)


@settings(max_examples=300, deadline=None)
@given(w=st.just(0.0) | st.floats(1e-100, 1e3), r=st.floats(0.0, 1e2), th=theta)
def test_no_bend_or_no_body_loses_nothing(w, r, th):
    # (exact down to lengths whose square does not underflow: 1e-154 cm)
    assert effective_lengths(np.array([[0.0, 0.0]]), np.array([w]), r)[0] == w
    assert effective_lengths(np.array([[th, th]]), np.array([w]), 0.0)[0] == w


@settings(max_examples=300, deadline=None)
@given(lmin=st.floats(1.0, 80.0), ax=st.floats(1.0, 179.0), ay=st.floats(1.0, 179.0),
       f=st.floats(0.0, 0.999), tx=st.floats(0.0, 1.0), ty=st.floats(0.0, 1.0),
       k=st.floats(1.0, 5.0))
def test_the_radius_rule_keeps_links_straight(lmin, ax, ay, f, tx, ty, k):
    """Below the largest radius the rule allows, every link of lmin or more, bent within
    the limits, keeps a straight part through both bends (the model's regime, where the
    inverse holds); just above it the rule reports the radius."""
    rmax = largest_body_radius(lmin, ax, ay)
    assert rmax > 0
    assert body_radius_problem(rmax * 1.001, lmin, ax, ay) is not None
    r = f * rmax
    assert body_radius_problem(r, lmin, ax, ay) is None
    w, thx, thy = k * lmin, tx * ax, ty * ay
    sx, sy = abs(math.sin(math.radians(thx))), abs(math.sin(math.radians(thy)))
    assert w - r * sx > 0
    assert bend_length(thx, w, r) - r * sy > -1e-9 * w
    angles = np.array([[thx, thy]])
    e = effective_lengths(angles, np.array([w]), r)
    assert material_lengths(angles, e, r)[0] == pytest.approx(w, rel=1e-8)


# --- a two-link robot on paper ----------------------------------------------------------

def _two_links(d: float, r: float, ry: float = 60.0) -> tuple[SGRProblem, np.ndarray]:
    """Link 1 (30 cm, fixed joint) hangs straight down to p2 = (0, 0, 30); the target lies
    d cm from p2 in the direction u = (sin ry, 0, cos ry), approached along u, with its
    orientation segment running back through p2. Link 2 has 20 cm of material."""
    u = np.array([math.sin(math.radians(ry)), 0.0, math.cos(math.radians(ry))])
    p2 = np.array([0.0, 0.0, 30.0])
    t = p2 + d * u
    task = validate_task(Task(
        targets=(Target(position=tuple(t), orientation=(0.0, ry),
                        segment_end=tuple(t - 40.0 * u)),),
        n_links=2, length_bounds=(10.0, 50.0), angle_bounds_x=(-90.0, 90.0),
        angle_bounds_y=(-90.0, 90.0), body_radius=r))
    p = SGRProblem(task)
    return p, np.array([0.0, 0.0, 30.0, 20.0])  # θx_2, θy_2 (genotype), l_1, l_2


def test_two_links_cut_on_the_bent_link():
    p, x = _two_links(15.0, 2.0)
    d = p.decode(x)
    c = d.configurations[0]
    assert c.eps == 2 and c.n_bar == 2 and c.reached and c.ik == 0.0
    np.testing.assert_allclose(c.joint_angles[1], [0.0, 60.0], atol=1e-12)
    # the re-aimed link bends 60°: 15 cm of reach takes √3 + √(15² − 1²) cm of material
    cut = S3 + math.sqrt(224.0)
    assert c.l_cut == pytest.approx(cut, rel=1e-14)
    assert d.objectives["LEN"] == pytest.approx(30.0 + cut, rel=1e-14)
    np.testing.assert_allclose(c.nodes, [[0, 0, 0], [0, 0, 30], p.task.targets[0].position],
                               atol=1e-12)
    np.testing.assert_allclose(d.effective_lengths[0], [30.0, 15.0], rtol=1e-14)
    assert d.feasible
    # without the body the same robot cuts 15 cm
    p0, _ = _two_links(15.0, 0.0)
    assert p0.decode(x).configurations[0].l_cut == pytest.approx(15.0, rel=1e-14)


def test_two_links_out_of_reach_only_with_the_loss():
    # link 2 bent 60° reaches b(60°, 20, 2) = √(404 − 40√3) ≈ 18.295 cm: 19 cm is too far
    reach = math.sqrt(404 - 40 * S3)
    p, x = _two_links(19.0, 2.0)
    c = p.decode(x).configurations[0]
    assert not c.reached and c.n_bar == 2 and c.l_cut == 20.0
    assert c.constraints[8] == pytest.approx(19.0 - reach, rel=1e-12)
    np.testing.assert_allclose(c.nodes[2], [reach * math.sin(math.radians(60)), 0,
                                            30 + reach * 0.5], atol=1e-12)
    p0, _ = _two_links(19.0, 0.0)
    c0 = p0.decode(x).configurations[0]
    assert c0.reached and c0.l_cut == pytest.approx(19.0)


def test_two_links_gripper_room_is_the_reach():
    """g5 asks for lmin (10 cm) of room between the last joint and the target: 9 cm of
    reach fails by 1 cm although its material, √3 + √80 ≈ 10.67 cm, is longer than lmin."""
    p, x = _two_links(9.0, 2.0)
    c = p.decode(x).configurations[0]
    assert c.l_cut == pytest.approx(S3 + math.sqrt(80.0)) and c.l_cut > 10.0
    assert c.constraints[4] == pytest.approx(1.0, rel=1e-12)


def test_two_links_genotype_bend_moves_the_tip():
    """The genotype bends joint 2 by 90° about y: link 2 (20 cm) runs along +x and reaches
    √(18² + 2²) = √328 cm. The target 5 cm beyond that tip, its segment ending 2 cm before
    it, makes the tip the closest node: unreachable by 5 cm, IK 2 cm."""
    tip = math.sqrt(328.0)
    t = (tip + 5.0, 0.0, 30.0)
    task = validate_task(Task(
        targets=(Target(position=t, orientation=(0.0, 90.0), segment_end=(tip + 2, 0, 30)),),
        n_links=2, length_bounds=(10.0, 50.0), angle_bounds_x=(-90.0, 90.0),
        angle_bounds_y=(-90.0, 90.0), body_radius=2.0))
    p = SGRProblem(task, round_decimals=None)
    c = p.decode(np.array([0.0, 90.0, 30.0, 20.0])).configurations[0]
    assert c.eps == 3 and not c.reached
    np.testing.assert_allclose(c.nodes, [[0, 0, 0], [0, 0, 30], [tip, 0, 30]], atol=1e-12)
    assert c.ik == pytest.approx(2.0, abs=1e-12)
    assert c.constraints[8] == pytest.approx(5.0, abs=1e-12)
    np.testing.assert_allclose(c.everted_lengths, [30.0, 20.0])  # material, fully everted


# --- the whole evaluation with r > 0 -------------------------------------------------------

@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(task=tasks(), f=st.floats(0.05, 0.95), seed=st.integers(0, 2**32 - 1))
def test_invariants_with_material_loss(task, f, seed):
    lmin = task.length_bounds[0]
    wx = max(map(abs, task.angle_bounds_x))
    wy = max(map(abs, task.angle_bounds_y))
    r = f * largest_body_radius(lmin, wx, wy)
    # the body keeps r from the z-limits and the obstacles: a home base within r of them
    # is an invalid task (every configuration would collide), so keep the limits r away
    hz, (z0, z1) = task.home_base.position[2], task.z_limits
    try:
        task = validate_task(dataclasses.replace(
            task, body_radius=r, z_limits=(min(z0, hz - r - 1.0), max(z1, hz + r + 1.0))))
    except TaskError:
        assume(False)  # an obstacle within r of the home base
    p = SGRProblem(task)
    rng = np.random.default_rng(seed)
    X = rng.uniform(p.xl, p.xu, (6, p.n_var))
    ev = p.evaluation(X)
    assert np.all(np.isfinite(ev.F)) and np.all(np.isfinite(ev.G)) and np.all(ev.G >= 0)
    for i in range(len(X)):
        d = p.decode(X[i])
        E = d.effective_lengths
        for c in d.configurations:
            # nodes are the effective lengths apart, and the robot rebuilt from the
            # design's angles and material lands on them
            seg = np.linalg.norm(np.diff(c.nodes, axis=0), axis=1)
            np.testing.assert_allclose(seg, E[c.target], rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(
                built_nodes(c.joint_angles, c.everted_lengths, task.body_radius,
                            task.home_base.position, task.home_base.orientation),
                c.nodes, atol=1e-9)
            t = np.asarray(task.targets[c.target].position)
            if c.reached and c.eps <= task.n_links:
                tip, pe = c.nodes[c.n_bar], c.nodes[c.eps - 1]
                if np.linalg.norm(tip - t) > 1e-7:
                    # only a rest shorter than the bend alone spans: the tip passes the
                    # target, and the joint limits or the gripper room fail
                    assert c.n_bar == c.eps
                    assert np.linalg.norm(tip - pe) > np.linalg.norm(t - pe)
                    assert c.constraints[:5].max() > 0
                u = c.nodes[c.eps] - c.nodes[c.eps - 1]
                v = t - c.nodes[c.eps - 1]
                if np.linalg.norm(u) > 1e-9 and np.linalg.norm(v) > 1e-9:
                    assert u @ v / np.linalg.norm(u) / np.linalg.norm(v) == pytest.approx(
                        1.0, abs=1e-9)
        # LEN counts material
        assert d.objectives["LEN"] == pytest.approx(
            max(c.everted_lengths.sum() for c in d.configurations), rel=1e-12)


def _digest(problem: SGRProblem, seed: int) -> str:
    rng = np.random.default_rng(seed)
    X = rng.uniform(problem.xl, problem.xu, (300, problem.n_var))
    X[:20] = np.where(rng.random((20, problem.n_var)) < 0.5, problem.xl, problem.xu)
    ev = problem.evaluate_psi(problem.psi_from_x(X), nodes=True)
    h = hashlib.sha256()
    for a in (ev.F, ev.G, ev.penalty, ev.phenotype, ev.und, ev.nodes):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


@pytest.mark.parametrize("k, options, digest", [
    (1, {}, "4a6bbc65faafb658"),
    (1, {"full_sweep_at_eps": True, "round_decimals": None}, "92f72a74fe86b128"),
    (2, {}, "0af8053434ff4b02"),
    (2, {"full_sweep_at_eps": True, "round_decimals": None}, "901872d1d2068d38"),
    (3, {}, "456eca1b1f4b7fc4"),
    (3, {"full_sweep_at_eps": True, "round_decimals": None}, "0ca267193980aae5"),
])
def test_without_a_body_radius_every_output_is_todays(k, options, digest):
    """F, G, the penalty, the phenotype, UND and the nodes of 300 genotypes, bit for bit
    as before the loss model existed (digests pinned from that version)."""
    task = paper_task(k)
    assert task.body_radius == 0.0
    assert _digest(SGRProblem(task, **options), k) == digest


def test_paper_task_hashes_are_unchanged():
    """The study's seeds hash the task's canonical JSON: body_radius 0 is not written, so
    the paper tasks keep the hashes they had (pinned from before the key existed)."""
    from pymoo_sgr.study.seeds import task_hash

    assert [task_hash(paper_task(k)) for k in (1, 2, 3)] == [1031267549, 1860762226,
                                                              2686814057]
    t = paper_task(1)
    assert "body_radius" not in task_to_dict(t)
    assert task_hash(dataclasses.replace(t, body_radius=2.0)) != task_hash(t)


# --- the task-file key --------------------------------------------------------------------

def _file(**extra) -> dict:
    return {"version": 1, "targets": [{"position": [50, 0, 100]}], **extra}


def test_body_radius_round_trips():
    t = task_from_dict(_file(body_radius=1.5))
    assert t.body_radius == 1.5
    assert task_to_dict(t)["body_radius"] == 1.5
    assert loads_task(dumps_task(t, "json"), "json") == t
    assert loads_task(dumps_task(t, "yaml")) == t
    assert task_from_dict(_file()).body_radius == 0.0
    assert "body_radius" not in task_to_dict(task_from_dict(_file(body_radius=0)))
    assert math.copysign(1, task_from_dict(_file(body_radius=-0.0)).body_radius) == 1


@pytest.mark.parametrize("value, message", [
    (-1, "body_radius: expected a finite number >= 0 (cm), got -1"),
    (float("nan"), "body_radius: expected a finite number >= 0 (cm), got nan"),
    (float("inf"), "body_radius: expected a finite number >= 0 (cm), got inf"),
    (True, "body_radius: expected a finite number >= 0 (cm), got True"),
    ("2", "body_radius: expected a finite number >= 0 (cm), got '2'"),
])
def test_bad_body_radius(value, message):
    with pytest.raises(TaskError) as err:
        task_from_dict(_file(body_radius=value))
    assert err.value.problems == [message]
    with pytest.raises(TaskError) as err:
        SGRProblem(Task(targets=(Target((50.0, 0.0, 100.0)),), body_radius=value))
    assert err.value.problems == [message]


def test_radius_leaving_no_length():
    """The paper's links (lmin 25 cm) bent to ±45° on both axes keep a straight part up to
    r ≈ 18.51 cm; a larger radius is one error on body_radius, before any evaluation."""
    assert largest_body_radius(25.0, 45.0, 45.0) == pytest.approx(18.5089, abs=1e-4)
    task = dataclasses.replace(paper_task(1), body_radius=20.0)
    with pytest.raises(TaskError) as err:
        SGRProblem(task)
    (problem,) = err.value.problems
    assert problem.startswith("body_radius: 20 cm leaves a link no length")
    assert "lmin = 25 cm" in problem and "below 18.51 cm" in problem
    with pytest.raises(TaskError, match="body_radius: 30 cm leaves a link no length"):
        task_from_dict(_file(body_radius=30, length_bounds=[25, 70]))
    # tighter joints leave more: ±10° allows a radius beyond the link itself
    assert largest_body_radius(25.0, 10.0, 10.0) > 25.0
    # (z-limits 30 cm above the home base: a body of radius 26 must keep 26 cm from them)
    validate_task(dataclasses.replace(paper_task(1), angle_bounds_x=(-10.0, 10.0),
                                      angle_bounds_y=(-10.0, 10.0), body_radius=26.0,
                                      z_limits=(-30.0, 150.0)))


def test_cli_shows_and_validates_the_radius(tmp_path, capsys):
    from pymoo_sgr.cli import main

    good = tmp_path / "good.yaml"
    good.write_text(dumps_task(task_from_dict(_file(body_radius=2.0))))
    assert main(["tasks", "show", str(good)]) == 0
    out, err = capsys.readouterr()
    assert "body_radius: 2.0" in out and "body radius 2 cm (material lost in bends)" in err
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\nbody_radius: -2\ntargets: [{position: [50, 0, 100]}]\n")
    assert main(["tasks", "validate", str(bad)]) == 1
    out, _ = capsys.readouterr()
    assert "body_radius: expected a finite number >= 0 (cm), got -2" in out


# --- outputs: summary, cut list, design file, picture -----------------------------------

@pytest.fixture(scope="module")
def lossy_design():
    from pymoo.optimize import minimize

    from pymoo_sgr import paper_settings

    p = SGRProblem(dataclasses.replace(paper_task(1), body_radius=2.0))
    res = minimize(p, paper_settings()[0].build(pop_size=100), ("n_gen", 100), seed=1)
    return p.decode(res.X)


def test_paper_ga_finds_a_design_under_the_loss_model(lossy_design):
    """Paper Task 1 with r = 2 cm, the paper's GA (setting 1) at N = 100, G = 100."""
    d = lossy_design
    assert d.feasible and d.objectives["IK"] < 0.5
    assert "material lost in bends: on, body radius 2 cm" in d.summary()
    # it is a design for the bent robot: its cut lengths exceed what they reach
    E = d.effective_lengths
    for c in d.configurations:
        assert c.everted_lengths[c.eps - 1] > E[c.target, c.eps - 1]


def test_cutlist_and_design_file_say_material(lossy_design, tmp_path):
    import csv
    import json

    from pymoo_sgr import load_design, save_design, write_cutlist
    from pymoo_sgr.export import cutlist_rows

    d = lossy_design
    rows = cutlist_rows(d)
    assert all(r["body_radius_cm"] == 2.0 for r in rows)
    for c in d.configurations:
        np.testing.assert_allclose([r[f"target{c.target + 1}_everted_cm"] for r in rows],
                                   c.everted_lengths[:len(rows)], atol=1e-4)
        np.testing.assert_allclose([r[f"target{c.target + 1}_reach_cm"] for r in rows],
                                   d.effective_lengths[c.target, :len(rows)], atol=1e-4)
    with write_cutlist(d, tmp_path / "cut.csv").open() as fh:
        assert "target1_reach_cm" in next(csv.reader(fh))
    path = save_design(d, tmp_path / "design.json")
    data = json.loads(path.read_text())
    assert data["material_loss"]["body_radius_cm"] == 2.0
    assert data["task"]["body_radius"] == 2.0
    np.testing.assert_allclose(data["configurations"][0]["effective_lengths"],
                               d.effective_lengths[0])
    back = load_design(path, verify=True)
    assert back.task.body_radius == 2.0 and back.objectives == d.objectives
    # without the model, neither the note nor the extra columns
    plain = SGRProblem(paper_task(1)).decode(d.x)
    assert "body_radius_cm" not in cutlist_rows(plain)[0]
    from pymoo_sgr.export import design_to_dict

    assert "material_loss" not in design_to_dict(plain)
    assert "effective_lengths" not in design_to_dict(plain)["configurations"][0]


def test_picture_caption_names_the_radius(lossy_design):
    from pymoo_sgr.plot import design_caption

    assert "material lost in bends (body radius 2 cm)" in design_caption(lossy_design)


def test_todays_design_misses_when_built_with_a_body():
    """A design made without the loss model, cut and steered as designed but built with a
    2 cm body: every node after a bend falls short and the targets are missed."""
    from pymoo.optimize import minimize

    from pymoo_sgr import paper_settings

    p0 = SGRProblem(paper_task(1))
    res = minimize(p0, paper_settings()[0].build(pop_size=40), ("n_gen", 30), seed=2)
    d = p0.decode(res.X)
    task = paper_task(1)
    for c in d.configurations:
        built = built_nodes(c.joint_angles, c.everted_lengths, 2.0)
        t = np.asarray(task.targets[c.target].position)
        assert c.reached and np.linalg.norm(c.nodes[c.n_bar] - t) < 1e-6
        assert np.linalg.norm(built[c.n_bar] - t) > 0.5  # misses by more than IK's bin
        np.testing.assert_allclose(built_nodes(c.joint_angles, c.everted_lengths, 0.0),
                                   c.nodes, atol=1e-9)


def test_figure_script_writes_the_picture(tmp_path):
    import runpy
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "docs" / "images" / "material_loss.py"
    out = tmp_path / "loss.png"
    ns = runpy.run_path(str(script))
    ns["main"]([str(out)])
    assert out.stat().st_size > 10_000
