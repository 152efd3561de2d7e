"""A feasible design can miss a target: the tip distance and approach error of every
configuration, the warning beyond the tolerances (summary, stderr, design.json, build
sheet, picture)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import run_cli
from pymoo_sgr import SGRProblem, Target, Task
from pymoo_sgr.design import APPROACH_TOL_DEG, REACH_TOL_CM, reach_errors
from pymoo_sgr.export import design_to_dict, load_design, save_design
from pymoo_sgr.export.build_sheet import build_sheet_header


def _tilted_task() -> Task:
    """One target straight below the base at z = 110, asking to be approached 30° off the
    vertical (orientation (0, 30)). Links 40, 40, 60 hanging straight down put node 3 at
    z = 80, 0.5 · 30 = 15 cm from the orientation segment (the nearest node), so ε = 3;
    joint 3 re-aims straight down at the target, 30 cm away: link 3 everts 30 cm (≥ lmin).
    Feasible, the tip on the target, but the last link arrives 30° off the approach."""
    return Task(targets=(Target(position=(0.0, 0.0, 110.0), orientation=(0.0, 30.0)),),
                n_links=3, name="tilted")


def _tilted_design():
    task = _tilted_task()
    problem = SGRProblem(task)
    psi = np.zeros((3, 3))
    psi[-1] = (40.0, 40.0, 60.0)
    return problem.decode(problem.x_from_psi(psi))


def test_hand_worked_design_is_feasible_but_misses_its_approach():
    d = _tilted_design()
    c = d.configurations[0]
    assert d.feasible and (c.eps, c.n_bar) == (3, 3)
    assert c.ik == pytest.approx(15.0)
    assert c.l_cut == pytest.approx(30.0)
    assert c.tip_distance == pytest.approx(0.0, abs=1e-9)
    assert c.approach_error == pytest.approx(30.0)
    assert d.missed_targets() == (
        "target 1: the last link arrives 30.0° off the approach asked for (more than 5°)",)
    assert d.missed_targets(approach_tol=30.5) == ()
    assert "WARNING missed target 1" in d.summary()
    assert "WARNING" not in d.summary(approach_tol=45)


def test_reach_errors_hand_worked():
    nodes = np.array([[0, 0, 0], [0, 0, 10], [10, 0, 10], [10, 0, 10]], float)  # folded last
    tip, angle = reach_errors(nodes, (10.0, 3.0, 14.0), (0.0, 0.0))
    assert tip == pytest.approx(5.0)  # (0, 3, 4) from the target
    assert angle == pytest.approx(90.0)  # the last grown link runs along +x, asked: +z
    assert reach_errors(nodes, (10.0, 0.0, 10.0), (0.0, 90.0)) == pytest.approx((0.0, 0.0))
    assert reach_errors(nodes[:1].repeat(2, 0), (0, 0, 1), (0.0, 0.0))[1] == 180.0


def test_paper_designs_meet_their_targets():
    for f in ("docs/data/paper-task-1/design.json", "docs/data/paper-task-1-search/design.json"):
        d = load_design(f)
        assert d.missed_targets() == ()
        assert all(c.tip_distance < 1e-6 and c.approach_error < 0.1 for c in d.configurations)


def test_design_file_and_build_sheet_record_the_miss(tmp_path):
    d = _tilted_design()
    data = design_to_dict(d)
    cfg = data["configurations"][0]
    assert cfg["tip_distance"] == pytest.approx(0.0, abs=1e-9)
    assert cfg["approach_error"] == pytest.approx(30.0)
    assert data["missed"] == {"reach_tol_cm": REACH_TOL_CM, "approach_tol_deg": APPROACH_TOL_DEG,
                              "targets": list(d.missed_targets())}
    assert design_to_dict(d, approach_tol=31)["missed"]["targets"] == []
    save_design(d, tmp_path / "d.json")
    back = load_design(tmp_path / "d.json", verify=True)
    assert back.configurations[0].approach_error == pytest.approx(30.0)
    head = build_sheet_header(d)
    assert any(line.startswith("WARNING missed target 1") for line in head)
    assert "target 1: tip 0.00 cm from the target, last link 30.0 deg off" in "\n".join(head)


def test_plot_cli_warns_and_the_caption_names_the_miss(tmp_path, capsys):
    from pymoo_sgr.plot.design import design_caption

    d = _tilted_design()
    assert "MISSES T1 (tip > 0.5 cm or approach > 5° off" in design_caption(d)
    assert "MISSES" not in design_caption(d, approach_tol=40.0)
    save_design(d, tmp_path / "d.json")
    code, _, err = run_cli(capsys, "plot", str(tmp_path / "d.json"), "-o", str(tmp_path / "d.png"))
    assert code == 0
    assert "warning: 1 target missed: target 1: the last link arrives 30.0°" in err
    code, _, err = run_cli(capsys, "plot", str(tmp_path / "d.json"), "-o", str(tmp_path / "d.png"),
                           "--approach-tol", "35")
    assert code == 0 and "missed" not in err
    code, _, err = run_cli(capsys, "plot", str(tmp_path / "d.json"), "--reach-tol", "-1")
    assert code == 2 and "--reach-tol" in err


def test_optimize_warns_on_stderr_and_records_the_miss(tmp_path, capsys):
    """A run too short to aim well: the warning on stderr and in the summary, the miss in
    design.json with the tolerances given."""
    out = tmp_path / "o"
    code, stdout, err = run_cli(capsys, "optimize", "paper:1", "-a", "ga", "--pop", "10",
                                "--gen", "2", "--seed", "1", "--out", str(out),
                                "--display", "none", "--no-plot", "--approach-tol", "10")
    assert code == 0
    data = json.loads((out / "design.json").read_text())
    errors = [c["approach_error"] for c in data["configurations"]]
    assert max(errors) > 10  # this seed's design does miss
    missed = data["missed"]
    assert missed["approach_tol_deg"] == 10 and len(missed["targets"]) == sum(
        e > 10 for e in errors)
    assert "pymoo-sgr optimize: warning:" in err and " missed: target " in err
    assert stdout.count("WARNING missed target") == len(missed["targets"])
    assert all(math.isfinite(c["tip_distance"]) for c in data["configurations"])
