"""The documentation's pictures are committed (a clone and the repository's page show them)
and current: drawing them again gives the same picture. When this fails, the code draws
something else now: run ``python tools/docs_figures.py`` and commit docs/figures/ and
docs/images/task1_design.png."""

from __future__ import annotations

import importlib.util
import io
import re
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _tool():
    spec = importlib.util.spec_from_file_location("docs_figures", ROOT / "tools" /
                                                  "docs_figures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


FIGURES = _tool().FIGURES


def test_every_picture_the_docs_show_is_committed():
    """Every image a page or the README links is a file in the repository (not made when
    the site builds)."""
    pages = [*DOCS.glob("*.md"), ROOT / "README.md"]
    missing = []
    for page in pages:
        for link in re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", page.read_text(encoding="utf-8")):
            if "://" in link:
                continue
            if not (page.parent / link).is_file():
                missing.append(f"{page.name}: {link}")
    assert not missing, missing
    for path in FIGURES:
        assert (DOCS / path).is_file(), path


@pytest.mark.parametrize("path", sorted(FIGURES))
def test_committed_picture_is_current(path):
    """SVG: the same text. PNG: the same size and pixels (within a small tolerance: font
    rendering may differ by a shade between matplotlib versions)."""
    fresh = FIGURES[path]()
    stored = (DOCS / path).read_bytes()
    if path.endswith(".svg"):
        assert fresh.decode() == stored.decode(), f"{path} is stale"
        return
    a = mpimg.imread(io.BytesIO(fresh), format="png")
    b = mpimg.imread(io.BytesIO(stored), format="png")
    assert a.shape == b.shape, f"{path} is stale: {b.shape} stored, {a.shape} drawn"
    differ = np.abs(a.astype(float) - b.astype(float)).max(axis=-1) > 0.1
    assert differ.mean() < 0.002, f"{path} is stale: {differ.mean():.2%} of its pixels differ"
