"""The robust search's parts (settings, margin tasks, the choice among its tries) and the
tolerance advice, on designs worked out by hand (tests/hand_designs.py)."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest

from conftest import run_cli
from hand_designs import hand_design, hand_task
from pymoo_sgr import Fabrication, SGRProblem, TaskError, advise, paper_task, tolerance
from pymoo_sgr.robustness import ToleranceError
from pymoo_sgr.search import SearchError, SearchResult
from pymoo_sgr.search.robust import (
    MARGIN_SCALES,
    RobustSettings,
    margin_task,
    resolve_robust,
    robust_search,
    robust_seed,
)
from pymoo_sgr.task import task_from_dict, task_to_dict


# --- settings --------------------------------------------------------------------------------
def test_robust_settings_default_to_the_tasks_fabrication():
    assert resolve_robust(None, paper_task(1)) is None
    assert resolve_robust(False, paper_task(1)) is None
    assert resolve_robust(True, paper_task(1)) == RobustSettings(0.5, 1.0, 0.99, 10_000)
    t = replace(paper_task(1), fabrication=Fabrication(0.2, 0.5))
    assert resolve_robust(True, t) == RobustSettings(0.2, 0.5, 0.99, 10_000)
    assert resolve_robust({"sigma_angle": 2.0, "p_no_collision": 0.9}, t) == RobustSettings(
        0.2, 2.0, 0.9, 10_000)


@pytest.mark.parametrize("robust,message", [
    ({"p_no_collision": 1.0}, "robust.p_no_collision: expected a probability in (0, 1)"),
    ({"sigma_length": -1}, "robust.sigma_length"),
    ({"samples": 100}, "robust.samples"),
    ({"sigma": 1}, "robust.sigma: unknown key"),
    ("yes", "robust"),
])
def test_bad_robust_settings_are_one_error(robust, message):
    with pytest.raises(SearchError, match=re.escape(message)):
        resolve_robust(robust, paper_task(1))


def test_fabrication_task_key_round_trips_and_is_checked():
    d = task_to_dict(paper_task(2))
    assert "fabrication" not in d
    d["fabrication"] = {"sigma_length": 0.3}
    t = task_from_dict(d)
    assert t.fabrication == Fabrication(0.3, 1.0)
    assert task_to_dict(t)["fabrication"] == {"sigma_length": 0.3, "sigma_angle": 1.0}
    assert task_from_dict(task_to_dict(t)) == t
    for bad, msg in (({"sigma_angle": -1}, "fabrication.sigma_angle: expected a finite "
                                          "number >= 0 (deg)"),
                     ({"sigma_len": 1}, "fabrication.sigma_len: unknown key"),
                     ([1, 2], "fabrication: expected a mapping")):
        d["fabrication"] = bad
        with pytest.raises(TaskError, match=re.escape(msg)):
            task_from_dict(d)


# --- margin tasks ----------------------------------------------------------------------------
def test_margin_task_grows_each_obstacle_with_its_lever_arm():
    task = paper_task(2)
    ends = SGRProblem(task).segment_ends
    s = RobustSettings(0.5, 1.0)
    assert margin_task(task, 0.0, s, ends) is task
    m = margin_task(task, 2.0, s, ends)
    for o, g in zip(task.obstacles, m.obstacles, strict=True):
        rho = math.hypot(o.x, o.y) - o.radius  # the pillars stand on the floor, home at z 0
        grow = 2.0 * (math.radians(1.0) * rho + 0.5)
        assert g.radius == pytest.approx(o.radius + grow)
        assert g.z_range[0] == pytest.approx(o.z_range[0] - grow)
        assert (g.x, g.y) == (o.x, o.y)
    # the floor: 5 cm below the targets, the margin takes at most 80 % of that
    assert m.z_limits[1] == pytest.approx(150.0 - 4.0)
    np.testing.assert_array_equal(SGRProblem(m).segment_ends, ends)


def test_margin_task_keeps_targets_outside_their_pillars():
    """Task 1's targets sit 5 cm above their pillars: the margin stops at 4 cm."""
    task = paper_task(1)
    m = margin_task(task, 4.5, RobustSettings(0.5, 1.0), SGRProblem(task).segment_ends)
    for k in (3, 4):
        assert task.obstacles[k].z_range[0] - m.obstacles[k].z_range[0] == pytest.approx(4.0)
    SGRProblem(m)  # a valid task


# --- the choice among the tries ----------------------------------------------------------
def _fake_plain(designs, calls):
    """A plain search that returns the given designs in turn (and records its tasks)."""
    def plain(task, seed, **kw):
        calls.append(task)
        d = designs[min(len(calls) - 1, len(designs) - 1)]
        return SearchResult(design=d, provenance={"seed": seed, "wall_time_s": 1.0},
                            log=[], runs=())
    return plain


def test_robust_search_stops_at_the_first_robust_design():
    d = hand_design(post=True)  # P(no collision) about 0.94 at (0.5 cm, 1 deg)
    calls: list = []
    s = RobustSettings(0.5, 1.0, p=0.9, samples=2000)
    r = robust_search(d.task, s, 3, _fake_plain([d], calls))
    assert len(calls) == 1 and calls[0] is d.task
    info = r.design.meta["robust"]
    expected = tolerance(d, samples=2000, seed=robust_seed(3)).p_collision_free
    assert info["p_no_collision"] == expected and 0.9 < expected < 0.99
    assert info["reached"] and info["seed"] == robust_seed(3) != 3
    assert {"sigma_length", "sigma_angle", "p_target", "p_no_collision", "samples",
            "seed"} <= set(info)
    assert "P(no collision) = " in r.design.summary()
    assert "reaches the target 0.9" in r.design.summary()


def test_robust_search_returns_the_most_robust_design_when_none_reaches_p():
    bad = hand_design(post=True)
    problem = SGRProblem(hand_task(post=True))
    x = bad.x.copy()
    x[-4:] = (20.0, 30.0, 40.0, 49.0)  # another design: P differs
    other = problem.decode(x)
    calls: list = []
    s = RobustSettings(0.5, 1.0, p=0.999, samples=2000)
    r = robust_search(bad.task, s, 1, _fake_plain([bad, other], calls))
    info = r.design.meta["robust"]
    ps = [t["p_no_collision"] for t in info["tries"]]
    # the margins stop at the first try that is not more robust than the best before it
    assert len(calls) == len(ps) == (3 if ps[1] > ps[0] else 2) and ps[-1] <= max(ps[:-1])
    assert not info["reached"] and info["p_no_collision"] == max(ps)
    assert "is BELOW the target 0.999" in r.design.summary()
    # deterministic
    r2 = robust_search(bad.task, s, 1, _fake_plain([bad, other], []))
    assert r2.design.meta["robust"]["tries"] == info["tries"]


def test_robust_search_says_when_no_design_can_reach_p():
    """Task 3's targets sit 5 cm above their pillars: whatever the design, the first
    steered joint's errors alone drop a tip onto its pillar too often for 0.99 (see
    tests/test_collision_floor.py); meta.robust.ceiling keeps the numbers and the
    summary says so. The design of the (fake) search is returned all the same."""
    problem = SGRProblem(paper_task(3))
    d = problem.decode(problem.xl)
    s = RobustSettings(0.5, 1.0, p=0.99, samples=2000)
    r = robust_search(d.task, s, 1, _fake_plain([d], []))
    info = r.design.meta["robust"]
    assert not info["reached"] and info["ceiling"]["p_one"] < 0.99
    assert [t["target"] for t in info["ceiling"]["targets"]] == [3, 4, 5, 6]
    assert "no design can reach 0.99: target 3 sits 5 cm above obstacles[10]" in \
        r.design.summary()


def test_refinement_turns_the_joints_of_the_most_robust_design():
    """No try reaches 0.99 on Task 1 (every try returns the default search's design, P
    about 0.79): the last step turns each target's joints toward fewer collisions — the
    same lengths, IK and feasibility, a higher P on the estimate's own independent
    copies — and the same seed gives the same design."""
    from pymoo_sgr import load_design

    d = load_design("docs/data/paper-task-1-search/design.json")
    s = RobustSettings(0.5, 1.0, p=0.99, samples=4000)
    r = robust_search(d.task, s, 2, _fake_plain([d], []))
    info = r.design.meta["robust"]
    *margins, last = info["tries"]
    assert len(margins) == 2 and not any("refined" in t for t in margins)  # P not higher
    assert last["refined"] and info["refined"] and not info["reached"]
    assert last["p_no_collision"] == info["p_no_collision"] > margins[0]["p_no_collision"] + 0.05
    assert r.design.feasible and r.design.objectives["IK"] == d.objectives["IK"] == 0.0
    np.testing.assert_array_equal(r.design.link_lengths, d.link_lengths)
    assert info["p_no_collision"] == tolerance(r.design, samples=4000,
                                               seed=robust_seed(2)).p_collision_free
    again = robust_search(d.task, s, 2, _fake_plain([d], []))
    np.testing.assert_array_equal(again.design.x, r.design.x)
    off = robust_search(d.task, replace(s, refine=False), 2, _fake_plain([d], []))
    assert len(off.design.meta["robust"]["tries"]) == 2
    np.testing.assert_array_equal(off.design.x, d.x)


# --- the advice --------------------------------------------------------------------------------
def test_advice_names_the_post_and_the_sensitivities_by_hand():
    """Straight links 20, 30, 40, 50 cm; ε = 3 at (0, 0, 50). Target A's segment runs at
    u = (0.6, 0, 0.8): 1 cm more of link 1 (or 2) moves node 3 down, 0.6 cm off the
    segment; 1 deg at joint 2 (30 cm above node 3) moves it 0.5236 cm, off the segment by
    all of it (about x) or 0.8 of it (about y): 0.471 cm per deg on average. Target B's
    segment is vertical: links move node 3 along it (0), joint 2 by 0.5236 cm."""
    d = hand_design(post=True)
    r = tolerance(d, samples=2000, seed=1)
    a = advise(d, r, samples=1000)
    ta, tb = a.targets
    assert ta.hits == () and tb.hits[0][0] == "obstacles[0] at (0, 0)"
    assert tb.hits[0][1] == pytest.approx(r.collides[:, 1].mean())
    assert ta.joint == 2 and ta.joint_cm_per_deg == pytest.approx(0.4712, abs=2e-3)
    assert ta.link == 1 and ta.link_cm_per_cm == pytest.approx(0.6, abs=2e-3)
    assert tb.joint == 2 and tb.joint_cm_per_deg == pytest.approx(0.5236, abs=2e-3)
    assert tb.link_cm_per_cm == pytest.approx(0.0, abs=2e-3)
    assert not ta.above_tau and not tb.above_tau
    text = a.summary()
    assert "target 2: hits obstacles[0] at (0, 0)" in text and "cut to ± " in text


def test_the_largest_errors_keep_p_as_the_tolerance_analysis_measures_it():
    d = hand_design(post=True)
    r = tolerance(d, samples=1000, seed=4)
    a = advise(d, r, p=0.99, samples=1000)
    assert 0 < a.scale < 1  # 0.94 at the analysed errors: smaller ones are needed
    at = tolerance(d, samples=1000, sigma_length=a.sigma_length, sigma_angle=a.sigma_angle,
                   seed=4)
    assert at.p_collision_free >= 0.99
    above = tolerance(d, samples=1000, sigma_length=1.3 * a.sigma_length,
                      sigma_angle=1.3 * a.sigma_angle, seed=4)
    assert above.p_collision_free < 0.99
    alone = tolerance(d, samples=1000, sigma_length=a.sigma_length_alone, sigma_angle=0.0,
                      seed=4)
    assert alone.p_collision_free >= 0.99


def test_advice_flags_a_target_whose_designed_ik_is_above_tau():
    problem = SGRProblem(paper_task(1))
    d = problem.decode(np.random.default_rng(2).uniform(problem.xl, problem.xu))
    r = tolerance(d, samples=200, seed=0, tau=0.5)
    a = advise(d, r, samples=200)
    assert [t.above_tau for t in a.targets] == [c.ik > 0.5 for c in d.configurations]
    assert any(t.above_tau for t in a.targets)
    assert "already above τ = 0.5 cm as designed" in a.summary()


def test_advice_refuses_a_result_of_another_design():
    d = hand_design(post=True)
    other = SGRProblem(paper_task(2)).decode(SGRProblem(paper_task(2)).xl)
    r = tolerance(other, samples=10)  # 4 targets, the hand design has 2
    with pytest.raises(ToleranceError, match="design"):
        advise(d, r)
    with pytest.raises(ToleranceError, match="p: expected a probability"):
        advise(d, tolerance(d, samples=10), p=1.0)


# --- the command line ----------------------------------------------------------------------
@pytest.mark.parametrize("argv,message", [
    (("--sigma-length", "1"), "--sigma-length needs --robust"),
    (("--robust", "-a", "ga"), "--robust applies to the search only"),
    (("--robust", "--p-no-collision", "1.5"), "expected a probability in (0, 1)"),
    (("--robust", "--sigma-angle", "-1"), "--sigma-angle"),
])
def test_robust_flags_usage_errors(capsys, tmp_path, argv, message):
    code, _, err = run_cli(capsys, "optimize", "paper:1", *argv, "--out", str(tmp_path / "o"))
    assert code == 2 and message in err


def test_tolerance_cli_prints_the_advice(capsys, tmp_path):
    from pymoo_sgr import save_design

    path = tmp_path / "design.json"
    save_design(hand_design(post=True), path)
    code, out, _ = run_cli(capsys, "tolerance", str(path), "--samples", "500",
                           "--out", str(tmp_path / "t_tolerance.png"))
    assert code == 0
    assert "target 2: hits obstacles[0] at (0, 0)" in out
    assert "To keep P(no collision) >= 0.99" in out
    code, out, _ = run_cli(capsys, "tolerance", str(path), "--samples", "500", "--no-advice",
                           "--out", str(tmp_path / "t_tolerance.png"))
    assert code == 0 and "To keep" not in out


def test_optimize_robust_end_to_end(capsys, tmp_path):
    """`optimize TASK --robust` with the tiny budget on the hand task (a post above
    target 2) from a task file whose `fabrication:` block sets the errors: design.json
    keeps meta.robust, the summary prints P, the tolerance command with the same seed
    measures the same P, and the same seed gives the same design."""
    import json

    from pymoo_sgr import load_design

    d = task_to_dict(hand_task(post=True))
    d["fabrication"] = {"sigma_length": 0.2, "sigma_angle": 0.5}
    task_path = tmp_path / "hand.json"
    task_path.write_text(json.dumps(d))
    designs = []
    for k in (1, 2):
        out_dir = tmp_path / f"o{k}"
        code, out, err = run_cli(capsys, "optimize", str(task_path), "--robust", "--budget",
                                 "tiny", "--workers", "1", "--p-no-collision", "0.5",
                                 "--out", str(out_dir), "--no-plot", "--display", "none")
        assert code == 0, err
        design = load_design(out_dir / "design.json", verify=True)
        info = design.meta["robust"]
        assert (info["sigma_length"], info["sigma_angle"], info["p_target"],
                info["samples"]) == (0.2, 0.5, 0.5, 10_000)  # the task file's errors
        assert info["seed"] == robust_seed(1) and info["reached"]
        assert len(info["tries"]) == 1 and info["margin_scale"] == 0.0  # P ≥ 0.5 at κ 0
        assert 0.5 <= info["p_no_collision"] < 1.0
        assert (f"P(no collision) = {info['p_no_collision']:.4f} when cut to ± 0.2 cm and "
                "steered to ± 0.5 deg") in out and "reaches the target 0.5" in out
        assert "the robust search: 1 margin scale tried" in out
        designs.append(design)
    np.testing.assert_array_equal(designs[0].x, designs[1].x)
    assert designs[0].meta["robust"]["p_no_collision"] == designs[1].meta["robust"][
        "p_no_collision"]
    # the tolerance command, with the search's seed, measures the same P (the task's errors)
    code, out, _ = run_cli(capsys, "tolerance", str(tmp_path / "o1" / "design.json"),
                           "--seed", str(info["seed"]), "--no-advice",
                           "--out", str(tmp_path / "t_tolerance.png"))
    assert code == 0
    assert f"P(no collision)                = {info['p_no_collision']:.4f}" in out
    # a flag overrides the task file's fabrication
    code, out, err = run_cli(capsys, "optimize", str(task_path), "--robust", "--budget",
                             "tiny", "--workers", "1", "--sigma-angle", "2",
                             "--p-no-collision", "0.999", "--out", str(tmp_path / "o3"),
                             "--no-plot", "--display", "none")
    assert code == 0, err
    info = load_design(tmp_path / "o3" / "design.json").meta["robust"]
    assert (info["sigma_length"], info["sigma_angle"]) == (0.2, 2.0)
    ps = [t["p_no_collision"] for t in info["tries"]]
    assert not info["reached"] and 2 <= len(ps) <= len(MARGIN_SCALES)
    assert len(ps) == len(MARGIN_SCALES) or ps[-1] <= max(ps[:-1])  # margins stopped helping
    assert "is BELOW the target 0.999" in out
