"""The kinematics kernels: our sine/cosine in degrees, Rx·Ry, and forward kinematics."""

from __future__ import annotations

import math
from dataclasses import replace

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from pymoo_sgr import HomeBase, SGRProblem, paper_task
from pymoo_sgr.core import _jit
from pymoo_sgr.model.kinematics import rotation_xy, sincos_deg, sincos_deg_array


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


def _tilted(task):
    """The task with its base moved and tilted, and a first joint that steers."""
    return replace(task, home_base=HomeBase((4.0, -3.0, 2.0), (12.0, -20.0)),
                   first_joint_fixed=False)


@pytest.mark.parametrize("make", [lambda: paper_task(2), lambda: _tilted(paper_task(2)),
                                  lambda: replace(paper_task(1), first_joint_angle=(7.0, -4.0))],
                         ids=["paper", "tilted-base-free-first-joint", "fixed-angle-first-joint"])
def test_forward_kinematics_matches_a_numpy_chain(make):
    """Nodes up to ε (the phenotype keeps the FK nodes there) against a plain numpy FK
    from the home base's pose through every joint, the first one included."""
    problem = SGRProblem(make())
    X = np.random.default_rng(2).uniform(problem.xl, problem.xu, (20, problem.n_var))
    ev = problem.evaluate_psi(problem.psi_from_x(X))
    psi = problem.psi_from_x(X)
    task = problem.task
    if task.first_joint_fixed:
        assert np.all(psi[:, :-1:2, 0] == task.first_joint_angle[0])
        assert np.all(psi[:, 1:-1:2, 0] == task.first_joint_angle[1])
    else:  # the first joint's angles are genes: they vary
        assert np.ptp(psi[:, :-1, 0]) > 10
    for i in range(len(X)):
        for k in range(problem.n_targets):
            R = rotation_xy(*task.home_base.orientation)
            p = np.asarray(task.home_base.position, dtype=float)
            nodes = [p]
            for j in range(problem.n_links):
                R = R @ rotation_xy(psi[i, 2 * k, j], psi[i, 2 * k + 1, j])
                p = p + psi[i, -1, j] * R[:, 2]
                nodes.append(p)
            eps = ev.eps[i, k]
            np.testing.assert_allclose(ev.nodes[i, k, :eps], np.array(nodes)[:eps], atol=1e-9)
            assert np.all(ev.nodes[i, k, 0] == task.home_base.position)


def test_a_tilted_base_points_the_first_link_along_its_axis():
    """Hand case: a base tilted by rx = 90° points a straight robot along −y (Rx(90°)·e_z)."""
    task = replace(paper_task(1), home_base=HomeBase((0.0, 0.0, 10.0), (90.0, 0.0)))
    problem = SGRProblem(task)
    psi = problem.psi_from_x(problem.xl)  # every angle at its lower bound
    psi[:-1] = 0.0
    psi[-1] = 30.0
    ev = problem.evaluate_psi(psi[None])
    eps = ev.eps[0, 0]
    want = np.array([[0.0, -30.0 * j, 10.0] for j in range(eps)])
    np.testing.assert_allclose(ev.nodes[0, 0, :eps], want, atol=1e-12)


@pytest.mark.skipif(not _jit._NO_NRT, reason="this numba cannot switch its runtime off")
def test_the_kernel_decorator_switches_numba_reference_counting_off():
    """Functions compiled with ``_jit.kernel`` run without numba's runtime (NRT): they
    cannot allocate an array (numba then refuses to compile them), and in exchange no
    array argument costs reference-count updates. Plain njit compiles the same code."""
    def allocates(n):
        return np.zeros(n).sum()

    assert njit(allocates)(3) == 0.0
    with pytest.raises(numba.core.errors.NumbaError):
        _jit.kernel(allocates)(3)

    def fills(a):
        for i in range(a.shape[0]):
            a[i] = i

    a = np.empty(4)
    _jit.kernel(fills)(a)  # writing the caller's array needs no runtime
    np.testing.assert_array_equal(a, np.arange(4.0))
