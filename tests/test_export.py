"""Design file (JSON) and cut list: round trip, verification, clear errors."""

from __future__ import annotations

import csv
import json
from dataclasses import replace

import numpy as np
import pytest
from pymoo.optimize import minimize

from pymoo_sgr import GA, SGRProblem, load_design, paper_task, save_design, write_cutlist
from pymoo_sgr.export import DesignFileError, cutlist_rows, design_from_dict, design_to_dict


@pytest.fixture(scope="module")
def design():
    problem = SGRProblem(paper_task(2))
    res = minimize(problem, GA(pop_size=30), ("n_gen", 8), seed=3)
    d = problem.decode(res.X)
    return replace(d, meta={"algorithm": "GA", "seed": 3, "params": {"alpha": 0.5}})


@pytest.fixture(scope="module")
def random_design():
    problem = SGRProblem(paper_task(3), fixed_in_x=True)
    return problem.decode(np.random.default_rng(5).uniform(problem.xl, problem.xu))


def _same_design(a, b) -> None:
    assert a.task == b.task
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.psi, b.psi)
    np.testing.assert_array_equal(a.G, b.G)
    assert a.objectives == b.objectives and a.penalty == b.penalty
    assert a.problem == b.problem and a.meta == b.meta
    for ca, cb in zip(a.configurations, b.configurations, strict=True):
        for name in ("target", "eps", "n_bar", "l_cut", "reached", "ik", "und"):
            assert getattr(ca, name) == getattr(cb, name), name
        for name in ("joint_angles", "everted_lengths", "nodes", "constraints", "segment"):
            np.testing.assert_array_equal(getattr(ca, name), getattr(cb, name), err_msg=name)


@pytest.mark.parametrize("which", ["design", "random_design"])
def test_round_trip_is_exact_and_verifies(which, request, tmp_path):
    d = request.getfixturevalue(which)
    path = save_design(d, tmp_path / "d.json")
    back = load_design(path, verify=True)
    _same_design(d, back)
    assert back.summary() == d.summary()
    assert not list(tmp_path.glob(".*.tmp")), "temporary file left behind"


def test_file_holds_what_a_builder_needs(design, tmp_path):
    data = json.loads(save_design(design, tmp_path / "d.json").read_text())
    assert data["schema"] == 1 and data["kind"] == "pymoo_sgr.design"
    assert data["task"]["name"] == "paper-task-2"
    assert data["problem"] == {"R": 100.0, "fixed_in_x": False, "round_decimals": 3,
                               "full_sweep_at_eps": False, "sweep_step": 3.0}
    assert data["meta"]["seed"] == 3
    assert data["used_link_lengths"] == pytest.approx(list(design.used_link_lengths))
    assert [c["target"] for c in data["configurations"]] == [1, 2, 3, 4]
    c0 = data["configurations"][0]
    assert set(c0["constraints"]) == {"g1_theta_x_min", "g2_theta_x_max", "g3_theta_y_min",
                                      "g4_theta_y_max", "g5_gripper_room", "g6_overshoot",
                                      "g7_collisions", "g8_steering", "g9_shortfall"}
    assert len(c0["nodes"]) == 21 and len(c0["joint_angles"]) == 20


def test_verify_catches_an_edited_file(design):
    data = design_to_dict(design)
    data["objectives"]["IK"] += 0.5
    design_from_dict(data, verify=False)  # taken as stored without verification
    with pytest.raises(DesignFileError, match=r"objectives\.IK: stored .*, but evaluating x "
                                              r"gives .*--no-verify / verify=False skips"):
        design_from_dict(data)  # verified by default
    data = design_to_dict(design)
    data["configurations"][1]["n_bar"] = data["configurations"][1]["n_bar"] + 1
    with pytest.raises(DesignFileError, match=r"configurations\[1\]\.n_bar"):
        design_from_dict(data, verify=True)


@pytest.mark.parametrize(("edit", "message"), [
    (lambda d: d.pop("x"), r"x: missing"),
    (lambda d: d.update(schema=7), r"schema: this version reads schema 1, got 7"),
    (lambda d: d.update(kind="other"), r"kind: expected 'pymoo_sgr.design'"),
    (lambda d: d["psi"].pop(), r"psi: expected shape 9×20, got 8×20"),
    (lambda d: d["G"].__setitem__(0, None), r"G: contains a missing or non-finite number"),
    (lambda d: d["configurations"].pop(), r"configurations: expected a list of 4"),
    (lambda d: d["configurations"][2].update(eps=2.5), r"configurations\[2\]\.eps: expected an "
                                                       r"integer"),
    (lambda d: d["configurations"][0].update(reached="yes"), r"reached: expected true or false"),
    (lambda d: d["objectives"].update(LEN="long"), r"objectives\.LEN: expected a finite number"),
    (lambda d: d["task"].update(n_links=0), r"task: invalid task"),
    (lambda d: d["configurations"][1].update(eps=99), r"configurations\[1\]\.eps: expected a "
                                                      r"node number 2\.\.21, got 99"),
    (lambda d: d["configurations"][0].update(n_bar=0), r"configurations\[0\]\.n_bar"),
    (lambda d: d.update(x=d["x"][:5]), r"x: expected 172 values .* got 5"),
    (lambda d: d["x"].__setitem__(3, d["x"][3] + 1.0), r"psi: does not match x"),
    (lambda d: d["problem"].update(round_decimals=-1), r"problem\.round_decimals: expected"),
    (lambda d: d["problem"].update(colour="red"), r"problem\.colour: unknown SGRProblem"),
])
def test_malformed_files_name_the_field(design, tmp_path, edit, message):
    data = design_to_dict(design)
    edit(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(DesignFileError, match=message) as info:
        load_design(path)
    assert str(path) in str(info.value)


def test_not_json_and_missing_file(tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text('{"schema": 1,\n "x": [1, 2')
    with pytest.raises(DesignFileError, match=r"broken\.json: not valid JSON \(line 2"):
        load_design(bad)
    with pytest.raises(DesignFileError, match="cannot read"):
        load_design(tmp_path / "nope.json")


def test_verify_rejects_x_of_the_wrong_layout(random_design):
    data = design_to_dict(random_design)
    data["problem"]["fixed_in_x"] = False  # x was written with the fixed genes in it
    with pytest.raises(DesignFileError, match=r"x: expected 324 values .* got 340"):
        design_from_dict(data, verify=True)


@pytest.mark.parametrize("which", ["design", "random_design"])
def test_cutlist_matches_the_phenotype(which, request, tmp_path):
    d = request.getfixturevalue(which)
    rows = cutlist_rows(d)
    assert [r["link"] for r in rows] == list(range(1, d.n_used_links + 1))
    lengths = np.array([r["length_cm"] for r in rows])
    np.testing.assert_allclose(lengths, d.used_link_lengths, atol=1e-4)
    joints = np.array([r["joint_from_base_cm"] for r in rows])
    np.testing.assert_allclose(joints, np.concatenate([[0], np.cumsum(lengths)[:-1]]),
                               atol=1e-3)
    for c in d.configurations:
        col = np.array([r[f"target{c.target + 1}_everted_cm"] for r in rows])
        # full links before n̄, l_n̄ at n̄, nothing after: the robot's real shape
        np.testing.assert_allclose(col[: c.n_bar - 1], lengths[: c.n_bar - 1], atol=1e-4)
        assert col[c.n_bar - 1] == pytest.approx(c.l_cut, abs=1e-4)
        assert np.all(col[c.n_bar:] == 0)
        seg = np.linalg.norm(np.diff(c.nodes, axis=0), axis=1)[: d.n_used_links]
        np.testing.assert_allclose(col, seg, atol=1e-3)
    path = write_cutlist(d, tmp_path / "cut.csv")
    with path.open() as fh:
        lines = fh.read().splitlines()
    # an infeasible design's cut list opens with one comment line that says so
    assert [ln.startswith("# INFEASIBLE") for ln in lines[:2]] == [not d.feasible, False]
    back = list(csv.DictReader(ln for ln in lines if not ln.startswith("#")))
    assert len(back) == len(rows)
    assert float(back[-1]["length_cm"]) == rows[-1]["length_cm"]


def test_written_files_get_the_usual_permissions(design, tmp_path):
    import os

    mask = os.umask(0o022)
    try:
        for path in (save_design(design, tmp_path / "d.json"),
                     write_cutlist(design, tmp_path / "c.csv")):
            assert path.stat().st_mode & 0o777 == 0o644, path
    finally:
        os.umask(mask)
