"""docs/replication.md is what tests/tools/replication.py renders from the committed runs.

The page's numbers come only from docs/replication/runs.csv and study.json (and the
package): a changed CSV, template or analysis that is not re-rendered fails here. Re-render
with ``python tests/tools/replication.py render``.
"""

from __future__ import annotations

import csv
import re

import pytest

from tests.tools import replication as R


@pytest.fixture(scope="module")
def rendered() -> tuple[str, str]:
    return R.render(figures=False)


def test_the_page_is_the_rendered_page(rendered):
    page, _ = rendered
    committed = R.PAGE.read_text(encoding="utf-8")
    assert committed == page, ("docs/replication.md differs from what "
                               "`python tests/tools/replication.py render` makes of the data")


def test_the_readme_line_is_the_rendered_line(rendered):
    _, line = rendered
    readme = R.README.read_text(encoding="utf-8")
    assert R.readme_with(line, readme) == readme
    assert line.startswith(R.README_MARK) and "docs/replication.md" in line


def test_the_page_links_existing_figures_and_data(rendered):
    page, _ = rendered
    links = re.findall(r"\]\(([^)#]+)\)", page)
    local = [x for x in links if not x.startswith("http") and not x.endswith(".md")]
    assert any(x.endswith(".png") for x in local) and "replication/runs.csv" in local
    for link in local:
        assert (R.DOCS / link).is_file(), f"docs/replication.md links a missing file: {link}"


def test_the_runs_table():
    with open(R.DATA / "runs.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == R.CSV_COLUMNS
    keys = [(r["task"], int(r["setting"]), int(r["run"])) for r in rows]
    assert len(set(keys)) == len(keys) and len(rows) > 100
    assert {r["task"] for r in rows} <= {"paper:1", "paper:2", "paper:3"}
    assert {int(r["setting"]) for r in rows} <= set(range(1, 60))
    assert all(r["feasible"] in "YN" and (r["feasible"] == "Y") == (float(r["penalty"]) == 0)
               for r in rows)
    assert {(r["N"], r["G"]) for r in rows} == {("500", "350")}
    # the seeds are the study's: derived from the task, the setting and the run
    from pymoo_sgr import paper_task
    from pymoo_sgr.study import run_seed

    for r in rows[:: max(1, len(rows) // 25)]:
        assert int(r["seed"]) == run_seed(0, paper_task(r["task"]), int(r["setting"]),
                                          int(r["run"]))
