"""Pictures in Jupyter: a Design shows its figure inline (IPython's display formatters).

Registered when the package is imported inside IPython; the design module and
matplotlib are imported only when a Design is displayed.
"""

from __future__ import annotations

import sys
from typing import Any


def _png(design: Any) -> bytes:
    from pymoo_sgr.plot.design import design_png

    return design_png(design)


def register_notebook_display() -> None:
    """Show a Design as its picture (PNG) in IPython front ends that display images.

    Registered by the class's name, so that importing the package imports nothing heavy.
    """
    ipython: Any = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is None:
        return
    shell.display_formatter.formatters["image/png"].for_type_by_name(
        "pymoo_sgr.design", "Design", _png)
