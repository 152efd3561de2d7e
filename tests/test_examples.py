"""The examples run (with tiny budgets), so the README and docs cannot rot."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_quickstart_prints_a_design():
    run = subprocess.run(
        [sys.executable, str(EXAMPLES / "quickstart.py"), "--pop", "20", "--gen", "5",
         "--quiet", "--task", "2"],
        capture_output=True, text=True, timeout=300, check=True)
    assert "Design for paper-task-2" in run.stdout
    assert len(re.findall(r"^  target \d+: ε=", run.stdout, re.MULTILINE)) == 4
    assert "links to manufacture" in run.stdout


def test_headline_snippet():
    from pymoo.optimize import minimize

    from pymoo_sgr import GA, RankPartitioning, SGRProblem, paper_task

    res = minimize(SGRProblem(paper_task(1)), GA(pop_size=20, survival=RankPartitioning()),
                   ("n_gen", 5), seed=1)
    assert res.X.shape == (96,) and res.F.shape == (5,)


def _example(name: str):
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_custom_task_example(tmp_path):
    import json

    from pymoo_sgr import load_design, load_task

    out = _example("custom_task").main(["--pop", "20", "--gen", "4", "--out",
                                        str(tmp_path)])
    task = load_task(out / "shelf.yaml")
    assert task.name == "shelf" and task.n_targets == 1 and len(task.obstacles) > 10
    design = load_design(out / "design.json", verify=True)
    assert design.task == task
    assert json.loads((out / "design.json").read_text())["task"]["name"] == "shelf"
    for name in ("task.png", "design.png", "cutlist.csv"):
        assert (out / name).stat().st_size > 0


def test_small_study_example(tmp_path):
    import csv

    report = _example("small_study").main(["--out", str(tmp_path / "s"), "--runs", "2",
                                           "--pop", "10", "--gen", "3", "--serial"])
    assert report.name == "report.md" and "## Task `paper:2`" in report.read_text()
    with (report.parent / "ranks.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * 4 * 2  # tasks × settings × runs


def test_material_loss_example(tmp_path, capsys):
    import csv

    from pymoo_sgr import load_design

    out = _example("material_loss").main(["--pop", "20", "--gen", "5", "--out",
                                          str(tmp_path)])
    printed = capsys.readouterr().out
    assert printed.count("the tip misses by") == 2
    assert "material lost in bends: on, body radius 2 cm" in printed
    design = load_design(out / "design.json", verify=True)
    assert design.task.body_radius == 2.0
    with (out / "cutlist.csv").open() as fh:  # an infeasible design's has a # line first
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    assert rows and all(r["body_radius_cm"] == "2.0" for r in rows)
    assert (out / "design.png").stat().st_size > 0


def test_plan_and_tolerance_example(tmp_path, capsys):
    import matplotlib.image as mpimg

    out = _example("plan_and_tolerance").main(["--samples", "300", "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert "Visiting plan (exact, Held-Karp" in printed
    assert "1. target 3: grow 105.61 cm" in printed  # the shallow branches first
    assert "Tolerance of the trunk design: 300 samples" in printed
    for path in out.values():
        assert mpimg.imread(path).shape[0] > 200
