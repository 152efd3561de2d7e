"""docs/third_party.md is what tests/tools/third_party.py renders from the committed runs
(docs/third_party/runs.csv, study.json) and the replication's runs. Re-render with
``python tests/tools/third_party.py render``."""

from __future__ import annotations

import csv

import pytest

from tests.tools import replication as R
from tests.tools import third_party as T


@pytest.fixture(scope="module")
def rendered() -> tuple[str, str]:
    return T.render()


def test_the_page_and_the_readme_line_are_the_rendered_ones(rendered):
    page, line = rendered
    assert T.PAGE.read_text(encoding="utf-8") == page, (
        "docs/third_party.md differs from what `python tests/tools/third_party.py render` "
        "makes of the data")
    readme = R.README.read_text(encoding="utf-8")
    assert T.readme_with(line, readme) == readme and "docs/third_party.md" in line


def test_the_runs_table():
    with open(T.DATA / "runs.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == (*R.CSV_COLUMNS, "name")
    keys = [(r["task"], int(r["setting"]), int(r["run"])) for r in rows]
    assert len(set(keys)) == len(keys)
    assert {int(r["setting"]) for r in rows} <= set(range(60, 66))
    assert {(r["N"], r["G"]) for r in rows} == {("500", "350")}
    assert all((r["feasible"] == "Y") == (float(r["penalty"]) == 0) for r in rows)
    from pymoo_sgr import paper_task
    from pymoo_sgr.study import run_seed

    for r in rows:  # the study's seeds: from the task, the setting and the run
        assert int(r["seed"]) == run_seed(0, paper_task(r["task"]), int(r["setting"]),
                                          int(r["run"]))


def test_the_page_is_linked_from_the_readme_and_the_site():
    assert "(docs/third_party.md)" in R.README.read_text(encoding="utf-8")
    assert "third_party.md" in (R.ROOT / "mkdocs.yml").read_text(encoding="utf-8")
