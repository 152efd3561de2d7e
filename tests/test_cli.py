"""The ``pymoo-sgr`` command line end to end: optimize, tasks, plot; exit codes 0 / 1 / 2."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

from conftest import run_cli
from pymoo_sgr import SGRProblem, load_design, paper_task
from pymoo_sgr.cli import main
from pymoo_sgr.task import dumps_task, loads_task


@pytest.fixture(scope="module")
def optimized(tmp_path_factory):
    """One small optimize run of paper Task 1 (written through the real CLI)."""
    out = tmp_path_factory.mktemp("opt") / "t1"
    code = main(["optimize", "paper:1", "-a", "ga", "--pop", "30", "--gen", "6", "--seed", "4",
                 "--out", str(out), "--display", "none"])
    assert code == 0
    return out


def test_optimize_writes_design_cutlist_log_and_picture(optimized):
    for name in ("design.json", "cutlist.csv", "build_sheet.csv", "drawing.svg", "log.csv",
                 "design.png"):
        assert (optimized / name).stat().st_size > 0, name
    design = load_design(optimized / "design.json", verify=True)
    assert design.task == paper_task(1)
    meta = design.meta
    assert (meta["algorithm"], meta["pop_size"], meta["n_gen"], meta["seed"]) == ("GA", 30, 6, 4)
    assert meta["n_eval"] == 30 * 6 and set(meta["versions"]) >= {"pymoo_sgr", "pymoo"}
    with (optimized / "log.csv").open() as fh:
        log = list(csv.DictReader(fh))
    assert [int(r["n_gen"]) for r in log] == list(range(1, 7))
    assert float(log[-1]["IK"]) == pytest.approx(design.objectives["IK"])
    with (optimized / "cutlist.csv").open() as fh:
        cut = list(csv.DictReader(fh))
    assert len(cut) == design.n_used_links
    img = mpimg.imread(optimized / "design.png")
    assert img.ndim == 3 and min(img.shape[:2]) > 200


def test_optimize_is_reproducible_and_matches_the_python_api(optimized, tmp_path, capsys):
    from pymoo.optimize import minimize

    from pymoo_sgr import GA

    code, out, _ = run_cli(capsys, "optimize", "paper:1", "-a", "ga", "--pop", "30", "--gen", "6",
                           "--seed", "4", "--out", str(tmp_path / "again"), "--display", "none",
                           "--no-plot", "--threads", "1")
    assert code == 0 and "Design for paper-task-1" in out
    a = json.loads((optimized / "design.json").read_text())
    b = json.loads((tmp_path / "again" / "design.json").read_text())
    assert a["x"] == b["x"] and a["objectives"] == b["objectives"]
    problem = SGRProblem(paper_task(1))
    res = minimize(problem, GA(pop_size=30), ("n_gen", 6), seed=4)
    np.testing.assert_array_equal(np.asarray(a["x"]), res.X)


@pytest.mark.parametrize("algorithm", ["pso", "de", "bbbc"])
def test_optimize_other_algorithms(algorithm, tmp_path, capsys):
    extra = {"pso": ["--w", "0.6", "--c1", "2.5", "--c2", "0.5"],
             "de": ["--variant", "current-to-best/1", "--F", "0.75"],
             "bbbc": ["--centre", "mass", "--elitist"]}[algorithm]
    code, out, _ = run_cli(capsys, "optimize", "paper:2", "-a", algorithm, *extra, "--pop", "12",
                           "--gen", "3", "--out", str(tmp_path), "--display", "none", "--no-plot")
    assert code == 0, out
    meta = load_design(tmp_path / "design.json").meta
    assert meta["algorithm"] == algorithm.upper()
    given = {e[2:] for e in extra if e.startswith("--")}
    assert set(meta["given"]) == given
    # every setting is recorded as used: the options given and the defaults of the rest
    expected = {"pso": {"w": 0.6, "c1": 2.5, "c2": 0.5, "elitist": False, "adaptive": False},
                "de": {"variant": "current-to-best/1", "F": 0.75, "CR": 1.0, "elitist": False},
                "bbbc": {"centre": "mass", "elitist": True, "rescale": "all"}}[algorithm]
    assert expected.items() <= meta["params"].items(), meta["params"]


def test_optimize_paper_setting_and_progress(tmp_path, capsys):
    code, out, _ = run_cli(capsys, "optimize", "paper:1", "--setting", "47", "--pop", "10",
                           "--gen", "4", "--out", str(tmp_path), "--display", "progress",
                           "--no-plot")
    assert code == 0
    meta = load_design(tmp_path / "design.json").meta
    assert (meta["setting_id"], meta["algorithm"]) == (47, "DE")
    assert "100%" in out  # pymoo's progress bar ran to the end


def test_optimize_task_file_and_default_out_dir(tmp_path, capsys, monkeypatch):
    path = tmp_path / "mine.yaml"
    path.write_text(dumps_task(paper_task(1)).replace("paper-task-1", "my shelf"))
    monkeypatch.chdir(tmp_path)
    for expected in ("designs/my-shelf-ga-seed1", "designs/my-shelf-ga-seed1-2"):
        code, out, _ = run_cli(capsys, "optimize", str(path), "-a", "ga", "--pop", "10",
                               "--gen", "2", "--display", "none", "--no-plot")
        assert code == 0 and f"wrote {expected}/design.json" in out
    assert (tmp_path / "designs/my-shelf-ga-seed1/design.json").exists()


@pytest.mark.parametrize(("argv", "message"), [
    (["-a", "ga", "--w", "0.5"], "--w does not apply to GA"),
    (["--setting", "99"], "--setting: expected an id in 1..59"),
    (["--setting", "3", "--alpha", "0.4"], "--setting fixes the algorithm's parameters"),
    (["--pop", "0"], "expected a positive integer"),
    (["--prob-mut", "1.5"], "expected a probability in [0, 1]"),
    (["-a", "nsga2"], "invalid choice"),
    (["-a", "de", "--variant", "best/9"], "DE:"),
    (["--threads", "0"], "argument --threads: expected a positive integer"),
])
def test_optimize_usage_errors_exit_2(argv, message, capsys):
    code, _, err = run_cli(capsys, "optimize", "paper:1", *argv)
    assert code == 2 and message in err


def test_optimize_refuses_to_overwrite(optimized, capsys):
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--out", str(optimized))
    assert code == 2 and "already holds design.json" in err and "--overwrite" in err


def test_optimize_bad_task_exits_1(tmp_path, capsys):
    code, _, err = run_cli(capsys, "optimize", str(tmp_path / "missing.yaml"))
    assert code == 1 and "no such task file" in err
    code, _, err = run_cli(capsys, "optimize", "paper:7")
    assert code == 1 and "paper task: expected one of [1, 2, 3]" in err


def test_tasks_list_and_show(capsys):
    code, out, _ = run_cli(capsys, "tasks", "list")
    assert code == 0
    assert [line.split()[0] for line in out.splitlines() if line.startswith("paper:")] == [
        "paper:1", "paper:2", "paper:3"]
    assert "8 targets, 16 cylinders" in out
    code, out, err = run_cli(capsys, "tasks", "show", "paper:2")
    assert code == 0 and loads_task(out) == paper_task(2) and "4 targets" in err
    code, out, _ = run_cli(capsys, "tasks", "show", "paper:3", "--format", "json")
    assert code == 0 and json.loads(out)["name"] == "paper-task-3"


def test_tasks_validate_good_and_broken_files(tmp_path, capsys):
    good = tmp_path / "good.yaml"
    good.write_text(dumps_task(paper_task(1)))
    bad = tmp_path / "bad.yaml"
    bad.write_text(dumps_task(paper_task(1)).replace("n_links: 20", "n_links: -3")
                   .replace("radius: 12.5", "radius: -1", 1))
    code, out, _ = run_cli(capsys, "tasks", "validate", str(good))
    assert code == 0 and out.startswith(f"{good}: ok")
    code, out, err = run_cli(capsys, "tasks", "validate", str(good), str(bad))
    assert code == 1 and "1 of 2 task file(s) invalid" in err
    lines = [line for line in out.splitlines() if line.startswith(str(bad))]
    assert len(lines) == 2, out  # one clear line per problem, each naming the field
    assert any("n_links: expected an integer >= 2, got -3" in line for line in lines)
    assert any("radius" in line for line in lines)
    not_yaml = tmp_path / "x.yaml"
    not_yaml.write_text("targets: [1, 2\n")
    code, out, _ = run_cli(capsys, "tasks", "validate", str(not_yaml))
    assert code == 1 and out.count("\n") == 1


def test_tasks_plot(tmp_path, capsys):
    out = tmp_path / "t3.svg"
    code, stdout, _ = run_cli(capsys, "tasks", "plot", "paper:3", "--out", str(out))
    assert code == 0 and out.read_text().lstrip().startswith("<?xml")


def test_plot_redraws_a_saved_design(optimized, tmp_path, capsys):
    png = tmp_path / "again.png"
    code, out, _ = run_cli(capsys, "plot", str(optimized / "design.json"), "--out", str(png),
                           "--log", str(optimized / "log.csv"), "--verify")
    assert code == 0
    assert mpimg.imread(png).ndim == 3
    assert (tmp_path / "again_convergence.png").stat().st_size > 0
    broken = tmp_path / "broken.json"
    broken.write_text("{}")
    code, _, err = run_cli(capsys, "plot", str(broken))
    assert code == 1 and "schema: missing" in err


def test_help_everywhere_and_usage_exit_code(capsys):
    for argv in (["--help"], ["optimize", "--help"], ["tasks", "--help"],
                 ["tasks", "validate", "--help"], ["plot", "--help"], ["study", "--help"]):
        code, out, _ = run_cli(capsys, *argv)
        assert code == 0 and "usage: pymoo-sgr" in out, argv
    code, _, err = run_cli(capsys)
    assert code == 2 and "required" in err
    code, _, _ = run_cli(capsys, "frobnicate")
    assert code == 2


def test_console_script_entry_point():
    res = subprocess.run([sys.executable, "-m", "pymoo_sgr.cli", "tasks", "list"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "paper:3" in res.stdout


@pytest.mark.parametrize(("argv", "message"), [
    (["--seed", "-1"], "expected an integer >= 0"),
    (["--setting", "45", "--pop", "2"], "--setting 45 (DE best/1 F=1.00): pop_size: best/1 needs"),
    (["-a", "pso", "--w", "-3"], "PSO: w"),
    (["-a", "pso", "--c1", "nan"], "PSO: c1"),
])
def test_more_usage_errors_before_any_work(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(capsys, "optimize", "paper:1", "-a", "ga", "--gen", "2", *argv)
    assert code == 2 and message in err, err
    assert not (tmp_path / "designs").exists() or not any((tmp_path / "designs").iterdir())


def test_out_that_is_a_file(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("mine")
    code, _, err = run_cli(capsys, "optimize", "paper:1", "--out", str(f))
    assert code == 2 and "exists and is not a folder" in err and f.read_text() == "mine"


def test_overwrite_replaces_every_earlier_result(tmp_path, capsys):
    out = tmp_path / "o"
    args = ["optimize", "paper:1", "-a", "ga", "--pop", "10", "--gen", "2", "--out", str(out),
            "--display", "none"]
    assert run_cli(capsys, *args)[0] == 0 and (out / "design.png").exists()
    (out / "notes.txt").write_text("my notes")
    assert run_cli(capsys, *args, "--overwrite", "--no-plot", "--seed", "7")[0] == 0
    assert not (out / "design.png").exists()  # no stale picture of the earlier design
    assert load_design(out / "design.json").meta["seed"] == 7
    assert (out / "notes.txt").read_text() == "my notes"  # not ours: kept
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]  # no staging folder left


def test_failed_run_leaves_no_output(tmp_path, capsys, monkeypatch):
    import pymoo.optimize

    from pymoo_sgr.core.errors import SGRError

    def boom(*a, **k):
        raise SGRError("simulated failure")

    monkeypatch.setattr(pymoo.optimize, "minimize", boom)
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(capsys, "optimize", "paper:1", "-a", "ga", "--display", "none")
    assert code == 1 and "simulated failure" in err
    assert list((tmp_path / "designs").iterdir()) == []
    out = tmp_path / "kept"
    out.mkdir()
    (out / "design.json").write_text("{}")
    code, _, _ = run_cli(capsys, "optimize", "paper:1", "-a", "ga", "--out", str(out),
                         "--overwrite")
    assert code == 1 and (out / "design.json").read_text() == "{}"  # the old result stays
    assert sorted(p.name for p in tmp_path.iterdir()) == ["designs", "kept"]


def test_meta_records_the_command_given(optimized):
    meta = load_design(optimized / "design.json").meta
    assert meta["command"].startswith("pymoo-sgr optimize paper:1 -a ga --pop 30 --gen 6")


def test_image_paths(optimized, tmp_path, capsys):
    code, _, err = run_cli(capsys, "plot", str(optimized / "design.json"), "--out",
                           str(tmp_path / "x.foo"))
    assert code == 2 and "unknown image format '.foo'" in err
    nested = tmp_path / "new" / "dir" / "d.pdf"
    assert run_cli(capsys, "plot", str(optimized / "design.json"), "--out", str(nested))[0] == 0
    assert nested.read_bytes().startswith(b"%PDF")
    code, _, err = run_cli(capsys, "tasks", "plot", "paper:1", "-o", str(tmp_path / "t.txt"))
    assert code == 2 and "unknown image format" in err


def test_tasks_plot_default_name_is_a_safe_file_name(tmp_path, capsys, monkeypatch):
    path = tmp_path / "t.yaml"
    path.write_text(dumps_task(paper_task(1)).replace("name: paper-task-1",
                                                      "name: shelf/left side"))
    monkeypatch.chdir(tmp_path)
    code, out, _ = run_cli(capsys, "tasks", "plot", str(path))
    assert code == 0 and (tmp_path / "shelf-left-side.png").exists()


def test_unwritable_output_is_one_clear_error(optimized, tmp_path, capsys):
    blocker = tmp_path / "blocker"
    blocker.write_text("a file, not a folder")
    code, _, err = run_cli(capsys, "plot", str(optimized / "design.json"), "--out",
                           str(blocker / "x.png"))
    assert code == 1 and "blocker" in err and "Traceback" not in err


def test_a_closed_pipe_stops_quietly(monkeypatch, capsys):
    import os

    r, w = os.pipe()
    os.close(r)  # the reader is gone, as with `pymoo-sgr tasks show paper:3 | head -1`
    out = open(w, "w", buffering=1)  # noqa: SIM115 - closed below
    monkeypatch.setattr(sys, "stdout", out)
    try:
        code = main(["tasks", "show", "paper:3"])
    finally:
        monkeypatch.undo()
        out.close()
    err = capsys.readouterr().err
    assert code == 1 and "error" not in err and "Traceback" not in err


def test_tolerance_shows_its_output_file_escaped(tmp_path, capsys):
    # a control character in --out reaches the terminal escaped, as in every other message
    from hand_designs import hand_design
    from pymoo_sgr.export import save_design

    path = save_design(hand_design(), tmp_path / "design.json")
    out = tmp_path / "tol\x1b[31m.png"
    assert main(["tolerance", str(path), "--samples", "50", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert out.exists()
    assert "\x1b" not in printed and "tol\\x1b[31m.png" in printed
