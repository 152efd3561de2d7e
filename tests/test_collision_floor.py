"""The floor under the collision probability of any design (pymoo_sgr.collision_floor):
hand-worked levers on the paper's tasks, and the sampled drop of a real design's tip."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hand_designs import hand_task
from pymoo_sgr import load_design, paper_task
from pymoo_sgr.collision_floor import ceiling_text, collision_floor, pivot_spread
from pymoo_sgr.robustness import BuiltDesign


def _phi_upper(x: float) -> float:
    return 0.5 * math.erfc(x / math.sqrt(2.0))


def test_task_1_floor_by_hand():
    """Link 1 hangs straight down, so joint 2's x-error tilts the tip's height by its y
    lever (30 cm) and its y-error by cos θx times its x lever (145 cm); |θx| ≤ 45° gives
    the least lever sqrt(30² + 145²/2) = 106.83 cm, and link 1's cut adds 0.5 cm."""
    f = collision_floor(paper_task(1), 0.5, 1.0)
    assert [(t.target, t.obstacle) for t in f.targets] == [(0, 3), (1, 4)]
    lever = math.sqrt(30.0**2 + 145.0**2 / 2)
    sigma = math.hypot(math.radians(1.0) * lever, 0.5)
    for t in f.targets:
        assert (t.gap, t.room) == (pytest.approx(5.0), 12.5)
        assert t.lever == pytest.approx(lever) and t.sigma == pytest.approx(sigma)
        assert t.p_collision == pytest.approx(_phi_upper(5.0 / sigma))  # 0.48 %
    assert f.p_all == pytest.approx((1 - _phi_upper(5.0 / sigma)) ** 2)
    assert 0.990 < f.p_all < 0.991  # at the edge of 0.99, not below it
    assert ceiling_text(f.as_dict(), 0.99).startswith("any design at most about 0.9904")
    assert ceiling_text(f.as_dict(), 0.995).startswith("hardly any design can reach 0.995")


def test_task_3_no_design_reaches_099():
    """Eight targets 5 cm above their pillars, 11.5 cm from the edges: the inner four have
    room for at least 4 σ (y = ±23, ±69), the outer four (y = ±115, ±161) do not."""
    f = collision_floor(paper_task(3), 0.5, 1.0)
    assert [t.target for t in f.targets] == [2, 3, 4, 5]
    t69 = f.targets[0]  # (175, -69)
    assert t69.lever == pytest.approx(math.sqrt(69.0**2 + 175.0**2 / 2))
    assert f.p_one == pytest.approx(1 - t69.p_collision) and f.p_one < 0.977
    assert f.p_all < 0.93
    text = ceiling_text(f.as_dict(), 0.99)
    assert text.startswith("no design can reach 0.99: target 3 sits 5 cm above obstacles[10]")


def test_little_room_does_not_count():
    """The hand task's post (radius 1 cm) 0.3 cm beyond target 2: the links' cuts alone
    would drop the tip onto it often, but the tip slips past a 1 cm post sideways."""
    assert collision_floor(hand_task(post=True), 0.5, 1.0).targets == ()


def test_no_target_over_an_obstacle_no_floor():
    f = collision_floor(paper_task(2), 0.5, 1.0)
    assert f.targets == () and f.p_all == 1.0 and ceiling_text(f.as_dict(), 0.99) is None


def test_the_floor_is_below_every_joint_angle():
    task = paper_task(3)
    f = collision_floor(task, 0.5, 1.0)
    for t in f.targets:
        p = task.targets[t.target].position
        for th in np.linspace(-45, 45, 37):
            assert pivot_spread(task, p, th, 40.0, 0.5, 1.0)[0] >= t.sigma - 1e-12


def test_sampled_drop_of_a_real_design_matches_its_lever():
    """The default search's Task 1 design, built with errors at joint 2 and the cut of
    link 1 only: its tips hit their pillars as often as Φ(−5 cm / σ) of its own θx at
    joint 2 says (20 000 builds, within 4 standard errors), and σ is above the floor."""
    d = load_design("docs/data/paper-task-1-search/design.json")
    built = BuiltDesign.of(d)
    floor = collision_floor(d.task, 0.5, 1.0)
    S, (T, n) = 20_000, built.A.shape[:2]
    rng = np.random.default_rng(7)
    dA = np.zeros((S, T, n, 2))
    dA[:, :, 1, :] = rng.standard_normal((S, T, 2))  # 1 deg at joint 2
    dL = np.zeros((S, n))
    dL[:, 0] = 0.5 * rng.standard_normal(S)  # the cut of link 1
    ik, hit, cause = built.allocate(S)
    built.run(dL, dA, 0, ik, hit, cause)
    for t in floor.targets:
        sigma, _ = pivot_spread(d.task, d.task.targets[t.target].position,
                                built.A[t.target, 1, 0], built.L[0], 0.5, 1.0)
        assert sigma >= t.sigma
        expected = _phi_upper(t.gap / sigma)
        got = np.mean(cause[:, t.target] == t.obstacle)
        assert abs(got - expected) < 4 * math.sqrt(expected * (1 - expected) / S), (got,
                                                                                  expected)
