"""Hostile text (a task's or setting's name) in every file the package writes.

Every output is written for a corpus of hostile names and read back with a real parser:
CSV files with the csv module (no cell a spreadsheet reads as a formula, no broken row),
SVG files with xml.etree, the HTML page with html.parser (no element the name brought).
"""

from __future__ import annotations

import csv
import json
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from conftest import run_cli
from pymoo_sgr import SGRProblem, paper_task
from pymoo_sgr.core.output_text import CSV_TRIGGERS, csv_cell, csv_comment, shown, xml_text
from pymoo_sgr.task.schema import task_from_dict, task_to_dict

HOSTILE = [
    "ok,=1+1", "=HYPERLINK(\"http://x\",\"y\")", "+1", "-1", "@SUM(A1:A9)", "\tx", "\rx",
    "a\nb", "a\r\n=1,b", "\x00\x01\x07\x1b[31mred", "\x0b\x0c", "</title><script>alert(1)"
    "</script>", "a & b < c > d \" '", "$x^$", "\u202eevil", "\ufffe\uffff", "a,\"b,\n=c",
    "]]><!--", "x" * 5000,
]
#: All of them at once (for the slower writers: figures, the HTML page).
ALL_AT_ONCE = "".join(HOSTILE[:-1])


def _task(name: str):
    d = task_to_dict(paper_task(1))
    d["name"] = name
    return task_from_dict(d)


def _design(name: str):
    problem = SGRProblem(_task(name))
    x = np.random.default_rng(3).uniform(problem.xl, problem.xu)  # infeasible: comments too
    return problem.decode(x)


def _csv_cells_safe(path: Path) -> list[list[str]]:
    """Every row of a CSV file (comment lines too, as a spreadsheet reads them): one row
    per line, no cell starting a formula, no control character."""
    text = path.read_text(encoding="utf-8")
    rows = list(csv.reader(text.splitlines()))
    assert len(rows) == len(text.splitlines())  # no quoted cell spans a line
    with path.open(newline="", encoding="utf-8") as fh:
        assert len(list(csv.reader(fh))) == len(rows)  # the same read as a file
    for row in rows:
        for cell in row:
            assert not cell.lstrip(" ").startswith(CSV_TRIGGERS) or _number(cell), (path, cell)
            assert all(c.isprintable() for c in cell), (path, cell)
    return rows


def _number(cell: str) -> bool:
    try:
        float(cell)
        return True
    except ValueError:
        return False


class _Tags(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tags: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)


def _tags(html: str) -> list[str]:
    p = _Tags()
    p.feed(html)
    p.close()
    return p.tags


# ----------------------------------------------------------------------------- the rules

@pytest.mark.parametrize("name", HOSTILE[:-1])
def test_the_rules(name):
    cell = csv_cell(name)
    assert not cell.startswith(CSV_TRIGGERS) and cell.isprintable()
    assert list(csv.reader([csv_comment(f"for {name}: ok")]))  # one line
    assert "\n" not in csv_comment(name) and "\r" not in csv_comment(name)
    ET.fromstring(f"<t a=\"{xml_text(name)}\">{xml_text(name)}</t>")
    assert len(shown(name)) <= 120 and shown(name).isprintable()


def test_numbers_and_plain_text_are_left_alone():
    assert csv_cell(-1.5) == -1.5 and csv_cell(None) is None and csv_cell("GA") == "GA"
    assert csv_cell("paper:1") == "paper:1" and csv_comment("a, -1 b") == "a, '-1 b"
    assert shown("x" * 500).endswith("…") and len(shown("x" * 500)) == 120


# ----------------------------------------------------------------------------- the writers

@pytest.mark.parametrize("name", HOSTILE, ids=[repr(n)[:30] for n in HOSTILE])
def test_every_design_file_parses_back(name, tmp_path):
    from pymoo_sgr.export import (
        load_design,
        save_design,
        write_build_sheet,
        write_cutlist,
        write_drawing,
    )

    design = _design(name)
    save_design(design, tmp_path / "design.json")
    assert load_design(tmp_path / "design.json").task.name == name  # kept whole
    write_cutlist(design, tmp_path / "cutlist.csv")
    write_build_sheet(design, tmp_path / "build_sheet.csv")
    rows = _csv_cells_safe(tmp_path / "build_sheet.csv")
    assert rows[0][0].startswith("# build sheet for ")
    table = [r for r in rows if not r[0].startswith("#")]
    assert tuple(table[0]) == ("target", "joint", "distance_from_base_cm", "theta_x_deg",
                               "theta_y_deg", "everted_cm")
    assert all(len(r) == 6 for r in table)
    cut = _csv_cells_safe(tmp_path / "cutlist.csv")
    assert cut[0][0].startswith("# INFEASIBLE") and cut[1][0] == "link"
    write_drawing(design, tmp_path / "drawing.svg")
    root = ET.parse(tmp_path / "drawing.svg").getroot()
    title = root.find("{http://www.w3.org/2000/svg}title").text
    assert title.startswith(shown(name)) and title.isprintable()


def test_the_figures_and_the_html_page(tmp_path):
    from pymoo_sgr.plot import plot_design, plot_task, plot_tolerance
    from pymoo_sgr.plot.save import save_figure
    from pymoo_sgr.robustness import tolerance

    design = _design(ALL_AT_ONCE)
    save_figure(plot_design(design), tmp_path / "design.svg")
    ET.parse(tmp_path / "design.svg")
    save_figure(plot_task(design.task, views="top"), tmp_path / "task.png")
    save_figure(plot_tolerance(tolerance(design, samples=20)), tmp_path / "t.svg")
    ET.parse(tmp_path / "t.svg")
    pytest.importorskip("plotly")
    from pymoo_sgr.plot import design_html

    plain = _tags(design_html(_design("plain"), include_plotlyjs="cdn"))
    assert _tags(design_html(design, include_plotlyjs="cdn")) == plain
    assert _tags(design_html(design.task, include_plotlyjs="cdn")) == plain


def test_study_tables_neutralise_text(tmp_path):
    from pymoo_sgr.study.report import write_csv

    write_csv(tmp_path / "t.csv", ("task_key", "setting_name", "rank"),
              [{"task_key": n, "setting_name": n, "rank": -1.0} for n in HOSTILE[:-1]])
    rows = _csv_cells_safe(tmp_path / "t.csv")
    assert len(rows) == len(HOSTILE)
    assert [r[2] for r in rows[1:]] == ["-1.0"] * (len(HOSTILE) - 1)  # numbers as they are


def test_optimize_end_to_end_with_a_hostile_name(capsys, tmp_path):
    """Every file optimize writes, for a name that is a formula, a new row and a control
    character at once."""
    pytest.importorskip("plotly")
    d = task_to_dict(paper_task(1))
    d["name"] = "ok,=1+1\n=2+2\x01</title>$x^$"
    (tmp_path / "t.json").write_text(json.dumps(d))
    out = tmp_path / "out"
    code, _, err = run_cli(capsys, "optimize", str(tmp_path / "t.json"), "-a", "ga",
                           "--gen", "1", "--pop", "4", "--out", str(out), "--html",
                           "--display", "none")
    assert code == 0, err
    for f in ("cutlist.csv", "build_sheet.csv", "log.csv"):
        if (out / f).exists():
            _csv_cells_safe(out / f)
    ET.parse(out / "drawing.svg")
    assert "\n=2+2" not in (out / "design.html").read_text()
    assert (out / "design.png").stat().st_size > 0


def test_a_100000_character_name_is_cheap(tmp_path):
    """The longest name the limits allow is drawn as a short one: shown cut (it made a
    picture 3.4 GB large)."""
    from pymoo_sgr.export import write_drawing
    from pymoo_sgr.plot import plot_design
    from pymoo_sgr.plot.save import save_figure

    design = _design("n" * 100_000)
    save_figure(plot_design(design), tmp_path / "d.png")
    write_drawing(design, tmp_path / "d.svg")
    assert (tmp_path / "d.png").stat().st_size < 2_000_000
    assert len((tmp_path / "d.svg").read_text()) < 50_000
