"""Pictures in Jupyter: a Design shows its figure inline (IPython's display formatters).

Registered when the package is imported inside IPython; matplotlib is imported only
when a Design is displayed.
"""

from __future__ import annotations

import sys
from typing import Any

from pymoo_sgr.design import Design


def _png(design: Design) -> bytes:
    from pymoo_sgr.plot.design import design_png

    return design_png(design)


def register_notebook_display() -> None:
    """Show a Design as its picture (PNG) in IPython front ends that display images."""
    ipython: Any = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is None:
        return
    shell.display_formatter.formatters["image/png"].for_type(Design, _png)
