"""What a builder gets from ``pymoo-sgr optimize`` (and the Python API): the build sheet,
the drawing of the body to cut, the flags on an infeasible design, the short repr and the
picture in notebooks; and what the command shows while it runs."""

from __future__ import annotations

import csv
import io
import json
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from pymoo.optimize import minimize

from conftest import run_cli
from pymoo_sgr import GA, SGRProblem, load_design, paper_task
from pymoo_sgr.cli import main
from pymoo_sgr.export import (
    BUILD_SHEET_COLUMNS,
    DrawingError,
    drawing_svg,
    write_build_sheet,
    write_cutlist,
)

SVG = "{http://www.w3.org/2000/svg}"


def read_table(path):
    """(comment lines, rows) of a CSV file whose leading lines may be ``#`` comments."""
    lines = path.read_text(encoding="utf-8").splitlines()
    comments = [ln[1:].strip() for ln in lines if ln.startswith("#")]
    rows = list(csv.DictReader(ln for ln in lines if not ln.startswith("#")))
    return comments, rows


@pytest.fixture(scope="module")
def feasible():
    """A feasible design of paper Task 1 (a short GA run finds one)."""
    problem = SGRProblem(paper_task(1))
    design = problem.decode(minimize(problem, GA(pop_size=60), ("n_gen", 40), seed=1).X)
    assert design.feasible
    return design


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    """pymoo-sgr optimize on paper Task 3 with a budget too small to be feasible."""
    out = tmp_path_factory.mktemp("cli") / "t3"
    import contextlib

    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()) as so:
        code = main(["optimize", "paper:3", "-a", "ga",
                     "--pop", "12", "--gen", "3", "--out", str(out),
                     "--display", "none", "--no-plot"])
    assert code == 0
    return out, so.getvalue(), err.getvalue()


def test_build_sheet_has_every_joint_of_every_target_as_the_design_says(cli_run):
    out, _, _ = cli_run
    design = load_design(out / "design.json")
    comments, rows = read_table(out / "build_sheet.csv")
    assert list(rows[0]) == list(BUILD_SHEET_COLUMNS)
    n = design.n_used_links
    assert [(int(r["target"]), int(r["joint"])) for r in rows] == [
        (i + 1, j + 1) for i in range(design.task.n_targets) for j in range(n)]
    _, cut = read_table(out / "cutlist.csv")
    for r in rows:
        c = design.configurations[int(r["target"]) - 1]
        j = int(r["joint"]) - 1
        assert float(r["distance_from_base_cm"]) == pytest.approx(
            float(cut[j]["joint_from_base_cm"]), abs=1e-9)
        assert float(r["distance_from_base_cm"]) == pytest.approx(
            sum(design.link_lengths[:j]), abs=1e-4)
        assert (float(r["theta_x_deg"]), float(r["theta_y_deg"])) == pytest.approx(
            tuple(c.joint_angles[j]), abs=1e-4)
        assert float(r["everted_cm"]) == pytest.approx(c.everted_lengths[j], abs=1e-4)
    text = " ".join(comments)
    assert "theta_x_deg about that link's own x axis" in text and "degrees" in text


def test_drawing_is_to_scale_with_every_joint_numbered_and_dimensioned(feasible):
    for scale in (1.0, 0.1):
        root = ET.fromstring(drawing_svg(feasible, scale=scale))
        vb = [float(v) for v in root.get("viewBox").split()]
        assert root.get("width") == f"{vb[2] * scale:.3f}cm"  # print at 100 %: to scale
        assert root.get("height") == f"{vb[3] * scale:.3f}cm"
        body = root.find(f".//{SVG}rect[@id='body']")
        x0 = float(body.get("x"))
        lengths = feasible.used_link_lengths
        assert float(body.get("width")) == pytest.approx(lengths.sum(), abs=1e-3)
        texts = [t.text for t in root.iter(f"{SVG}text")]
        for j, d in enumerate(feasible.joint_distances[: len(lengths)]):
            g = root.find(f".//{SVG}g[@id='joint-{j + 1}']")
            assert float(g.find(f"{SVG}line").get("x1")) == pytest.approx(x0 + d, abs=1e-3)
            assert f"J{j + 1}" in [t.text for t in g.iter(f"{SVG}text")]
            if j:
                assert f"J{j + 1}: {d:.1f} cm" in texts  # dimensioned from the base, to 1 mm
            assert f"{lengths[j]:.1f} cm" in texts  # written on its link
        assert f"end: {lengths.sum():.1f} cm" in texts
        ratio = "1:1" if scale == 1 else "1:10"
        assert any(f"Scale {ratio}" in t for t in texts)
        bar = root.find(f".//{SVG}g[@id='scale-bar']/{SVG}line")
        assert float(bar.get("x2")) - float(bar.get("x1")) == pytest.approx(10.0)
        assert not any("INFEASIBLE" in t for t in texts)
    with pytest.raises(DrawingError, match="scale: expected a positive number"):
        drawing_svg(feasible, scale=0)


def test_an_infeasible_design_is_flagged_everywhere(cli_run):
    out, stdout, stderr = cli_run
    design = load_design(out / "design.json")
    assert not design.feasible and design.violations
    assert "INFEASIBLE" in stdout.splitlines()[0]
    assert "warning: the design is INFEASIBLE" in stderr
    assert all(v in stderr for v in design.violations)
    data = json.loads((out / "design.json").read_text())
    assert data["feasible"] is False and data["violations"] == list(design.violations)
    first = (out / "cutlist.csv").read_text().splitlines()[0]
    assert first.startswith("# INFEASIBLE") and design.violations[0] in first
    comments, _ = read_table(out / "build_sheet.csv")
    assert "INFEASIBLE" in comments[0]
    assert "INFEASIBLE" in (out / "drawing.svg").read_text()
    assert re.search(r"g\d", design.violations[0])


def test_a_feasible_design_carries_no_flag(feasible, tmp_path):
    assert feasible.violations == ()
    write_cutlist(feasible, tmp_path / "c.csv")
    write_build_sheet(feasible, tmp_path / "b.csv")
    assert not (tmp_path / "c.csv").read_text().startswith("#")
    comments, rows = read_table(tmp_path / "b.csv")
    assert comments[0].endswith(": feasible") and len(rows) == 2 * feasible.n_used_links


def test_summary_prints_every_configurations_joint_angles(feasible):
    text = feasible.summary()
    for c in feasible.configurations:
        (line,) = [ln for ln in text.splitlines()
                   if ln.strip().startswith(f"target {c.target + 1}: 1(")]
        items = re.findall(r"(\d+)\((-?[\d.]+), (-?[\d.]+)\)", line)
        assert [int(j) for j, _, _ in items] == list(range(1, c.eps + 1))
        np.testing.assert_allclose([[float(a), float(b)] for _, a, b in items],
                                   c.joint_angles[: c.eps], atol=0.051)


def test_repr_is_one_short_line(feasible):
    for r in (repr(feasible), repr(feasible.configurations[0])):
        assert "\n" not in r and len(r) < 200
    assert repr(feasible).startswith("<Design for paper-task-1: feasible")


def test_a_design_shows_its_picture_in_a_notebook(feasible):
    pytest.importorskip("IPython")
    from IPython.core.interactiveshell import InteractiveShell

    from pymoo_sgr._notebook import register_notebook_display

    shell = InteractiveShell.instance()
    try:
        register_notebook_display()
        data, _ = shell.display_formatter.format(feasible)
        assert data["image/png"][:8] == b"\x89PNG\r\n\x1a\n"
        assert data["text/plain"] == repr(feasible)
    finally:
        InteractiveShell.clear_instance()


# --- what optimize shows while it runs ------------------------------------------------------

def _table_rows(text):
    return [int(m.group(1)) for m in re.finditer(r"^\s+(\d+) \|", text, re.MULTILINE)]


@pytest.mark.parametrize(("display", "rows"), [
    ("lines", [1, 3, 6, 9, 12, 15, 18, 21, 24, 25]),
    ("auto", [1, 3, 6, 9, 12, 15, 18, 21, 24, 25]),  # not a terminal: lines
    ("table", list(range(1, 26))),
    ("none", []),
])
def test_display_fits_a_screen_by_default(display, rows, tmp_path, capsys):
    code, out, _ = run_cli(capsys, "optimize", "paper:1", "-a", "ga",
                           "--pop", "8", "--gen", "25", "--out",
                           str(tmp_path / "o"), "--display", display, "--no-plot")
    assert code == 0 and _table_rows(out) == rows
    assert ("n_gen" in out) == bool(rows)


def test_display_progress_is_pymoos_bar(tmp_path, capsys):
    code, out, _ = run_cli(capsys, "optimize", "paper:1", "-a", "ga",
                           "--pop", "8", "--gen", "4", "--out",
                           str(tmp_path / "o"), "--display", "progress", "--no-plot")
    assert code == 0 and "100%" in out and _table_rows(out) == []


@pytest.mark.parametrize("ready", [True, False])
def test_optimize_says_when_the_silence_is_the_kernels_compiling(ready, tmp_path, capsys,
                                                                  monkeypatch):
    import pymoo_sgr.model.evaluate

    monkeypatch.setattr(pymoo_sgr.model.evaluate, "kernels_ready", lambda threads: ready)
    code, _, err = run_cli(capsys, "optimize", "paper:1", "-a", "ga",
                           "--pop", "8", "--gen", "2", "--out",
                           str(tmp_path / "o"), "--display", "none", "--no-plot")
    assert code == 0 and ("compiling the kernels (first run only" in err) == (not ready)


def test_kernels_cached_sees_numbas_cache(tmp_path, monkeypatch):
    import importlib

    from pymoo_sgr.core._numba_cache import kernels_cached

    (tmp_path / "fresh_kernel.py").write_text(
        "from numba import njit\n\n@njit(cache=True)\ndef f(x):\n    return x + 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module("fresh_kernel")
    assert kernels_cached(module.f) is False  # never compiled, nothing on disk
    assert module.f(1) == 2
    assert kernels_cached(module.f) is True  # compiled here
    del __import__("sys").modules["fresh_kernel"]
    again = importlib.import_module("fresh_kernel")
    assert not again.f.signatures and kernels_cached(again.f) is True  # found on disk


def test_html_from_the_command_line_works_offline(cli_run, tmp_path, capsys):
    out, _, _ = cli_run
    png = tmp_path / "d.png"
    code, _, _ = run_cli(capsys, "plot", str(out / "design.json"), "--out", str(png), "--html")
    html = (tmp_path / "d.html").read_text(encoding="utf-8")
    assert code == 0 and not re.search(r"<script[^>]*\bsrc=", html) and "plotly" in html
