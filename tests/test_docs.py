"""The documentation cannot rot: its Python examples run, its printed outputs and the
Rank Partitioning worked example match the code, every CLI option is documented, and the
site builds without warnings.

Conventions in ``docs/*.md`` (HTML comments, invisible on the site):

* every ```` ```python ```` block runs, the blocks of one page in order in one namespace,
  in a fresh temporary working directory; ``<!-- skip -->`` on the line before a block
  leaves it out (for cluster or long examples only);
* ``<!-- output -->`` before a fenced block: that block is exactly what the preceding
  Python block prints (use it only for deterministic output);
* ``<!-- worked-example -->`` before a table: the Rank Partitioning worked example, whose
  ``rank`` column must be what ``rank_partitioning`` computes.
"""

from __future__ import annotations

import contextlib
import io
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.glob("*.md"))
_FENCE = re.compile(r"^(`{3,})\s*([\w+-]*)")
_MARK = re.compile(r"^<!--\s*([\w-]+)\s*-->$")
#: Files a page's examples read, written into its working directory first:
#: page -> {file name: (language, index among the page's blocks of that language)}.
PAGE_FILES = {"task_files.md": {"my_task.yaml": ("yaml", 0)}}


@dataclass
class Block:
    lang: str
    code: str
    line: int  # 1-based line of the opening fence
    mark: str | None  # the HTML-comment marker on the line before the fence, if any


def blocks(path: Path) -> list[Block]:
    """The fenced code blocks of a Markdown page, in order."""
    lines = path.read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, lang, start = m.group(1), m.group(2).lower(), i
        prev = next((lines[k].strip() for k in range(i - 1, -1, -1) if lines[k].strip()), "")
        mark = _MARK.match(prev)
        i += 1
        body: list[str] = []
        while i < len(lines) and not lines[i].startswith(fence):
            body.append(lines[i])
            i += 1
        if i == len(lines):
            raise AssertionError(f"{path.name}:{start + 1}: unclosed code fence")
        out.append(Block(lang, "\n".join(body) + "\n", start + 1, mark and mark.group(1)))
        i += 1
    return out


#: The pages with Python examples.
PY_PAGES = [p for p in PAGES if any(b.lang == "python" for b in blocks(p))]


def test_docs_have_python_examples():
    # guards the collection below: a broken parser would silently run nothing
    counts = {p.name: sum(b.lang == "python" for b in blocks(p)) for p in PAGES}
    for name in ("quickstart.md", "rank_partitioning.md", "algorithms.md"):
        assert counts.get(name, 0) >= 2, counts


@pytest.mark.parametrize("page", PY_PAGES, ids=lambda p: p.name)
def test_python_examples_run(page, tmp_path, monkeypatch):
    page_blocks = blocks(page)
    code_blocks = [b for b in page_blocks if b.lang == "python" and b.mark != "skip"]
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.chdir(tmp_path)
    for name, (lang, k) in PAGE_FILES.get(page.name, {}).items():
        (tmp_path / name).write_text([b for b in page_blocks if b.lang == lang][k].code)
    ns: dict = {"__name__": f"docs_{page.stem}"}
    printed: dict[int, str] = {}
    for b in code_blocks:
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            exec(compile(b.code, f"{page.name}:{b.line}", "exec"), ns)  # noqa: S102
        printed[b.line] = buf.getvalue()
    # every <!-- output --> block is what the Python block before it printed
    last_python: Block | None = None
    for b in page_blocks:
        if b.mark == "output":
            assert last_python is not None and last_python.line in printed, (
                f"{page.name}:{b.line}: an output block needs a Python block that runs "
                "before it")
            got = printed[last_python.line].rstrip()
            assert got == b.code.rstrip(), (
                f"{page.name}:{b.line}: the documented output differs from what the code "
                f"at line {last_python.line} prints:\n{got}")
        elif b.lang == "python":
            last_python = b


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
    assert "WARNING" not in run.stderr, run.stderr[-3000:]
    assert (tmp_path / "site" / "index.html").exists()
