"""The body's thickness in collisions: body_radius + clearance = d keeps the centre line
d away from every obstacle and the z-limits (g7, g8, the tolerance analysis); d = 0 is
the paper's model, bit for bit."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pymoo_sgr import (
    Cylinder,
    SGRProblem,
    Target,
    Task,
    orientation_from_direction,
    paper_task,
    tolerance,
)
from pymoo_sgr.core.errors import TaskError
from pymoo_sgr.model.geometry import (
    collision_cylinders,
    collision_z_limits,
    cylinder_array,
    inflate_cylinders,
)
from pymoo_sgr.task import task_from_dict, task_to_dict, validate_task

PILLAR_R = 12.0


def _straight_past_pillar(gap: float, body_radius: float = 0.0, clearance: float = 0.0,
                          z_limits=(-20.0, 150.0)) -> Task:
    """Two 50 cm links hang straight down from the home base along the z-axis; a pillar
    of radius 12 stands with its surface ``gap`` cm from that line, from z = 20 to the
    floor (beside the robot from z = 20 to its tip at 100; clear of the home base); the
    target is straight below at the tip."""
    return Task(targets=(Target(position=(0.0, 0.0, 100.0), orientation=(0.0, 0.0),
                                segment_end=(0.0, 0.0, 40.0)),),
                obstacles=(Cylinder(x=PILLAR_R + gap, y=0.0, z_base=150.0, radius=PILLAR_R,
                                    height=130.0),),
                n_links=2, length_bounds=(25.0, 70.0), body_radius=body_radius,
                clearance=clearance, z_limits=z_limits, name="pillar")


def _straight(task: Task):
    problem = SGRProblem(task)
    x = np.zeros(problem.n_var)
    x[-2:] = 50.0
    return problem.decode(x)


# --- the done-when test: collides iff body_radius + clearance > g -------------------------
@pytest.mark.parametrize("gap", [0.5, 3.0, 7.25])
@pytest.mark.parametrize("body_radius,clearance", [
    (0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (2.0, 1.5), (0.5, 6.0), (2.5, 5.0), (0.0, 9.0)])
def test_a_straight_robot_beside_a_pillar_collides_iff_the_margin_exceeds_the_gap(
        gap, body_radius, clearance):
    d = _straight(_straight_past_pillar(gap, body_radius, clearance))
    c = d.configurations[0]
    assert c.ik == 0.0  # the tip is on the target: only the collision is in question
    assert (c.constraints[6] > 0) == (body_radius + clearance > gap)
    assert d.feasible == (body_radius + clearance <= gap)


@pytest.mark.parametrize("body_radius,clearance", [(2.0, 0.0), (0.0, 2.0), (1.0, 1.0)])
def test_touching_counts_at_a_margin_equal_to_the_gap(body_radius, clearance):
    """The package's rule "touching counts" holds for the grown obstacle too: a centre
    line exactly d from the surface (here 2 cm, exact in floating point) collides."""
    c = _straight(_straight_past_pillar(2.0, body_radius, clearance)).configurations[0]
    assert c.constraints[6] > 0
    assert _straight(_straight_past_pillar(2.0 + 1e-9, body_radius, clearance)
                     ).configurations[0].constraints[6] == 0


@settings(max_examples=40, deadline=None)
@given(gap=st.floats(0.1, 12.0), r=st.floats(0.0, 3.0), c=st.floats(0.0, 12.0))
def test_collides_iff_margin_exceeds_gap_property(gap, r, c):
    if abs(r + c - gap) < 1e-6:
        return  # within rounding of touching
    d = _straight(_straight_past_pillar(gap, r, c))
    assert (d.configurations[0].constraints[6] > 0) == (r + c > gap)


def test_the_pillars_rim_is_grown_by_the_margin_too():
    """A short pillar whose top is 3 cm below the robot's tip: the square-edged grown
    cylinder (z-range widened by d) reaches the tip when d ≥ 3."""
    def task(clearance):
        return Task(targets=(Target(position=(0.0, 0.0, 100.0), segment_end=(0, 0, 40.0)),),
                    obstacles=(Cylinder(x=0.0, y=0.0, z_base=150.0, radius=5.0,
                                        height=47.0),),
                    n_links=2, clearance=clearance)
    for cl, hit in ((0.0, False), (2.5, False), (3.5, True)):
        assert (_straight(task(cl)).configurations[0].constraints[6] > 0) == hit


def test_a_node_within_the_margin_of_the_z_limits_collides():
    """Links of 70 and 30 cm straight down, zmax = 100: node 2 at z = 70 is outside the
    narrowed z-range (z > zmax − d) once d > 30 (the g7 walk checks nodes 1..n̄)."""
    for cl, hit in ((29.0, False), (31.0, True)):
        task = replace(_straight_past_pillar(50.0), obstacles=(), z_limits=(-50.0, 100.0),
                       clearance=cl)
        problem = SGRProblem(task)
        x = np.zeros(problem.n_var)
        x[-2:] = (70.0, 30.0)
        g = problem.evaluation(x).g[0, 0]
        assert (g[6] > 0) == hit


def test_steering_stubs_keep_the_margin():
    """g8: at joint 2, (0, 0, 50), the straight steering stub (lmin = 25 cm, along link
    1, down) ends 3 cm above a pillar's top on the axis, while the re-aimed link 2 turns
    away toward the target: d = 2 clears it, d = 4 does not."""
    t, b = np.array([30.0, 0.0, 70.0]), np.array([0.0, 0.0, 25.0])

    def task(clearance):
        return Task(targets=(Target(position=tuple(t), orientation=orientation_from_direction(
            t - b), segment_end=tuple(b)),),
            obstacles=(Cylinder(x=0.0, y=0.0, z_base=150.0, radius=4.0, height=72.0),),
            n_links=2, clearance=clearance)
    hits = []
    for cl in (0.0, 2.0, 4.0):
        problem = SGRProblem(task(cl))
        x = np.zeros(problem.n_var)
        x[-2:] = (50.0, 40.0)
        ev = problem.evaluation(x)
        assert ev.eps[0, 0] == 2 and ev.g[0, 0, 6] == 0  # re-aimed at joint 2, links clear
        hits.append(bool(ev.g[0, 0, 7] > 0))
    assert hits == [False, False, True]


# --- d = 0 is today's model; the arrays ----------------------------------------------------
@pytest.mark.parametrize("k", [1, 2, 3])
def test_without_a_margin_the_scene_is_todays(k):
    task = paper_task(k)
    assert task.collision_margin == 0.0
    cyls = collision_cylinders(task)
    np.testing.assert_array_equal(cyls, cylinder_array(task))
    assert collision_z_limits(task).tolist() == list(task.z_limits)
    assert inflate_cylinders(cyls, 0.0) is cyls


def test_inflated_cylinders_by_hand():
    cyls = np.array([[1.0, 2.0, 10.0, 50.0, 3.0]])
    np.testing.assert_array_equal(inflate_cylinders(cyls, 1.5), [[1.0, 2.0, 8.5, 51.5, 4.5]])
    np.testing.assert_array_equal(cyls, [[1.0, 2.0, 10.0, 50.0, 3.0]])  # not changed


def test_a_margin_only_adds_collisions_on_random_designs():
    """Growing the obstacles never removes a collision (monotone in d)."""
    rng = np.random.default_rng(3)
    base = SGRProblem(paper_task(2))
    X = rng.uniform(base.xl, base.xu, (200, base.n_var))
    g_prev = base.evaluation(X).g
    for cl in (0.5, 2.0, 6.0):
        g = SGRProblem(replace(paper_task(2), clearance=cl)).evaluation(X).g
        assert np.all((g[..., 6] > 0) >= (g_prev[..., 6] > 0))
        assert np.all((g[..., 7] > 0) >= (g_prev[..., 7] > 0))
        np.testing.assert_array_equal(g[..., :6], g_prev[..., :6])  # only g7, g8 change
        g_prev = g
    assert (g_prev[..., 6] > 0).sum() > (base.evaluation(X).g[..., 6] > 0).sum()


def test_tolerance_analysis_sees_the_margin():
    """σ = 0: the tolerance analysis's collisions are the design's, margin included."""
    d = _straight(_straight_past_pillar(3.0, 0.0, 4.0))
    r = tolerance(d, samples=3, sigma_length=0.0, sigma_angle=0.0)
    assert r.collides.all()
    d = _straight(_straight_past_pillar(3.0, 0.0, 2.0))
    assert not tolerance(d, samples=3, sigma_length=0.0, sigma_angle=0.0).collides.any()


# --- the task key ----------------------------------------------------------------------------
def test_clearance_round_trips_and_is_not_written_when_zero():
    t = replace(paper_task(1), clearance=2.5)
    d = task_to_dict(t)
    assert d["clearance"] == 2.5
    assert task_from_dict(d) == t
    assert "clearance" not in task_to_dict(paper_task(1))


@pytest.mark.parametrize("value,message", [
    (-1.0, "clearance: expected a finite number >= 0 (cm), got -1.0"),
    ("2", "clearance: expected a finite number >= 0 (cm), got '2'"),
    (float("nan"), "clearance"),
    (True, "clearance"),
])
def test_bad_clearance(value, message):
    d = task_to_dict(paper_task(1))
    d["clearance"] = value
    with pytest.raises(TaskError, match=message.replace("(", r"\(").replace(")", r"\)")):
        task_from_dict(d)


def test_a_home_base_within_the_margin_is_one_error():
    d = task_to_dict(paper_task(1))
    d["clearance"] = 25.0  # home at z = 0, zmin = -20
    with pytest.raises(TaskError, match=r"home_base.position: z = 0 lies within body_radius "
                                        r"\+ clearance = 25 cm of z_limits"):
        task_from_dict(d)
    with pytest.raises(TaskError, match=r"home_base.position: .* lies within body_radius "
                                        r"\+ clearance = 4 cm of obstacles\[0\]"):
        validate_task(replace(_straight_past_pillar(50.0), clearance=4.0, obstacles=(
            Cylinder(x=14.0, y=0.0, z_base=150.0, radius=12.0, height=150.0),)))


def test_the_scene_plot_draws_the_grown_obstacles():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pymoo_sgr.plot import plot_design

    def gids(design):
        fig = plot_design(design)
        out = {a.get_gid() for ax in fig.axes for a in ax.get_children()}
        plt.close(fig)
        return out

    assert "margin-0" in gids(_straight(_straight_past_pillar(5.0, 0.0, 2.0)))
    assert "margin-0" not in gids(_straight(_straight_past_pillar(5.0)))
