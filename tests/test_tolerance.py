"""Tolerance of a built design: σ = 0 is the design itself, an independent numpy model of
the perturbed robot, a constructed collision, reproducibility, bad input, the CLI."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import run_cli
from hand_designs import POST_TOP, hand_design
from pymoo_sgr import SGRProblem, Tolerance, paper_task, save_design, tolerance
from pymoo_sgr.robustness import ToleranceError


def _random_design(k: int, seed: int, **options):
    problem = SGRProblem(paper_task(k), **options)
    return problem.decode(np.random.default_rng(seed).uniform(problem.xl, problem.xu))


def _collides(design) -> np.ndarray:
    return np.array([c.constraints[6] > 0 or c.constraints[7] > 0
                     for c in design.configurations])


# --- σ = 0: the design itself ---------------------------------------------------------------
@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("round_decimals", [3, None])
def test_sigma_zero_reproduces_the_designs_own_ik_and_collisions(k, round_decimals):
    # the IK is rounded as the design's own evaluation rounds it (its round_decimals)
    for seed in range(8):
        d = _random_design(k, seed, round_decimals=round_decimals)
        r = tolerance(d, samples=4, sigma_length=0.0, sigma_angle=0.0)
        ik = np.array([c.ik for c in d.configurations])
        for s in range(4):
            np.testing.assert_array_equal(r.ik[s], ik)
            np.testing.assert_array_equal(r.collides[s], _collides(d))
        np.testing.assert_array_equal(r.nominal_ik, ik)


@pytest.mark.parametrize("k", [1, 3])
def test_sigma_zero_reproduces_the_design_under_the_material_loss_model(k):
    """With a body radius the built robot reaches its links' effective lengths; σ = 0 is
    still the design itself (its IK and collisions)."""
    from dataclasses import replace

    problem = SGRProblem(replace(paper_task(k), body_radius=2.0))
    flat = SGRProblem(paper_task(k))
    rng = np.random.default_rng(5)
    differs = 0
    for _ in range(6):
        d = problem.decode(rng.uniform(problem.xl, problem.xu))
        r = tolerance(d, samples=2, sigma_length=0.0, sigma_angle=0.0)
        ik = np.array([c.ik for c in d.configurations])
        np.testing.assert_array_equal(r.ik[0], ik)
        np.testing.assert_array_equal(r.collides[1], _collides(d))
        # without the body radius the same genes give other nodes: the model is applied
        differs += not np.array_equal(ik, [c.ik for c in flat.decode(d.x).configurations])
    assert differs >= 3


def test_sigma_zero_on_the_hand_design():
    d = hand_design(post=True)
    assert d.feasible
    r = tolerance(d, samples=3, sigma_length=0, sigma_angle=0)
    assert r.ik.shape == (3, 2) and r.collides.shape == (3, 2)
    assert r.p_collision_free == 1.0 and r.p_within(0.0) == 1.0


# --- the model, against an independent numpy version ----------------------------------------
def _rot(ax, ay):
    a, b = np.radians(ax), np.radians(ay)
    Rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    Ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    return Rx @ Ry


def _model(design, samples, sl, sa, seed):
    """The perturbed robots as the docstring describes them: (nodes (S, T, n+1, 3))."""
    task = design.task
    T, n = task.n_targets, task.n_links
    rng_length, rng_angle = (np.random.default_rng(s)
                             for s in np.random.SeedSequence(seed).spawn(2))
    dL = sl * rng_length.standard_normal((samples, n))
    dA = sa * rng_angle.standard_normal((samples, T, n, 2))
    dA[:, :, 0] = 0.0  # the fixed mount does not steer
    L = design.link_lengths
    nodes = np.empty((samples, T, n + 1, 3))
    for s in range(samples):
        Lp = np.maximum(L + dL[s], 0.0)
        for k, c in enumerate(design.configurations):
            E = np.where(c.everted_lengths >= L, Lp,
                         np.where(c.everted_lengths > 0, np.minimum(c.everted_lengths, Lp), 0))
            R = _rot(*task.home_base.orientation)
            p = np.asarray(task.home_base.position, float)
            nodes[s, k, 0] = p
            for j in range(n):
                R = R @ _rot(*(c.joint_angles[j] + dA[s, k, j]))
                p = p + E[j] * R[:, 2]
                nodes[s, k, j + 1] = p
    return nodes


def _segment_distance(p, a, b):
    u = b - a
    t = np.clip(np.dot(p - a, u) / np.dot(u, u), 0.0, 1.0)
    return float(np.linalg.norm(p - a - t * u))


@pytest.mark.parametrize("which", ["hand", "task1", "task2"])
def test_ik_follows_an_independent_model_of_the_perturbed_robot(which):
    d = (hand_design(round_decimals=None) if which == "hand"
         else _random_design(int(which[-1]), 7, round_decimals=None))
    S = 40
    r = tolerance(d, samples=S, sigma_length=0.8, sigma_angle=2.0, seed=11)
    nodes = _model(d, S, 0.8, 2.0, 11)
    for s in range(S):
        for k, c in enumerate(d.configurations):
            want = _segment_distance(nodes[s, k, c.eps - 1], *c.segment)
            assert r.ik[s, k] == pytest.approx(want, abs=1e-9)


def test_collision_with_a_post_below_the_partially_everted_link():
    # B's partly everted link 3 (39.9 of 40 cm) points straight down at a post whose top is
    # 0.3 cm below B's tip: B collides iff (20 + d1) + (30 + d2) + min(39.9, 40 + d3) ≥
    # 90.2 (the everted 39.9 cm are kept unless the perturbed link is shorter); A never.
    d = hand_design(post=True)
    S, sl = 3000, 0.5
    r = tolerance(d, samples=S, sigma_length=sl, sigma_angle=0.0, seed=5)
    dL = sl * np.random.default_rng(np.random.SeedSequence(5).spawn(2)[0]).standard_normal(
        (S, 4))
    tip = ((20 + dL[:, 0]) + (30 + dL[:, 1])) + np.minimum(39.9, 40 + dL[:, 2])
    expect = tip >= POST_TOP
    clear = np.abs(tip - POST_TOP) > 1e-9
    np.testing.assert_array_equal(r.collides[clear, 1], expect[clear])
    assert not r.collides[:, 0].any()
    np.testing.assert_array_equal(r.collision_free, ~r.collides[:, 1])
    assert 0.2 < r.p_collision_free < 0.9  # the case tests both outcomes
    # the partial link clamps at the perturbed length: some samples needed it
    assert np.any((40 + dL[:, 2] < 39.9) & expect)


def test_the_fixed_mount_is_not_perturbed():
    # node ε = 2 ends link 1, which only joint 1 steers; the segment is the vertical line
    # x = 10, so only a sideways move of node 2 changes the IK
    from pymoo_sgr import Target, Task

    def design(fixed):
        task = Task(targets=(Target((10.0, 0.0, 60.0), segment_end=(10.0, 0.0, 0.0)),),
                    n_links=2, length_bounds=(10.0, 70.0), first_joint_fixed=fixed)
        problem = SGRProblem(task, round_decimals=None)
        x = np.zeros(problem.n_var)
        x[-2:] = 30.0
        return problem.decode(x)

    d = design(True)
    assert d.configurations[0].eps == 2
    r = tolerance(d, samples=200, sigma_length=0.5, sigma_angle=5.0)
    np.testing.assert_array_equal(r.ik[:, 0], d.configurations[0].ik)
    free = tolerance(design(False), samples=200, sigma_length=0.5, sigma_angle=5.0)
    assert np.ptp(free.ik[:, 0]) > 1.0  # a steering first joint errs like any other


def test_blocks_do_not_change_the_result(monkeypatch):
    import pymoo_sgr.robustness as rb

    d = _random_design(2, 3)
    whole = tolerance(d, samples=50, seed=9)
    monkeypatch.setattr(rb, "_BLOCK", 7)
    split = tolerance(d, samples=50, seed=9)
    np.testing.assert_array_equal(whole.ik, split.ik)
    np.testing.assert_array_equal(whole.collides, split.collides)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 30))
def test_samples_are_reproducible_per_seed(seed, samples):
    d = hand_design(post=True)
    a = tolerance(d, samples=samples, seed=seed)
    b = tolerance(d, samples=samples, seed=seed)
    np.testing.assert_array_equal(a.ik, b.ik)
    np.testing.assert_array_equal(a.collides, b.collides)
    c = tolerance(d, samples=samples, seed=seed + 1)
    assert not np.array_equal(a.ik, c.ik)
    # a longer run starts with the same samples
    longer = tolerance(d, samples=samples + 5, seed=seed)
    np.testing.assert_array_equal(longer.ik[:samples], a.ik)


# --- the result object -----------------------------------------------------------------------
def test_probabilities_quantiles_and_summary():
    d = hand_design(post=True)
    r = tolerance(d, samples=2000, seed=1)
    assert isinstance(r, Tolerance)
    worst = r.ik.max(axis=1)
    assert r.p_within() == np.mean(worst <= 0.5) and r.p_within(1e9) == 1.0
    taus = np.linspace(0, 3, 13)
    ps = [r.p_within(t) for t in taus]
    assert ps == sorted(ps)
    np.testing.assert_array_equal(r.quantile(0.5), np.median(r.ik, axis=0))
    text = r.summary()
    assert str(r) == text
    assert "2000 samples" in text and "P(no collision)" in text
    assert f"P(every target within 0.5 cm) = {r.p_within():.4f}" in text
    assert len([ln for ln in text.splitlines() if ln.strip()[:1].isdigit()]) == 2
    with pytest.raises(ToleranceError, match="q: expected a quantile"):
        r.quantile(1.5)
    with pytest.raises(ToleranceError, match="tau"):
        r.p_within(-1)


@pytest.mark.parametrize("kwargs, message", [
    ({"samples": 0}, "samples: expected an integer >= 1"),
    ({"samples": -3}, "samples"),
    ({"samples": 2.5}, "samples: expected an integer"),
    ({"samples": True}, "samples: expected an integer"),
    ({"samples": "100"}, "samples: expected an integer"),
    ({"sigma_length": -0.1}, "sigma_length: expected a finite number >= 0"),
    ({"sigma_length": float("nan")}, "sigma_length"),
    ({"sigma_angle": float("inf")}, "sigma_angle"),
    ({"sigma_angle": "1"}, "sigma_angle: expected a number"),
    ({"tau": -1}, "tau"),
    ({"seed": -1}, "seed: expected an integer >= 0"),
    ({"seed": 1.0}, "seed: expected an integer"),
])
def test_bad_arguments_name_the_option(kwargs, message):
    with pytest.raises(ToleranceError, match=message):
        tolerance(hand_design(), **kwargs)


def test_not_a_design():
    with pytest.raises(ToleranceError, match="design: expected a pymoo_sgr Design"):
        tolerance({"x": [1, 2]})


# --- the command line ------------------------------------------------------------------------
def test_cli_end_to_end(tmp_path, capsys):
    import matplotlib.image as mpimg

    d = hand_design(post=True)
    path = save_design(d, tmp_path / "design.json")
    code, out, err = run_cli(capsys, "tolerance", str(path), "--samples", "500", "--seed", "3")
    assert code == 0, err
    r = tolerance(d, samples=500, seed=3)
    assert r.summary() in out
    png = tmp_path / "design_tolerance.png"
    assert f"wrote {png}" in out
    assert mpimg.imread(png).shape[0] > 200
    code, out, _ = run_cli(capsys, "tolerance", str(path), "--sigma-length", "0",
                           "--sigma-angle", "0", "--tau", "0", "--out", str(tmp_path / "z.svg"))
    assert code == 0 and (tmp_path / "z.svg").stat().st_size > 0
    assert "P(every target within 0 cm) = 1.0000" in out and "P(no collision)" in out
    lines = [ln.split() for ln in out.splitlines() if ln.strip()[:1].isdigit()]
    assert [ln[1] == ln[3] for ln in lines] == [True, True]  # median = designed IK


@pytest.mark.parametrize("argv, code, message", [
    (["--sigma-length", "-1"], 2, "argument --sigma-length: expected a finite number >= 0"),
    (["--sigma-angle", "nan"], 2, "argument --sigma-angle"),
    (["--sigma-length", "1e300"], 2, "argument --sigma-length: 1e+300 is larger in magnitude "
                                     "than 1e+06 cm"),
    (["--sigma-angle", "1e9"], 2, "argument --sigma-angle: 1000000000.0 is larger in "
                                  "magnitude than 360 deg"),
    (["--tau", "1e300"], 2, "argument --tau: 1e+300 is larger in magnitude"),
    (["--samples", "0"], 2, "argument --samples: expected a positive integer"),
    (["--samples", "1e3"], 2, "argument --samples: expected an integer"),
    (["--tau", "x"], 2, "argument --tau: expected a number"),
    (["--seed", "-2"], 2, "argument --seed"),
    (["--out", "hist.txt"], 2, "--out hist.txt: unknown image format"),
])
def test_cli_bad_options(argv, code, message, tmp_path, capsys):
    path = save_design(hand_design(), tmp_path / "design.json")
    got, _, err = run_cli(capsys, "tolerance", str(path), *argv)
    assert got == code and message in err


def test_cli_bad_design_file(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    code, _, err = run_cli(capsys, "tolerance", str(bad))
    assert code == 1 and "bad.json: not valid JSON" in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("kwargs, name", [({"sigma_length": 1e300}, "sigma_length"),
                                          ({"sigma_angle": 1e9}, "sigma_angle")])
def test_huge_sigmas_are_refused_not_turned_into_nonsense(kwargs, name):
    """An error naming the option, not overflowing samples (a negative IK 'within τ')."""
    d = _random_design(1, 0)
    with pytest.raises(ToleranceError, match=f"^{name}: "):
        tolerance(d, samples=5, **kwargs)


def test_summary_shows_a_task_name_escaped():
    """A control character in the task's name reaches the terminal escaped."""
    from dataclasses import replace

    d = hand_design()
    d = SGRProblem(replace(d.task, name="evil\x1b[31mred")).decode(d.x)
    text = tolerance(d, samples=5).summary()
    assert "\x1b" not in text and "evil\\x1b[31mred" in text
