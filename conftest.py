"""The documentation's examples are tests: every ```python block of docs/*.md runs (Sybil),
the blocks of one page in order, in one namespace, in a fresh working directory;
a block written as a doctest (``>>>`` lines) must print exactly what it shows;
``<!-- skip: next -->`` before a block leaves it out (cluster or long examples only)."""

from __future__ import annotations

from pathlib import Path

import pytest
from sybil import Document, Sybil
from sybil.parsers.markdown import PythonCodeBlockParser, SkipParser
from sybil.parsers.markdown.lexers import FencedCodeBlockLexer

DOCS = Path(__file__).parent / "docs"
#: Files a page's examples read, written into its working directory first: page -> {file
#: name: (language, index among the page's blocks in that language)}.
PAGE_FILES = {"task_files.md": {"my_task.yaml": ("yaml", 0)}}


def _fenced(page: Path, lang: str) -> list[str]:
    """The bodies of the page's ```lang blocks, in order (Sybil's own Markdown lexer)."""
    doc = Document(page.read_text(encoding="utf-8"), str(page))
    return [str(r.lexemes["source"]) for r in FencedCodeBlockLexer(lang)(doc)]


@pytest.fixture(scope="module")
def docs_workdir(request, tmp_path_factory):
    """A fresh working directory per page (with the files it reads), headless plots."""
    page = Path(request.path)
    work = tmp_path_factory.mktemp(page.stem)
    for name, (lang, k) in PAGE_FILES.get(page.name, {}).items():
        (work / name).write_text(_fenced(page, lang)[k])
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(work)
        mp.setenv("MPLBACKEND", "Agg")
        yield work


pytest_collect_file = Sybil(
    parsers=[PythonCodeBlockParser(), SkipParser()],
    patterns=["*.md"],
    path=str(DOCS),
    fixtures=["docs_workdir"],
).pytest()
