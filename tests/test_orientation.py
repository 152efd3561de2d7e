"""orientation_from_direction: the (rx, ry) to write in a task file for a wanted approach
direction, the inverse of geometry.approach_direction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from pymoo_sgr import SGRError, approach_direction, orientation_from_direction

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@given(st.tuples(finite, finite, finite))
def test_direction_round_trip(d):
    d = np.asarray(d)
    assume(np.linalg.norm(d) > 1e-6)
    rx, ry = orientation_from_direction(d)
    assert -180.0 < rx <= 180.0 and -90.0 <= ry <= 90.0
    np.testing.assert_allclose(approach_direction((rx, ry)), d / np.linalg.norm(d),
                               atol=1e-9)


@given(st.floats(-179.9, 180.0), st.floats(-89.9, 89.9))
def test_orientation_round_trip(rx, ry):
    # away from ry = ±90° (straight along x) every direction has one orientation
    got = orientation_from_direction(approach_direction((rx, ry)))
    assert got == pytest.approx((rx, ry), abs=1e-7)


@pytest.mark.parametrize(("direction", "orientation"), [
    ((0, 0, 1), (0.0, 0.0)),        # straight down (z points down)
    ((0, 0, 5), (0.0, 0.0)),        # the length does not matter
    ((1, 0, 0), (0.0, 90.0)),       # along +x
    ((-1, 0, 0), (0.0, -90.0)),
    ((0, 1, 0), (-90.0, 0.0)),      # along +y
    ((0, 0, -1), (180.0, 0.0)),     # straight up
    ((1, 0, 1), (0.0, 45.0)),       # 45° between +x and down
])
def test_worked_directions(direction, orientation):
    assert orientation_from_direction(direction) == pytest.approx(orientation, abs=1e-12)


def test_paper_targets_orientations_come_back():
    from pymoo_sgr import paper_task

    for k in (1, 2, 3):
        for t in paper_task(k).targets:
            rx, ry = orientation_from_direction(approach_direction(t.orientation))
            np.testing.assert_allclose(approach_direction((rx, ry)),
                                       approach_direction(t.orientation), atol=1e-12)
            assert abs(ry) < 90 and math.isclose(ry, t.orientation[1], abs_tol=1e-9)


@pytest.mark.parametrize(("bad", "message"), [
    ((0, 0, 0), "zero vector"),
    ((1, 2), "3 finite numbers"),
    ((1, float("nan"), 0), "3 finite numbers"),
])
def test_bad_directions(bad, message):
    with pytest.raises(SGRError, match=message):
        orientation_from_direction(bad)
