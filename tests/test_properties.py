"""Invariants of the evaluation on random tasks and genotypes (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from conftest import all_outputs
from pymoo_sgr import Cylinder, SGRProblem, Target, Task, TaskError, validate_task

coord = st.floats(-150, 150, allow_nan=False)
depth = st.floats(10, 150, allow_nan=False)
angle = st.floats(-179, 179, allow_nan=False)


@st.composite
def tasks(draw):
    n_t = draw(st.integers(1, 4))
    targets = tuple(
        Target(position=(draw(coord), draw(coord), draw(depth)),
               orientation=(draw(angle), draw(st.floats(-89, 89))),
               segment_end=None)
        for _ in range(n_t))
    obstacles = tuple(
        Cylinder(x=draw(coord), y=draw(coord), z_base=150.0,
                 radius=draw(st.floats(2, 25)), height=draw(st.floats(5, 150)))
        for _ in range(draw(st.integers(0, 6))))
    lmin = draw(st.floats(5, 40))
    amax = draw(st.floats(10, 90))
    task = Task(targets=targets, obstacles=obstacles, n_links=draw(st.integers(2, 12)),
                length_bounds=(lmin, lmin + draw(st.floats(1, 50))),
                angle_bounds_x=(-amax, amax), angle_bounds_y=(-amax, draw(st.floats(5, 90))))
    try:
        return validate_task(task)
    except TaskError:
        assume(False)


def _check_invariants(problem: SGRProblem, X: np.ndarray) -> None:
    out = all_outputs(problem, X)
    assert np.all(np.isfinite(out["F"])) and np.all(np.isfinite(out["G"]))
    assert np.all(np.isfinite(out["sgr_penalty"]))
    assert np.all(out["G"] >= 0)
    n = problem.n_links
    for i in range(len(X)):
        d = problem.decode(X[i])
        lens = d.link_lengths
        for c in d.configurations:
            # FK and the phenotype keep every link's everted length
            seg = np.linalg.norm(np.diff(c.nodes, axis=0), axis=1)
            np.testing.assert_allclose(seg, c.everted_lengths, rtol=1e-9, atol=1e-9)
            assert 2 <= c.eps <= n + 1
            assert c.n_bar >= min(c.eps, n)
            assert 0 <= c.l_cut <= lens[c.n_bar - 1] + 1e-12
            t = np.asarray(problem.task.targets[c.target].position)
            if c.reached:
                np.testing.assert_allclose(c.nodes[c.n_bar], t, atol=1e-7)
            elif c.eps <= n:  # unreachable: all remaining links everted, shortfall in g9
                assert c.n_bar == n and c.constraints[8] > 0
            if c.eps <= n:
                # the re-aimed link ε points at the target
                u = c.nodes[c.eps] - c.nodes[c.eps - 1]
                v = t - c.nodes[c.eps - 1]
                if np.linalg.norm(u) > 1e-9 and np.linalg.norm(v) > 1e-9:
                    cos = u @ v / np.linalg.norm(u) / np.linalg.norm(v)
                    assert cos == pytest.approx(1.0, abs=1e-9)
            # g1..g4 are the distances of θε outside the bounds
            ax, ay = c.joint_angles[c.eps - 1] if c.eps <= n else (0.0, 0.0)
            if c.eps <= n:
                bx, by = problem.task.angle_bounds_x, problem.task.angle_bounds_y
                np.testing.assert_allclose(c.constraints[:4], [
                    max(0, bx[0] - ax), max(0, ax - bx[1]), max(0, by[0] - ay),
                    max(0, ay - by[1])])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(task=tasks(), seed=st.integers(0, 2**32 - 1))
def test_invariants_on_random_tasks(task, seed):
    problem = SGRProblem(task)
    rng = np.random.default_rng(seed)
    X = rng.uniform(problem.xl, problem.xu, (8, problem.n_var))
    X[0] = problem.xl  # corners of the box are within bounds too
    X[1] = problem.xu
    _check_invariants(problem, X)


def _line_task(**kw) -> Task:
    return validate_task(Task(targets=(Target(position=(0.0, 0.0, 100.0), **kw),),
                              n_links=5, length_bounds=(10.0, 40.0)))


def test_straight_robot_degenerate_cases():
    """A straight robot along z: nodes lie exactly on the segment; the target is a node."""
    # segment along the z axis through every node; target at the 4th node (3 × 33.33..)
    task = validate_task(Task(
        targets=(Target(position=(0.0, 0.0, 100.0), segment_end=(0.0, 0.0, 0.0)),),
        n_links=5, length_bounds=(10.0, 40.0)))
    p = SGRProblem(task)
    psi = np.zeros((3, 5))
    psi[-1] = [100 / 3, 100 / 3, 100 / 3, 30.0, 30.0]
    X = p.x_from_psi(psi)[None]
    _check_invariants(p, X)
    d = p.decode(X[0])
    c = d.configurations[0]
    assert c.eps == 2 and c.ik == 0.0  # every node is on the segment: the first, forced ≥ 2
    # zero-length orientation segment (segment_end = target) and a target on a node
    t0 = validate_task(Task(targets=(Target(position=(0.0, 0.0, 50.0),
                                            segment_end=(0.0, 0.0, 50.0)),),
                            n_links=3, length_bounds=(10.0, 40.0)))
    p0 = SGRProblem(t0)
    psi0 = np.zeros((3, 3))
    psi0[-1] = [25.0, 25.0, 25.0]
    X0 = p0.x_from_psi(psi0)[None]
    _check_invariants(p0, X0)
    c0 = p0.decode(X0[0]).configurations[0]
    assert c0.eps == 3 and c0.l_cut == 0.0 and c0.reached
    assert c0.constraints[5] == 1  # overshoot undefined (p_ε = t): flagged


def test_tip_closest_is_unreachable():
    """ε = n+1 (the tip is the closest node): no link left, g9 = the remaining distance."""
    task = _line_task(segment_end=(0.0, 0.0, 99.0))
    p = SGRProblem(task)
    psi = np.zeros((3, 5))
    psi[-1] = [10.0] * 5
    d = p.decode(p.x_from_psi(psi))
    c = d.configurations[0]
    assert c.eps == 6 and not c.reached
    assert c.constraints[8] == pytest.approx(50.0)
    assert not d.feasible


def _steer_hits_brute(Q, j, d1, lmin, step, cyls):
    """g8 at joint j the plain way: every stub of the sweep against every cylinder."""
    import math

    from pymoo_sgr.model.geometry import segment_hits_cylinder

    q = Q[j]
    a = (q - Q[j - 1]) / np.linalg.norm(q - Q[j - 1])

    def hits(u):
        e = q + lmin * u
        return any(segment_hits_cylinder(*q, *e, cyls, k) for k in range(len(cyls)))

    if hits(a):
        return True
    b = d1 / np.linalg.norm(d1)
    k = np.cross(a, b)
    if np.linalg.norm(k) == 0:
        return False
    k = k / np.linalg.norm(k)
    total = math.degrees(math.acos(min(1.0, max(-1.0, a @ b))))
    c, s = math.cos(math.radians(step)), math.sin(math.radians(step))
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    Rm = c * np.eye(3) + s * K + (1 - c) * np.outer(k, k)
    u = a.copy()
    while math.degrees(math.acos(min(1.0, max(-1.0, u @ a)))) + step <= total:
        u = Rm @ u
        if hits(u):
            return True
    return False


@settings(max_examples=300, deadline=None)
@given(q=st.tuples(coord, coord, depth), back=st.tuples(coord, coord, coord),
       fwd=st.tuples(coord, coord, coord), lmin=st.floats(5, 40),
       cyl=st.lists(st.tuples(st.floats(-60, 60), st.floats(-60, 60), st.floats(2, 25),
                              st.floats(5, 150)), min_size=1, max_size=6))
def test_steering_sweep_culling_changes_nothing(q, back, fwd, lmin, cyl):
    """The kernel culls cylinders the swept sector cannot reach; the plain sweep agrees."""
    from pymoo_sgr.model.constraints import _steer_hits
    from pymoo_sgr.model.geometry import cylinder_array

    Q = np.array([np.add(q, back), q], dtype=float)
    assume(np.linalg.norm(Q[1] - Q[0]) > 1e-3 and np.linalg.norm(fwd) > 1e-3)
    # a well-defined sweep: the two directions neither (nearly) equal nor opposite. With
    # a × b at rounding-noise size the rotation axis is not perpendicular to a, and the
    # plain loop below (like the original's) would never turn far enough to stop.
    a = (Q[1] - Q[0]) / np.linalg.norm(Q[1] - Q[0])
    assume(np.linalg.norm(np.cross(a, np.asarray(fwd) / np.linalg.norm(fwd))) > 1e-3)
    # cylinders near q, so that the sector test matters
    task_cyls = tuple(Cylinder(x=q[0] + dx, y=q[1] + dy, z_base=150.0, radius=r, height=h)
                      for dx, dy, r, h in cyl)
    cyls = cylinder_array(Task(targets=(Target(position=(0.0, 0.0, 1.0)),),
                               obstacles=task_cyls))
    d1 = np.asarray(fwd, dtype=float)
    cand = np.empty(len(cyls), dtype=np.int64)
    got = _steer_hits(Q, 1, *d1, True, lmin, 3.0, cyls, cand)
    assert got == _steer_hits_brute(Q, 1, d1, lmin, 3.0, cyls)


def _turn_sign_reference(px, py, qx, qy):
    import math

    d = math.atan2(py, px) - math.atan2(qy, qx)
    return 1 if d > 1e-9 else (-1 if d < -1e-9 else 0)


component = st.one_of(st.floats(-200, 200), st.sampled_from([0.0, -0.0, 1e-300, -1e-300]))


@settings(max_examples=3000, deadline=None)
@given(p=st.tuples(component, component), q=st.tuples(component, component),
       turn=st.one_of(st.none(), st.floats(-1e-5, 1e-5), st.floats(-2e-9, 2e-9),
                      st.sampled_from([math.pi, -math.pi, 1e-9, -1e-9, 1e-6, -1e-6])),
       scale=st.sampled_from([1.0, 1e-3, 1e-60, 1e3]))
def test_undulation_turn_sign_is_the_atan2_difference(p, q, turn, scale):
    """UND's bending sign decided without atan2 where that is exact equals the SPEC's."""
    from pymoo_sgr.model.objectives import _turn_sign

    px, py = p[0] * scale, p[1] * scale
    if turn is not None:  # q: p turned by a (tiny) angle, to probe the dead band
        c, s = math.cos(turn), math.sin(turn)
        qx, qy = c * px - s * py, s * px + c * py
    else:
        qx, qy = q[0] * scale, q[1] * scale
    assert _turn_sign(px, py, qx, qy) == _turn_sign_reference(px, py, qx, qy)


def _segment_hits_cylinder_reference(a, b, cyl):
    """SPEC §7's segment-cylinder test, literally (no early outs)."""
    x, y, ztop, zbot, r = cyl
    if (a[2] < ztop and b[2] < ztop) or (a[2] > zbot and b[2] > zbot):
        return False
    s0, s1 = 0.0, 1.0
    dz = b[2] - a[2]
    if dz != 0.0:
        t0, t1 = sorted(((ztop - a[2]) / dz, (zbot - a[2]) / dz))
        s0, s1 = max(s0, t0), min(s1, t1)
        if s0 > s1:
            return False
    dx, dy = b[0] - a[0], b[1] - a[1]
    px, py = a[0] + s0 * dx - x, a[1] + s0 * dy - y
    qx, qy = a[0] + s1 * dx - x, a[1] + s1 * dy - y
    ex, ey = qx - px, qy - py
    ee = ex * ex + ey * ey
    s = 0.0
    if ee > 0.0:
        s = min(max(-(px * ex + py * ey) / ee, 0.0), 1.0)
    cx, cy = px + s * ex, py + s * ey
    return cx * cx + cy * cy <= r * r


@settings(max_examples=3000, deadline=None)
@given(a=st.tuples(coord, coord, depth), direction=st.floats(0, 2 * math.pi),
       offset=st.one_of(st.floats(-2, 2), st.floats(-1e-6, 1e-6), st.just(0.0)),
       along=st.tuples(st.floats(-80, 80), st.floats(-80, 80)), dz=st.floats(-60, 60),
       r=st.floats(0.5, 30), cz=st.tuples(st.floats(0, 150), st.floats(0, 150)))
def test_segment_cylinder_early_out_changes_nothing(a, direction, offset, along, dz, r, cz):
    """The division-free early out agrees with the literal test, near tangency too."""
    from pymoo_sgr.model.geometry import segment_hits_cylinder

    # a segment whose xy line passes at distance r + offset from the axis at (0, 0)
    ux, uy = math.cos(direction), math.sin(direction)
    nx, ny = -uy, ux
    base = np.array([(r + offset) * nx, (r + offset) * ny])
    p0 = base + along[0] * np.array([ux, uy])
    p1 = base + along[1] * np.array([ux, uy])
    A = (p0[0], p0[1], a[2])
    B = (p1[0], p1[1], a[2] + dz)
    cyl = (0.0, 0.0, min(cz), max(cz), r)
    cyls = np.array([cyl])
    assert segment_hits_cylinder(*A, *B, cyls, 0) == _segment_hits_cylinder_reference(A, B, cyl)
    # and shifted away from the origin (larger coordinates, same geometry)
    sh = np.array([a[0], a[1], 0.0])
    A2, B2 = tuple(np.add(A, sh)), tuple(np.add(B, sh))
    cyl2 = (a[0], a[1], min(cz), max(cz), r)
    assert (segment_hits_cylinder(*A2, *B2, np.array([cyl2]), 0)
            == _segment_hits_cylinder_reference(A2, B2, cyl2))
