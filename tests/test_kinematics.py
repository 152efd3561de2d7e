"""The kinematics kernels: our sine/cosine in degrees, Rx·Ry, and forward kinematics."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pymoo_sgr import SGRProblem, paper_task
from pymoo_sgr.kinematics import rotation_xy, sincos_deg, sincos_deg_array


def _libm(a: float) -> tuple[float, float]:
    """sin, cos of a degrees by the C library, reduced exactly to (−180, 180] first."""
    r = math.radians(math.remainder(a, 360.0))
    return math.sin(r), math.cos(r)


@settings(max_examples=2000, deadline=None)
@given(a=st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False))
def test_sincos_deg_agrees_with_the_c_library(a):
    s, c = sincos_deg(a)
    ls, lc = _libm(a)
    # both are within ~1.5 ulp of the truth: a few ulp of 1 apart at most
    assert abs(s - ls) <= 4e-16 and abs(c - lc) <= 4e-16
    assert abs(s * s + c * c - 1.0) <= 1e-15


def test_sincos_deg_is_exact_at_the_quadrant_angles():
    for k in range(-8, 9):
        s, c = sincos_deg(90.0 * k)
        assert (s, c) == ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))[k % 4]
    # elsewhere the argument's rounding (π/180) allows an ulp, as in the C library
    assert abs(sincos_deg(30.0)[0] - 0.5) <= 1.2e-16
    assert abs(sincos_deg(45.0)[0] - math.sqrt(0.5)) <= 1.2e-16


def test_sincos_deg_symmetries():
    a = np.random.default_rng(0).uniform(-720, 720, 5000)
    for x in a:
        s, c = sincos_deg(x)
        assert sincos_deg(-x) == (-s, c)
        s2, c2 = sincos_deg(x + 360.0)
        assert abs(s2 - s) <= 1e-13 and abs(c2 - c) <= 1e-13


def test_sincos_deg_array_is_the_scalar_kernel():
    a = np.random.default_rng(1).uniform(-200, 200, (7, 13))
    s, c = np.empty_like(a), np.empty_like(a)
    sincos_deg_array(a, s, c)
    for idx in np.ndindex(a.shape):
        assert (s[idx], c[idx]) == sincos_deg(a[idx])


def test_rotation_xy_is_rx_times_ry():
    for rx, ry in [(0, 0), (30, -45), (-90, 10), (170, 95)]:
        ax, ay = math.radians(rx), math.radians(ry)
        Rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)],
                       [0, math.sin(ax), math.cos(ax)]])
        Ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0],
                       [-math.sin(ay), 0, math.cos(ay)]])
        R = rotation_xy(rx, ry)
        np.testing.assert_allclose(R, Rx @ Ry, atol=1e-15)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)


def test_forward_kinematics_matches_a_numpy_chain():
    """Nodes up to ε (the phenotype keeps the FK nodes there) against a plain numpy FK."""
    problem = SGRProblem(paper_task(2))
    X = np.random.default_rng(2).uniform(problem.xl, problem.xu, (20, problem.n_var))
    ev = problem.evaluate_psi(problem.psi_from_x(X))
    psi = problem.psi_from_x(X)
    for i in range(len(X)):
        for k in range(problem.n_targets):
            R = rotation_xy(*problem.task.home_base.orientation)
            p = np.asarray(problem.task.home_base.position, dtype=float)
            nodes = [p]
            for j in range(problem.n_links):
                R = R @ rotation_xy(psi[i, 2 * k, j], psi[i, 2 * k + 1, j])
                p = p + psi[i, -1, j] * R[:, 2]
                nodes.append(p)
            eps = ev.eps[i, k]
            np.testing.assert_allclose(ev.nodes[i, k, :eps], np.array(nodes)[:eps], atol=1e-9)


def test_building_blocks_compile_without_reference_counting():
    """The kernels' building blocks are compiled without numba's NRT (pymoo_sgr._jit):
    with it, every array argument of their calls costs atomic reference-count updates
    (a quarter of the evaluation time). Fails if numba stops offering the option."""
    from pymoo_sgr import constraints, geometry, kinematics, objectives, phenotype

    blocks = [kinematics.forward_kinematics, kinematics.sincos_deg_array, kinematics.reaim,
              phenotype.phenotype, objectives.undulation, objectives.objective_row,
              constraints.config_constraints, constraints.penalty_terms,
              geometry.segment_hits_cylinder, geometry.segment_hits_any]
    for f in blocks:
        assert f.targetoptions.get("_nrt") is False, f.__name__
