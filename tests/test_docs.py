"""The documentation cannot rot: the Rank Partitioning worked example matches the code,
every CLI option is documented, the site builds without warnings (the notebooks executed),
and the pages' Python examples are collected.

The examples themselves run as tests through Sybil (``conftest.py`` at the repository
root: every ```` ```python ```` block of ``docs/*.md``, one namespace per page, doctest
blocks checked for their exact output). ``<!-- worked-example -->`` before a table marks
the Rank Partitioning worked example, whose ``rank`` column must be what
``rank_partitioning`` computes.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def test_sybil_collects_the_docs_examples():
    # guards the collection in conftest.py: a broken parser would silently run nothing
    from sybil import Sybil
    from sybil.parsers.markdown import PythonCodeBlockParser

    sybil = Sybil(parsers=[PythonCodeBlockParser()], patterns=["*.md"])
    counts = {p.name: len(list(sybil.parse(p).examples())) for p in DOCS.glob("*.md")}
    for name in ("quickstart.md", "rank_partitioning.md", "algorithms.md", "pymoo.md"):
        assert counts.get(name, 0) >= 2, counts
    assert "Sybil(" in (ROOT / "conftest.py").read_text()
    assert 'testpaths = ["tests", "docs"]' in (ROOT / "pyproject.toml").read_text()


def _worked_example_table() -> list[dict[str, str]]:
    lines = (DOCS / "rank_partitioning.md").read_text(encoding="utf-8").splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.strip() == "<!-- worked-example -->")
    rows = []
    for ln in lines[start + 1:]:
        if not ln.startswith("|"):
            break
        rows.append([c.strip() for c in ln.strip().strip("|").split("|")])
    header, body = rows[0], rows[2:]
    return [dict(zip(header, r, strict=True)) for r in body]


def test_worked_example_table_matches_the_code():
    from pymoo_sgr import rank_partitioning
    from pymoo_sgr.survival.rank_partitioning import ranking_spec

    rows = _worked_example_table()
    assert len(rows) >= 5
    cols = ("IK (cm)", "LtS", "UND (%)", "LoS", "LEN (cm)")
    F = np.array([[float(r[c]) for c in cols] for r in rows])
    pen = np.array([float(r["penalty"]) for r in rows])
    order = rank_partitioning(F, penalty=pen)
    rank = np.empty(len(rows), dtype=int)
    rank[order] = np.arange(1, len(rows) + 1)
    assert [int(r["rank"]) for r in rows] == rank.tolist()
    K = ranking_spec().keys(F, pen)
    np.testing.assert_allclose([float(r["IK' (cm)"]) for r in rows], F[:, 0] + pen)
    np.testing.assert_allclose([float(r["IK' bin"]) for r in rows], K[:, 0])
    np.testing.assert_allclose([float(r["LEN bin"]) for r in rows], K[:, 4])
    # the text states the order too
    names = "".join(rows[i]["design"] for i in order)
    text = (DOCS / "rank_partitioning.md").read_text(encoding="utf-8")
    assert f"The order is **{', '.join(names)}**" in text


def _commands(parser, path=("pymoo-sgr",)):
    import argparse

    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _commands(sub, (*path, name))


def test_cli_page_documents_every_command_and_option():
    from pymoo_sgr.cli import build_parser

    text = (DOCS / "cli.md").read_text(encoding="utf-8")
    missing = []
    for path, parser in _commands(build_parser()):
        if f"$ {' '.join(path)} --help" not in text:
            missing.append(f"{' '.join(path)} (its --help)")
        for action in parser._actions:
            for opt in action.option_strings:
                if opt.startswith("--") and not re.search(re.escape(opt) + r"\b", text):
                    missing.append(f"{' '.join(path)} {opt}")
    assert not missing, "docs/cli.md lacks: " + ", ".join(missing)


def test_mkdocs_build_is_clean(tmp_path):
    pytest.importorskip("mkdocs")
    pytest.importorskip("mkdocstrings_handlers.python")
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(ROOT / "mkdocs.yml"),
         "-d", str(tmp_path / "site")],
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    # MkDocs' own warnings (a notebook kernel may log its own, which are not the site's)
    assert not re.search(r"^WARNING\s+-", run.stderr, re.MULTILINE), run.stderr[-3000:]
    site = tmp_path / "site"
    assert (site / "index.html").exists()
    # the notebooks were executed: their pictures are in the pages
    for name, pictures in (("quickstart", 3), ("custom_task", 2), ("small_study", 2)):
        page = (site / "notebooks" / name / "index.html").read_text(encoding="utf-8")
        assert page.count("data:image/png") >= pictures, name
    # and the package drew the other pages' pictures
    for fig in ("task1_design.png", "task1_convergence.png", "paper_tasks.png",
                "concepts.png", "task1_drawing.svg"):
        assert (site / "figures" / fig).stat().st_size > 1000, fig


def _words(text: str) -> list[str]:
    """The words of a help text, independent of where argparse wrapped its lines (a line
    may also break after a hyphen: "current-to-" / "rand/1")."""
    return re.sub(r"-[ \t]*\n[ \t]*", "-", text).split()


def test_cli_page_shows_each_help_text_as_the_command_prints_it(monkeypatch, capsys):
    # the help blocks of docs/cli.md are the commands' real --help (wording, not wrapping)
    from pymoo_sgr.cli import main

    monkeypatch.setenv("COLUMNS", "92")
    text = (DOCS / "cli.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```text\n\$ pymoo-sgr([^\n]*) --help\n(.*?)```", text, re.S)
    assert len(blocks) >= 12
    stale = []
    for command, shown in blocks:
        with pytest.raises(SystemExit):
            main([*command.split(), "--help"])
        if _words(capsys.readouterr().out) != _words(shown):
            stale.append(f"pymoo-sgr{command} --help")
    assert not stale, "docs/cli.md shows an old help text of: " + ", ".join(stale)


def test_users_never_meet_our_internal_documents():
    """Docs, notebooks, help texts, messages and docstrings explain things in their own
    words: nothing a user reads points to the developers' SPEC (users do not have it)."""
    import re

    word = re.compile(r"\bSPEC\b")
    places = [ROOT / "README.md", *DOCS.rglob("*.md"), *DOCS.rglob("*.ipynb"),
              *(ROOT / "pymoo_sgr").rglob("*.py"), *(ROOT / "pymoo_sgr").rglob("*.yaml"),
              *(ROOT / "examples").rglob("*.py")]
    hits = [f"{p.relative_to(ROOT)}:{n}" for p in places
            for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
            if word.search(line)]
    assert len(places) > 50 and hits == []
