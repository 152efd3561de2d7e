"""The exports, each declared once: :data:`EXPORT_REGISTRY` holds an :class:`ExportEntry`
per kind of file a design run (``pymoo-sgr optimize``, a studio run) writes — the
package's own in the order the summary lists them, then those of plugins — and every
place that lists a run's files reads it: the files ``optimize`` writes, its help, the
``--export`` choices, the staging folder's publishing (which files replace which, which
stale ones go), the "wrote ..." line and the files the studio offers.

A plugin (a module named in ``PYMOO_SGR_PLUGINS`` or in the ``pymoo_sgr.plugins`` entry
point group, see :mod:`pymoo_sgr.core.registry`) adds one with::

    from pymoo_sgr.export.registry import register_export

    register_export("lengths", ("lengths.txt",), write_lengths, help="the link lengths")

where ``write_lengths(design, folder, **tolerances)`` writes ``folder / "lengths.txt"``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.registry import Registry, RegistryError

__all__ = ["EXPORT_REGISTRY", "RUN_OUTPUTS", "ExportEntry", "ExportError", "enabled_exports",
           "register_export", "run_outputs", "write_exports"]


class ExportError(SGRError):
    """An export that wrote other files than it declares (or not all of them)."""


@dataclass(frozen=True)
class ExportEntry:
    """One export.

    * ``name``: what ``--export NAME`` calls it;
    * ``files``: the file names it writes (plain names, in the run's folder);
    * ``write``: ``write(design, folder, **tolerances)`` writes them into ``folder`` (the
      tolerances are the reach options, ``pos_tol`` in cm and ``angle_tol`` in degrees,
      for a file that reports whether a target is reached); None for a file the run
      itself writes (the convergence log);
    * ``help``: one line for ``pymoo-sgr optimize --help``;
    * ``default``: written by every run (True), or only when asked with ``--export NAME``;
    * ``needs``: Python packages it needs beyond the package's own (checked before the
      run starts), and ``install``, how to get them.
    """

    name: str
    files: tuple[str, ...]
    write: Callable[..., Any] | None
    help: str = ""
    default: bool = True
    needs: tuple[str, ...] = ()
    install: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "files", _tuple(self.files))
        object.__setattr__(self, "needs", _tuple(self.needs))

    @property
    def module(self) -> str:
        return str(getattr(self.write, "__module__", "") or "")


def _tuple(v: Any) -> tuple[Any, ...]:
    return (v,) if isinstance(v, str) else tuple(v)


def _check(entry: ExportEntry) -> None:
    if not isinstance(entry, ExportEntry):
        raise RegistryError(f"an export is registered as an ExportEntry, got "
                            f"{type(entry).__name__}")
    if not entry.name.replace("-", "").replace("_", "").isalnum():
        raise RegistryError(f"export {entry.name!r}: a name has letters, digits, '-' and "
                            "'_' only (it is a command-line choice)")
    if not entry.files:
        raise RegistryError(f"export {entry.name!r}: files must name the files it writes")
    taken = {f: e.name for e in EXPORT_REGISTRY.registered() for f in e.files}
    for f in entry.files:
        if (not isinstance(f, str) or not f or f.startswith(".") or Path(f).name != f
                or f in (".", "..") or "\\" in f):
            raise RegistryError(f"export {entry.name!r}: files: {f!r} is not a plain file "
                                "name (no folder, not starting with '.')")
        if f in taken:
            raise RegistryError(f"export {entry.name!r}: files: {f} is written by the "
                                f"export {taken[f]!r} already")
    if entry.write is not None and not callable(entry.write):
        raise RegistryError(f"export {entry.name!r}: write must be a callable "
                            f"(design, folder, **tolerances), got {type(entry.write).__name__}")
    if not isinstance(entry.default, bool):
        raise RegistryError(f"export {entry.name!r}: default must be True or False")


#: Every export: the package's own (in the order the summary lists their files), then
#: plugins'.
EXPORT_REGISTRY: Registry[ExportEntry] = Registry("export", check=_check)


def register_export(name: str, files: str | Iterable[str], write: Callable[..., Any], *,
                    help: str = "", default: bool = True,  # noqa: A002
                    needs: Iterable[str] = (), install: str = "") -> ExportEntry:
    """Register a plugin's export (see :class:`ExportEntry`); returns its entry."""
    return EXPORT_REGISTRY.register(ExportEntry(name, _tuple(files), write, help, default,
                                                _tuple(needs), install))


def run_outputs() -> tuple[str, ...]:
    """Every file a run may write, plugins' included, in the order the summary lists
    them (the design file first)."""
    return tuple(f for e in EXPORT_REGISTRY for f in e.files)


def enabled_exports(asked: Iterable[str] = (), skipped: Iterable[str] = ()
                    ) -> list[ExportEntry]:
    """The exports a run writes: every default one but ``skipped``, and ``asked``."""
    asked, skipped = set(asked), set(skipped)
    return [e for e in EXPORT_REGISTRY
            if (e.default or e.name in asked) and e.name not in skipped]


def write_exports(design: Any, folder: Path, exports: Iterable[ExportEntry],
                  **tolerances: float) -> list[Path]:
    """Write ``exports`` (those with a ``write``) into ``folder``, in order; returns the
    files written. An export that writes a file it does not declare, or misses one it
    declares, is an ExportError naming it and the file (nothing is published then)."""
    out: list[Path] = []
    for e in exports:
        if e.write is None:
            continue
        before = {p.name for p in folder.iterdir()}
        e.write(design, folder, **tolerances)
        new = {p.name for p in folder.iterdir()} - before
        extra = sorted(new - set(e.files))
        if extra:
            raise ExportError(f"export {e.name!r} ({e.module}) wrote {', '.join(extra)}, "
                              f"which it does not declare in its files "
                              f"({', '.join(e.files)}); nothing was published")
        missing = [f for f in e.files if not (folder / f).is_file()]
        if missing:
            raise ExportError(f"export {e.name!r} ({e.module}) did not write "
                              f"{', '.join(missing)}, which it declares; nothing was "
                              "published")
        out += [folder / f for f in e.files]
    return out


def missing_needs(exports: Iterable[ExportEntry]) -> list[str]:
    """One message per export whose extra packages are not installed."""
    import importlib.util

    out = []
    for e in exports:
        gone = [m for m in e.needs if importlib.util.find_spec(m) is None]
        if gone:
            out.append(f"{e.name} needs {', '.join(gone)}"
                       + (f" ({e.install})" if e.install else ""))
    return out


# --- the package's own -----------------------------------------------------------------

def _design(design: Any, folder: Path, **tol: float) -> None:
    from pymoo_sgr.export.design_file import save_design

    save_design(design, folder / "design.json", **tol)


def _cutlist(design: Any, folder: Path, **tol: float) -> None:
    from pymoo_sgr.export.cutlist import write_cutlist

    write_cutlist(design, folder / "cutlist.csv")


def _build_sheet(design: Any, folder: Path, **tol: float) -> None:
    from pymoo_sgr.export.build_sheet import write_build_sheet

    write_build_sheet(design, folder / "build_sheet.csv", **tol)


def _drawing(design: Any, folder: Path, **tol: float) -> None:
    from pymoo_sgr.export.drawing import write_drawing

    write_drawing(design, folder / "drawing.svg")


def _drawing_pdf(design: Any, folder: Path, **tol: float) -> None:
    from pymoo_sgr.export.drawing import write_drawing_pdf

    for paper in ("a4", "letter"):  # the drawing at 1:1 on pages to print and tape
        write_drawing_pdf(design, folder / f"drawing_{paper}.pdf", paper)


def _png(design: Any, folder: Path, **tol: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from pymoo_sgr.plot import plot_design
    from pymoo_sgr.plot.save import save_figure

    save_figure(plot_design(design, visit_order=True, **tol), folder / "design.png")


def _html(design: Any, folder: Path, **tol: float) -> None:
    from pymoo_sgr.plot import design_html

    design_html(design, folder / "design.html")


#: The name of the design file's export (written first, published last).
DESIGN_EXPORT = "design"
#: The name of the convergence log's export (the run writes it itself).
LOG_EXPORT = "log"

for _entry in (
    ExportEntry(DESIGN_EXPORT, ("design.json",), _design,
                "the design file (loads back with `pymoo-sgr plot`, load_design)"),
    ExportEntry("cutlist", ("cutlist.csv",), _cutlist, "the cut list: each link's length"),
    ExportEntry("build_sheet", ("build_sheet.csv",), _build_sheet,
                "the build sheet: steering angles per target"),
    ExportEntry("drawing", ("drawing.svg",), _drawing, "the drawing of the body to cut"),
    ExportEntry("drawing_pdf", ("drawing_a4.pdf", "drawing_letter.pdf"), _drawing_pdf,
                "the drawing at 1:1 on A4 and letter pages to print and tape"),
    ExportEntry("plot", ("design.png",), _png, "a picture of the design (--no-plot: not)"),
    ExportEntry(LOG_EXPORT, ("log.csv",), None, "the convergence log"),
    ExportEntry("html", ("design.html",), _html, "an interactive 3D view, about 5 MB",
                default=False, needs=("plotly",), install='pip install "pymoo-sgr[html]"'),
):
    EXPORT_REGISTRY.register(_entry)
EXPORT_REGISTRY.seal()

#: The package's own run files, in the order the summary lists them (``run_outputs()``
#: adds plugins').
RUN_OUTPUTS: tuple[str, ...] = tuple(f for e in EXPORT_REGISTRY.builtins() for f in e.files)
