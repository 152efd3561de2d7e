"""Writing a figure to a file: the one way the command line and the study report do it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["save_figure"]


def save_figure(fig: Any, path: str | Path, *, dpi: int = 120, tight: bool = True) -> Path:
    """Save the matplotlib figure ``fig`` to ``path`` (format by suffix; its folder made
    if needed) at ``dpi``, cropped to its content unless ``tight=False``, and release it
    (the package's figures are not managed by pyplot; a pyplot one is closed). The file is
    replaced atomically: an interrupted or failed drawing leaves the old one whole."""
    import io

    import matplotlib.pyplot as plt

    from pymoo_sgr.core._atomic import write_bytes_atomic

    path = Path(path)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=path.suffix.lstrip(".").lower() or None, dpi=dpi,
                    **({"bbox_inches": "tight"} if tight else {}))
    finally:
        plt.close(fig)
    return write_bytes_atomic(path, buf.getvalue())
