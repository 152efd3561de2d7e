"""Designs at the tip and unreachable, strict problem options, one check path for every
evaluation, and the study's integrity checks (issue 14, families 1, 4, 5 and 6)."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pymoo_sgr import SGRProblem, Target, Task, paper_task
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.export import cutlist_rows, design_from_dict, design_to_dict, load_design
from pymoo_sgr.study import StoreError, StudySpec, run_study, study_status

# ----------------------------------------------------------------------------- 14.1


@st.composite
def short_link_designs(draw):
    """Designs of tasks whose targets lie at the edge of the robot's reach (n·lmax, the
    farthest a valid task may put them): ε is often the tip (n + 1) and the targets often
    unreachable."""
    n = draw(st.integers(2, 6))
    lmax = draw(st.floats(5.0, 60.0))
    lmin = lmax * draw(st.floats(0.5, 0.99))
    targets = []
    for _ in range(draw(st.integers(1, 3))):
        d = np.array([draw(st.floats(-1, 1)), draw(st.floats(-1, 1)), draw(st.floats(0.2, 1))])
        d *= n * lmax * draw(st.floats(0.8, 0.999)) / np.linalg.norm(d)
        targets.append(Target(tuple(d.tolist()),
                              (draw(st.floats(-60, 60)), draw(st.floats(-60, 60)))))
    task = Task(targets=tuple(targets), n_links=n, length_bounds=(lmin, lmax),
                first_joint_fixed=False, z_limits=(-20.0, 400.0))
    problem = SGRProblem(task)
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    return problem, problem.decode(rng.uniform(problem.xl, problem.xu))


@settings(max_examples=40, deadline=None)
@given(short_link_designs())
def test_every_view_of_a_design_handles_the_tip_and_unreachable_targets(pd):
    problem, design = pd
    n = problem.n_links
    text = design.summary()
    for c in design.configurations:
        assert 2 <= c.eps <= n + 1 and 1 <= c.n_bar <= n
        assert (c.theta_eps is None) == (c.eps == n + 1)
        if c.eps == n + 1:
            assert "ε is the tip" in text
        if not c.reached:
            assert "UNREACHABLE" in text
    rows = cutlist_rows(design)
    assert len(rows) == design.n_used_links
    assert len(design.visiting_plan().steps) == len(design.configurations)
    back = design_from_dict(json.loads(json.dumps(design_to_dict(design))), verify=True)
    assert back.summary() == text


def _far_task() -> Task:
    """Two links of 69–70 cm, the first pointing straight down, and a target (a point: its
    orientation segment has no length) 139 cm below the base, just within reach: the tip
    is always nearer to it than joint 2 (69–70 cm away), so every ε is the tip."""
    t = (0.0, 0.0, 139.0)
    return Task(targets=(Target(t, segment_end=t),), n_links=2, length_bounds=(69.0, 70.0))


def test_a_tip_design_through_the_design_file_plot_and_record(tmp_path):
    from pymoo_sgr.export import save_design
    from pymoo_sgr.plot import plot_design

    problem = SGRProblem(_far_task())
    design = problem.decode((problem.xl + problem.xu) / 2)
    assert [c.eps for c in design.configurations] == [3]
    assert design.configurations[0].theta_eps is None and not design.feasible
    save_design(design, tmp_path / "d.json")
    assert load_design(tmp_path / "d.json", verify=True).configurations[0].eps == 3
    plot_design(design)
    from pymoo_sgr import tolerance

    assert tolerance(design, samples=8).ik.shape == (8, 1)


def test_optimize_overwrite_with_a_tip_design(tmp_path, capsys):
    from pymoo_sgr.cli import main
    from pymoo_sgr.task import save_task

    task = save_task(_far_task(), tmp_path / "far.yaml")
    argv = ["optimize", str(task), "-a", "ga", "--gen", "2", "--pop", "6", "--no-plot", "--display",
            "none", "--out", str(tmp_path / "out")]
    assert main(argv) == 0
    assert main([*argv, "--overwrite"]) == 0
    out = capsys.readouterr().out
    assert out.count("θε=— (ε is the tip)") == 2
    assert load_design(tmp_path / "out" / "design.json").configurations[0].eps == 3


# ----------------------------------------------------------------------------- 14.4


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"fixed_in_x": "no"}, "fixed_in_x: expected true or false, got 'no'"),
    ({"fixed_in_x": 1}, "fixed_in_x: expected true or false, got 1"),
    ({"full_sweep_at_eps": "yes"}, "full_sweep_at_eps: expected true or false"),
    ({"R": "100"}, "R: expected a finite number, got '100'"),
    ({"R": True}, "R: expected a finite number, got True"),
    ({"R": 1e300}, "R: expected a number in [0, 1e+12]"),
    ({"sweep_step": 1e-9}, "sweep_step: expected a number in [0.01, 90]"),
    ({"sweep_step": "3"}, "sweep_step: expected a number of degrees, got '3'"),
    ({"round_decimals": True}, "round_decimals: expected an integer >= 0, got True"),
    ({"round_decimals": "3"}, "round_decimals: expected an integer >= 0, got '3'"),
    ({"round_decimals": 400}, "round_decimals: expected an integer <= 15, got 400"),
    ({"threads": "2"}, "threads: expected an integer >= 1 or 'auto', got '2'"),
])
def test_problem_options_are_strict(kwargs, message):
    with pytest.raises(SGRError) as info:
        SGRProblem(paper_task(1), **kwargs)
    assert str(info.value).startswith(message), str(info.value)


def test_valid_option_forms_still_work():
    p = SGRProblem(paper_task(1), R=np.float64(50), round_decimals=3.0, sweep_step=2,
                   fixed_in_x=np.bool_(True), threads=np.int64(2))
    assert (p.R, p.round_decimals, p.sweep_step, p.fixed_in_x, p.threads) == (50.0, 3, 2.0,
                                                                             True, 2)
    assert type(p.round_decimals) is int and type(p.fixed_in_x) is bool


# ----------------------------------------------------------------------------- 14.5


@pytest.fixture(scope="module")
def problem():
    return SGRProblem(paper_task(1))


def _psi(problem, n=3):
    x = np.random.default_rng(5).uniform(problem.xl, problem.xu, (n, problem.n_var))
    return np.stack([problem.psi_from_x(r) for r in x])


@pytest.mark.parametrize(("where", "value", "message"), [
    ((1, 0, 4), np.nan, r"psi\[1, 0, 4\]: not a finite number \(nan\)"),
    ((2, 3, 7), np.inf, r"psi\[2, 3, 7\]: not a finite number"),
    ((0, -1, 5), -3.0, r"psi\[0\]: link length l_6 = -3.0 cm is not positive"),
    ((0, -1, 5), 1e308, r"psi\[0\]: link length l_6 = 1e\+308 cm is longer than 1e\+06 cm"),
    ((1, 2, 3), 1e308, r"psi\[1, 2, 3\]: joint angle 1e\+308 deg is larger in magnitude"),
])
def test_evaluate_psi_makes_the_checks_of_evaluate(problem, where, value, message):
    psi = _psi(problem)
    psi[where] = value
    with pytest.raises(SGRError, match=message):
        problem.evaluate_psi(psi)
    # the same entry of x through evaluate and decode: the same check, in x's terms
    col = int(problem._src_x[where[1], where[2]])
    assert col >= 0
    x = problem.x_from_psi(_psi(problem))
    x[where[0], col] = value
    with pytest.raises(SGRError, match=r"^x\["):
        problem.evaluate(x)
    with pytest.raises(SGRError, match=r"^x\["):
        problem.decode(x[where[0]])


@pytest.mark.parametrize("bad", [
    np.zeros((2, 5)), np.zeros((2, 4, 20)), [["a"] * 20] * 5, [[1.0, 2.0], [3.0]], "psi",
])
def test_wrong_shapes_and_types_are_our_error(problem, bad):
    with pytest.raises(SGRError, match="psi: expected"):
        problem.evaluate_psi(bad)


@pytest.mark.parametrize("bad", [[["a"] * 4], [[1.0, 2.0], [3.0]], [[1.0] * 3]])
def test_x_of_the_wrong_type_or_shape_in_a_list_is_our_error(problem, bad):
    """pymoo hands a list to _evaluate unchecked; an ndarray of the wrong width is checked
    by pymoo's own assert first (see the report), and by us under ``python -O``."""
    with pytest.raises(SGRError, match="x: expected"):
        problem.evaluate(bad)
    with pytest.raises(SGRError, match="x: "):
        problem.decode(bad[0])


def test_decode_and_evaluate_psi_agree_on_a_valid_design(problem):
    psi = _psi(problem, 1)
    ev = problem.evaluate_psi(psi)
    d = problem.decode(problem.x_from_psi(psi[0]))
    np.testing.assert_array_equal(ev.F[0], d.F)


# ----------------------------------------------------------------------------- 14.6

MINI = {"tasks": ["paper:1"], "settings": [1], "runs": 2, "pop_size": 10, "n_gen": 2}


@pytest.fixture(scope="module")
def mini_study(tmp_path_factory):
    d = tmp_path_factory.mktemp("study") / "s"
    assert run_study(d, StudySpec(**MINI), serial=True, progress=False).ok
    return d


def test_a_deleted_manifest_does_not_adopt_old_records(mini_study, tmp_path):
    d = shutil.copytree(mini_study, tmp_path / "s")
    (d / "manifest.json").unlink()
    records = sorted(p.read_text() for p in (d / "runs").rglob("*.json"))
    with pytest.raises(StoreError, match="holds 2 run file.* but no manifest.json"):
        run_study(d, StudySpec(**{**MINI, "pop_size": 12}), serial=True, progress=False)
    assert not (d / "manifest.json").exists()
    assert sorted(p.read_text() for p in (d / "runs").rglob("*.json")) == records


def test_a_record_of_another_budget_is_redone_with_a_note(mini_study, tmp_path):
    import io

    d = shutil.copytree(mini_study, tmp_path / "s")
    rec = d / "runs" / "paper-1" / "s001" / "r002.json"
    data = json.loads(rec.read_text())
    data["n_gen"] = 5
    rec.write_text(json.dumps(data))
    status = study_status(d)
    assert status["totals"]["done"] == 1 and status["totals"]["corrupt"] == 1
    assert status["corrupt_reasons"] == {str(rec): "n_gen: 5 differs from the manifest's 2"}
    stream = io.StringIO()
    summary = run_study(d, None, serial=True, progress=False, stream=stream)
    assert summary.completed == 1 and summary.ok
    assert "1 run(s) have a corrupt record or one that does not fit the manifest" in \
        stream.getvalue() and "n_gen: 5 differs" in stream.getvalue()
    assert json.loads(rec.read_text())["n_gen"] == 2
    assert study_status(d)["totals"]["done"] == 2


def test_a_null_objective_is_kept(mini_study, tmp_path):
    """NaN is written as null and ranks last: such a record is done (a run that gave a
    NaN would give it again), not redone forever."""
    d = shutil.copytree(mini_study, tmp_path / "s")
    rec = d / "runs" / "paper-1" / "s001" / "r001.json"
    data = json.loads(rec.read_text())
    data["F"][0] = data["objectives"]["IK"] = None  # as the runner writes a NaN IK
    rec.write_text(json.dumps(data))
    assert study_status(d)["totals"]["done"] == 2


def test_custom_settings_keep_their_own_ids():
    from pymoo_sgr import Setting
    from pymoo_sgr.study import StudySpecError

    paper1 = Setting(99, "GA", "mine", {"alpha": 0.5, "prob_mut": 0.2})
    with pytest.raises(StudySpecError, match="settings\\[0\\].id: this is the paper's "
                                             "setting 1"):
        StudySpec(tasks=["paper:1"], settings=[paper1])
    changed = Setting(1, "GA", "GA α=0.500 pm=0.2", {"alpha": 0.3, "prob_mut": 0.2})
    with pytest.raises(StudySpecError, match="settings\\[0\\].id: 1 is the paper's setting 1"):
        StudySpec(tasks=["paper:1"], settings=[changed])
    StudySpec(tasks=["paper:1"], settings=[Setting(99, "GA", "mine", {"alpha": 0.3})])


@pytest.mark.parametrize(("cls", "kwargs", "message"), [
    ("GA", {"alpha": 1e308}, "alpha: expected a number in [0, 10], got 1e+308"),
    ("GA", {"alpha": True}, "alpha: expected a number in [0, 10], got True"),
    ("GA", {"prob_mut": True}, "prob_mut: expected a number in [0, 1], got True"),
    ("GA", {"pop_size": "10"}, "pop_size: expected an integer >= 1, got '10'"),
    ("GA", {"pop_size": 10**12}, "pop_size: expected an integer <= 100000"),
    ("PSO", {"w": 1e308}, "w: expected a number in [0, 10]"),
    ("PSO", {"elitist": "no"}, "elitist: expected true or false, got 'no'"),
    ("PSO", {"pop_size": 2.5}, "pop_size: expected an integer >= 1, got 2.5"),
    ("DE", {"F": 1e308}, "F: expected a number in (0, 2], got 1e+308"),
    ("DE", {"F": 0}, "F: expected a number in (0, 2], got 0"),
    ("DE", {"CR": True}, "CR: expected a number in [0, 1], got True"),
    ("BBBC", {"elitist": 1}, "elitist: expected true or false, got 1"),
])
def test_algorithm_options_are_strict(cls, kwargs, message):
    import pymoo_sgr
    from pymoo_sgr.core.options import AlgorithmSettingsError

    with pytest.raises(AlgorithmSettingsError) as info:
        getattr(pymoo_sgr, cls)(**kwargs)
    assert str(info.value).startswith(message), str(info.value)


def test_tolerance_samples_are_bounded_before_any_allocation(problem):
    from pymoo_sgr import tolerance
    from pymoo_sgr.robustness import ToleranceError

    design = problem.decode((problem.xl + problem.xu) / 2)
    with pytest.raises(ToleranceError, match=r"samples: expected an integer <= 1000000 "
                                             r"\(the limit; raise it with PYMOO_SGR_LIMITS"):
        tolerance(design, samples=10**12)
    with pytest.raises(ToleranceError, match="sigma_angle: expected a number, got str '1'"):
        tolerance(design, sigma_angle="1")


@pytest.mark.parametrize("edit, field", [
    (lambda r: r.update(penalty=-1000.0), "penalty"),
    (lambda r: r.update(feasible=not r["feasible"]), "feasible"),
    (lambda r: r.update(x=r["x"][:5]), "x"),
    (lambda r: r.update(G=r["G"] + [0.0]), "G"),
    (lambda r: r["objectives"].update(IK=r["F"][0] + 1.0), "objectives"),
])
def test_a_record_whose_numbers_contradict_themselves_is_redone(mini_study, tmp_path, edit,
                                                                field):
    """A record is checked for what its numbers mean, not only their types: a negative
    penalty, a feasibility that does not fit the penalty, a design of the wrong size, or
    objectives other than F make it a corrupt record (redone on resume, never ranked)."""
    d = shutil.copytree(mini_study, tmp_path / "s")
    rec = d / "runs" / "paper-1" / "s001" / "r001.json"
    data = json.loads(rec.read_text())
    edit(data)
    rec.write_text(json.dumps(data))
    assert study_status(d)["totals"]["done"] == 1  # the other run only
    from pymoo_sgr.study.checks import RecordCheck
    from pymoo_sgr.study.store import read_manifest, scan

    assert ("paper-1", 1, 1) in scan(d).corrupt
    why = RecordCheck(read_manifest(d)).problem(data, ("paper-1", 1, 1), False)
    assert why.startswith(f"{field}: "), why
