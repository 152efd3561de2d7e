"""The drawing a builder cuts from: the +x reference line and the folds, each joint's
bending sides, the lay-flat width π·r, lengths to 1 mm with the cutting tolerance, the
trim of a link cut longer than any target everts it, and the tiled 1:1 PDF pages."""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from conftest import run_cli
from pymoo_sgr import SGRProblem, Target, Task, load_design
from pymoo_sgr.export import drawing_pdf, drawing_svg
from pymoo_sgr.export.drawing import PAPERS, DrawingError, bend_side, page_grid, trim_allowance
from pymoo_sgr.robustness import CUT_SIGMAS, cutting_tolerance, tolerance

SVG = "{http://www.w3.org/2000/svg}"
SEARCH = "docs/data/paper-task-1-search/design.json"


def _bent_design(body_radius: float = 0.0):
    """Links 40, 40, 60; joint 2 bends 30° about y (toward +x), the target 30 cm past
    joint 3 along the bent body, approached along it: node 2 is the first on the
    orientation segment (ε = 2, re-aimed to the same 30°), link 3 everts 30 of its 60 cm."""
    d = 40.0 * np.array([math.sin(math.radians(30)), 0.0, math.cos(math.radians(30))])
    target = np.array([0.0, 0.0, 40.0]) + d + 30.0 * d / 40.0 + 0.0
    task = Task(targets=(Target(position=tuple(target), orientation=(0.0, 30.0)),),
                n_links=3, angle_bounds_x=(-45.0, 45.0), body_radius=body_radius,
                name="bent")
    problem = SGRProblem(task)
    psi = np.zeros((3, 3))
    psi[1, 1] = 30.0  # θy of joint 2
    psi[-1] = (40.0, 40.0, 60.0)
    return problem.decode(problem.x_from_psi(psi))


def _svg(design, **kw):
    root = ET.fromstring(drawing_svg(design, **kw))
    return root, [t.text for t in root.iter(f"{SVG}text")]


def test_bend_side_hand_worked():
    assert bend_side(0.0, 30.0) == pytest.approx(0.0)  # θy > 0 toward +x
    assert bend_side(30.0, 0.0) == pytest.approx(-90.0)  # θx > 0 toward −y
    assert bend_side(-30.0, 0.0) == pytest.approx(90.0)
    assert abs(bend_side(0.0, -30.0)) == pytest.approx(180.0)  # toward −x: the far face
    assert bend_side(20.0, 20.0) == pytest.approx(-43.2, abs=0.1)


def test_reference_line_folds_and_bend_marks():
    design = _bent_design()
    assert design.feasible and design.configurations[0].eps == 2
    root, texts = _svg(design)
    body = root.find(f".//{SVG}rect[@id='body']")
    y_mid = float(body.get("y")) + float(body.get("height")) / 2
    xline = root.find(f".//{SVG}g[@id='x-line']/{SVG}line")
    assert float(xline.get("y1")) == pytest.approx(y_mid, abs=1e-3) == float(xline.get("y2"))
    assert float(xline.get("x2")) - float(xline.get("x1")) == pytest.approx(140.0, abs=1e-3)
    assert {"+x", "+y", "-y"} <= set(texts)
    # joint 2 bends toward +x: a filled dot on the +x line; joints 1 and 3 do not bend
    dot = root.find(f".//{SVG}circle[@id='bend-2-1']")
    assert float(dot.get("cy")) == pytest.approx(y_mid, abs=1e-3) and dot.get("fill") != "none"
    assert root.find(f".//{SVG}circle[@id='bend-1-1']") is None
    assert root.find(f".//{SVG}circle[@id='bend-3-1']") is None


def test_lay_flat_width_is_pi_r_with_a_body_radius():
    root, texts = _svg(_bent_design(body_radius=1.5))
    body = root.find(f".//{SVG}rect[@id='body']")
    assert float(body.get("height")) == pytest.approx(math.pi * 1.5, abs=1e-3)
    assert any("Lay-flat width π·r = 4.7 cm" in t for t in texts)
    root, texts = _svg(_bent_design(), strip_width_cm=3.0)
    assert float(root.find(f".//{SVG}rect[@id='body']").get("height")) == pytest.approx(3.0)
    assert any("not from the design" in t for t in texts)


def test_trim_of_a_link_cut_longer_than_any_target_everts():
    design = _bent_design()
    assert trim_allowance(design) == (3, pytest.approx(30.0), pytest.approx(30.0))
    root, texts = _svg(design)
    assert "may trim 30.0 cm" in texts
    assert any("Link 3 is cut 30.0 cm longer than any target everts it" in t for t in texts)
    rect = root.find(f".//{SVG}g[@id='trim']/{SVG}rect")
    assert float(rect.get("width")) == pytest.approx(30.0, abs=1e-3)
    paper = load_design(SEARCH)  # both targets evert 62.05 of link 4's 64.80 cm
    assert trim_allowance(paper)[:1] == (4,)
    assert trim_allowance(paper)[1] == pytest.approx(64.80 - 62.05, abs=0.01)


def test_cutting_tolerance_is_the_coarsest_that_keeps_the_targets_within_tau():
    design = load_design(SEARCH)
    sigma = cutting_tolerance(design)
    assert sigma in CUT_SIGMAS
    assert tolerance(design, samples=400, sigma_length=sigma, sigma_angle=0).p_within() >= 0.95
    coarser = CUT_SIGMAS[CUT_SIGMAS.index(sigma) + 1]
    assert tolerance(design, samples=400, sigma_length=coarser,
                     sigma_angle=0).p_within() < 0.95
    _, texts = _svg(design)
    assert any(f"Cut every link to ± {10 * sigma:g} mm" in t for t in texts)
    # hand-worked: ε = node 2, which a length error dL of link 1 moves along the vertical,
    # 0.5·|dL| off the 30°-tilted segment: within 0.5 cm while |dL| <= 1 cm, i.e. in 95.4 %
    # of builds at σ_L = 0.5 cm and 68 % at 1 cm
    bent = _bent_design()
    assert cutting_tolerance(bent) == 0.5
    assert cutting_tolerance(bent, tau=0.0) is None


def _pages(pdf: bytes) -> int:
    return len(re.findall(rb"/Type\s*/Page\b", pdf))


@pytest.mark.parametrize("paper", sorted(PAPERS))
def test_tiled_pages_at_1_to_1(paper):
    design = _bent_design()
    root, _ = _svg(design)
    vb = [float(v) for v in root.get("viewBox").split()]
    cols, rows = page_grid(vb[2], vb[3], paper)
    assert cols >= 2  # 140 cm of body on ~27 cm pages
    pdf = drawing_pdf(design, paper)
    assert pdf.startswith(b"%PDF") and _pages(pdf) == cols * rows
    w, h = PAPERS[paper]
    box = re.search(rb"/MediaBox\s*\[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", pdf)
    assert float(box.group(1)) == pytest.approx(w / 2.54 * 72, abs=0.1)
    assert float(box.group(2)) == pytest.approx(h / 2.54 * 72, abs=0.1)
    assert drawing_pdf(design, paper) == pdf  # no time stamp: the same bytes again
    with pytest.raises(DrawingError, match="paper"):
        drawing_pdf(design, "a3")


def test_page_grid_hand_worked():
    # A4 landscape: 29.7 − 2·1.2 = 27.3 cm printable, 26.3 cm a step (1 cm overlap)
    assert page_grid(27.3, 18.6, "a4") == (1, 1)
    assert page_grid(27.4, 18.6, "a4") == (2, 1)
    assert page_grid(53.6, 18.7, "a4") == (2, 2)


def test_optimize_writes_the_tiled_drawings(tmp_path, capsys):
    out = tmp_path / "o"
    code, stdout, _ = run_cli(capsys, "optimize", "paper:1", "-a", "ga", "--pop", "8",
                              "--gen", "1", "--out", str(out), "--display", "none",
                              "--no-plot")
    assert code == 0
    for name in ("drawing_a4.pdf", "drawing_letter.pdf"):
        assert (out / name).read_bytes().startswith(b"%PDF") and name in stdout
