"""The studio: a local web page (Dash) to edit a task, run the search or a paper
algorithm on it, look at the design and take its files (``pymoo-sgr studio``).

Layout: ``form`` (the task file's dict ↔ the page's fields and tables, problems placed
next to their field), ``runs`` (one run at a time, as a ``pymoo-sgr optimize`` process:
progress, cancel, its output folder), ``figures`` (the 3D scene, the visiting plan step
by step, the objectives and the per-target table), ``app`` (the page and its callbacks)
and ``server`` (serving it on a local address).
"""

from pymoo_sgr.studio.server import serve

__all__ = ["serve"]
