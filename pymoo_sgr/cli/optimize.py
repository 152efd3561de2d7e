"""``pymoo-sgr optimize TASK``: one optimisation run → design.json, cutlist.csv,
build_sheet.csv, drawing.svg, design.png, log.csv in an output folder, and the design
summary on stdout."""

from __future__ import annotations

import argparse
import contextlib
import glob
import os
import shlex
import shutil
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import IO, Any

from pymoo_sgr.algorithms import ALGORITHMS
from pymoo_sgr.algorithms.bbbc import NOISES
from pymoo_sgr.cli._display import DISPLAYS, minimize_options
from pymoo_sgr.cli._types import (
    bounded_int,
    non_negative_int,
    positive_int_or_auto,
    probability_or_dynamic,
)
from pymoo_sgr.names import slug
from pymoo_sgr.options import range_text
from pymoo_sgr.validation import escape, limit, limit_hint

#: Algorithm-specific options: flag dest -> algorithms that accept it.
_ALGO_OPTIONS: dict[str, tuple[str, ...]] = {
    "alpha": ("GA",), "prob_mut": ("GA",),
    "w": ("PSO",), "c1": ("PSO",), "c2": ("PSO",),
    "variant": ("DE",), "F": ("DE",), "CR": ("DE",),
    "centre": ("BBBC",), "noise": ("BBBC",),
    "elitist": ("PSO", "DE", "BBBC"),
}
_OUTPUTS = ("design.json", "cutlist.csv", "build_sheet.csv", "drawing.svg", "design.png",
            "log.csv", "design.html")
#: The order in which finished files replace the old ones: the design file last, so a
#: design.json is never newer than the files made from it.
_PUBLISH_ORDER = (*_OUTPUTS[1:], _OUTPUTS[0])
#: The staging folder beside --out: ``.<out name>.<random>.partial``, holding ``.lock``.
_STAGE_SUFFIX, _STAGE_LOCK = ".partial", ".lock"
#: Seconds after which a staging folder without a lock file counts as left behind.
_STAGE_GRACE = 3600.0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``optimize`` sub-command."""
    p = sub.add_parser(
        "optimize", help="design a robot for a task (writes design.json, cutlist.csv, "
        "build_sheet.csv, drawing.svg, design.png, log.csv)",
        description="Optimise a robot design for TASK (a task file or paper:1|2|3). With no "
        "options: the paper's GA (α = 0.5, dynamic mutation, μ+λ Rank Partitioning) at the "
        "paper's budget N = 500, G = 500 (about 10–20 s). Lengths in cm, angles in degrees.",
    )
    p.add_argument("task", metavar="TASK", help="task file (.yaml/.json) or paper:1|2|3")
    p.add_argument("--algorithm", "-a", type=str.upper, default="GA",
                   choices=tuple(ALGORITHMS), metavar="{" + ",".join(ALGORITHMS).lower() + "}",
                   help="algorithm (default ga)")
    p.add_argument("--setting", type=int, metavar="ID",
                   help="use setting ID of the paper's study (1-58, see `pymoo-sgr study`) or "
                   "59 (BBBC with the original code's big bang); overrides --algorithm and "
                   "its parameters")
    p.add_argument("--pop", type=bounded_int("pop_size"), default=500, metavar="N",
                   help="population size (default 500)")
    p.add_argument("--gen", type=bounded_int("n_gen"), default=500, metavar="G",
                   help="generations (default 500)")
    p.add_argument("--seed", type=non_negative_int, default=1,
                   help="random seed, an integer >= 0 (default 1)")
    p.add_argument("--out", type=Path, metavar="DIR",
                   help="output folder (default: a new folder designs/<task>-<alg>-seed<S>)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the results already in --out")
    p.add_argument("--threads", type=positive_int_or_auto, default="auto", metavar="K",
                   help="numba threads for the evaluation: an integer or 'auto' (one per "
                   "core, the default); results do not depend on it")
    p.add_argument("--display", choices=DISPLAYS, default="auto",
                   help="what to show while running: 'progress' (pymoo's progress bar), "
                   "'lines' (the best design every G/10 generations), 'table' (pymoo's "
                   "table, every generation) or 'none'; 'auto' (the default) is progress "
                   "on a terminal, else lines")
    p.add_argument("--html", action="store_true",
                   help="also write design.html, an interactive 3D view (needs plotly; "
                   "plotly.js is embedded, so the file, about 5 MB, works offline)")
    p.add_argument("--no-plot", action="store_true", help="do not draw design.png")
    p.add_argument("--travel", action="store_true",
                   help="add a sixth objective TRAVEL (cm): the visiting plan's total retract "
                   "+ grow length, ranked after LEN (off by default: the paper's five)")
    g = p.add_argument_group("GA")
    g.add_argument("--alpha", type=float,
                   help=f"BLX-α, in {range_text('alpha')} (default 0.5)")
    g.add_argument("--prob-mut", type=probability_or_dynamic, dest="prob_mut",
                   help="mutation probability per individual or 'dynamic' (default dynamic)")
    g = p.add_argument_group("PSO")
    g.add_argument("--w", type=float, help=f"inertia ω, in {range_text('w')} (default 0.8)")
    g.add_argument("--c1", type=float,
                   help=f"cognitive coefficient, in {range_text('c1')} (default 2.5)")
    g.add_argument("--c2", type=float,
                   help=f"social coefficient, in {range_text('c2')} (default 2.5)")
    g = p.add_argument_group("DE")
    g.add_argument("--variant", help="rand/1, best/1, rand/2, best/2, current-to-best/1, "
                   "current-to-rand/1 (default rand/1)")
    g.add_argument("--F", type=float, dest="F",
                   help=f"scaling factor F, in {range_text('F')} (default 0.5)")
    g.add_argument("--CR", type=float, dest="CR",
                   help=f"crossover rate, in {range_text('CR')} (default 1.0)")
    g = p.add_argument_group("BBBC")
    g.add_argument("--centre", choices=("best", "mass"),
                   help="big-crunch centre (default best)")
    g.add_argument("--noise", choices=NOISES,
                   help="big-bang scatter: textbook (the paper's, default) or original (the "
                        "original code's: 180° and lmax, ignoring the joint bounds)")
    g = p.add_argument_group("PSO, DE, BBBC")
    g.add_argument("--elitist", action=argparse.BooleanOptionalAction, default=None,
                   help="μ+λ survival instead of replacement (default: off, as in the paper)")
    p.set_defaults(func=run, _parser=p)


def _algorithm(args: argparse.Namespace) -> tuple[Any, dict[str, Any]]:
    """(pymoo algorithm, provenance dict); usage errors exit with code 2."""
    from pymoo_sgr.algorithms import known_settings

    parser: argparse.ArgumentParser = args._parser
    given = {k: getattr(args, k) for k in _ALGO_OPTIONS if getattr(args, k) is not None}
    if args.setting is not None:
        settings = known_settings()
        if args.setting not in settings:
            parser.error(f"--setting: expected an id in {min(settings)}..{max(settings)}, "
                         f"got {args.setting}")
        if given:
            parser.error("--setting fixes the algorithm's parameters; drop "
                         + ", ".join(f"--{k.replace('_', '-')}" for k in given))
        s = settings[args.setting]
        try:
            algorithm = s.build(pop_size=args.pop)
        except ValueError as exc:
            parser.error(f"--setting {s.id} ({s.name}): {exc}")
        info = {"algorithm": s.algorithm, "setting_id": s.id, "setting_name": s.name,
                "params": effective_params(type(algorithm), s.params)}
        return algorithm, info
    wrong = [k for k in given if args.algorithm not in _ALGO_OPTIONS[k]]
    if wrong:
        parser.error(", ".join(f"--{k.replace('_', '-')}" for k in wrong)
                     + f" does not apply to {args.algorithm}")
    cls = ALGORITHMS[args.algorithm]
    try:
        algorithm = cls(pop_size=args.pop, **given)
    except ValueError as exc:
        name = str(exc).split(":", 1)[0]
        flag = "--pop" if name == "pop_size" else f"--{name.replace('_', '-')}"
        parser.error(f"{args.algorithm}: {exc}"
                     + (f" ({flag})" if name in given or name == "pop_size" else ""))
    return algorithm, {"algorithm": args.algorithm, "params": effective_params(cls, given),
                       "given": sorted(given)}


#: Constructor arguments that are objects or the budget, not settings to record.
_NOT_SETTINGS = {"self", "pop_size", "sampling", "selection", "crossover", "mutation",
                 "survival", "output", "eliminate_duplicates", "n_offsprings", "kwargs"}


def effective_params(cls: type, given: dict[str, Any]) -> dict[str, Any]:
    """Every simple setting of ``cls`` as used: its constructor defaults, then ``given``."""
    import inspect

    out: dict[str, Any] = {}
    for name, par in inspect.signature(cls.__init__).parameters.items():
        if name in _NOT_SETTINGS or par.kind in (par.VAR_POSITIONAL, par.VAR_KEYWORD):
            continue
        if par.default is not par.empty and (par.default is None or isinstance(
                par.default, bool | int | float | str)):
            out[name] = par.default
    out.update(given)
    return out


def _check_out(args: argparse.Namespace) -> None:
    """Usage errors about --out before any work is done."""
    out = args.out
    if out is None:
        return
    if out.exists() and not out.is_dir():
        args._parser.error(f"--out {out}: exists and is not a folder")
    taken = [n for n in _OUTPUTS if (out / n).exists()]
    if taken and not args.overwrite:
        args._parser.error(f"--out {out}: already holds {', '.join(taken)}; "
                           "choose another folder or pass --overwrite")


def _claim_default_dir(task_name: str, algorithm: str, seed: int) -> Path:
    """A new folder designs/<task>-<alg>-seed<S>[-k], created here (so that two runs never
    share one)."""
    base = Path("designs") / f"{slug(task_name, lower=True)}-{algorithm.lower()}-seed{seed}"
    base.parent.mkdir(parents=True, exist_ok=True)
    out, k = base, 1
    while True:
        try:
            out.mkdir()
            return out
        except FileExistsError:
            k += 1
            out = base.with_name(f"{base.name}-{k}")


def _publish(stage: Path, out: Path) -> list[Path]:
    """Move the finished files from ``stage`` into ``out``, each by one rename over the old
    one (so there is never a moment without a design), the design file last; then remove
    earlier results of ours (``_OUTPUTS``) that this run did not make, so no stale picture
    or log stays behind."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in _PUBLISH_ORDER:
        if (stage / name).exists():
            os.replace(stage / name, out / name)
            written.append(out / name)
    for name in _OUTPUTS:
        if out / name not in written:
            (out / name).unlink(missing_ok=True)
    return sorted(written, key=lambda p: _OUTPUTS.index(p.name))


def _lock(path: Path) -> IO[str] | None:
    """``path`` opened and locked (flock, exclusive, non-blocking); None if it is locked
    by a live process. The lock goes with the process, however it ends."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no stale-folder detection
        return open(path, "a")
    fh = open(path, "a")  # held for the process's lifetime
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.close()
        return None
    return fh


def _remove_stale_stages(out: Path) -> None:
    """Remove staging folders of earlier runs for ``out`` that were killed (SIGKILL, a
    power cut): their lock is free. A live run's folder is left alone."""
    pattern = f".{glob.escape(out.name)}.*{_STAGE_SUFFIX}"
    for folder in out.parent.glob(pattern):
        if not folder.is_dir() or folder.is_symlink():
            continue
        lock_file = folder / _STAGE_LOCK
        if lock_file.exists():
            fh = _lock(lock_file)
            if fh is None:
                continue  # in use
            fh.close()
        elif time.time() - folder.stat().st_mtime < _STAGE_GRACE:
            continue  # being set up right now
        shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def _staging(out: Path) -> Iterator[Path]:
    """A hidden staging folder beside ``out``, locked while this run lives and removed
    when it ends (also on Ctrl-C or SIGTERM); one left by a killed run is removed by the
    next run for the same ``out``."""
    _remove_stale_stages(out)
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=_STAGE_SUFFIX, dir=out.parent))
    fh = _lock(stage / _STAGE_LOCK)
    try:
        yield stage
    finally:
        shutil.rmtree(stage, ignore_errors=True)
        if fh is not None:
            fh.close()


def run(args: argparse.Namespace) -> int:
    """Run the optimisation and write the results; returns the exit code.

    The files are written into a hidden staging folder beside the output and moved in
    at the end, so an interrupted or failed run leaves the output folder as it was.
    """
    from pymoo.optimize import minimize

    from pymoo_sgr.callbacks import ConvergenceCallback
    from pymoo_sgr.export import save_design, write_build_sheet, write_cutlist, write_drawing
    from pymoo_sgr.problem import SGRProblem
    from pymoo_sgr.task import resolve_task
    from pymoo_sgr.versions import versions

    _check_out(args)
    task = resolve_task(args.task)
    algorithm, info = _algorithm(args)
    problem = SGRProblem(task, threads=args.threads, travel=args.travel)
    if args.pop * problem.n_var > limit("pop_genes"):
        args._parser.error(f"--pop {args.pop}: a population of {args.pop} × {problem.n_var} "
                           f"genes is more than {limit('pop_genes')} "
                           f"({limit_hint('pop_genes')})")
    _say_if_compiling(problem.threads)
    claimed = args.out is None
    out = args.out or _claim_default_dir(task.name, info["algorithm"], args.seed)
    out.parent.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    try:
        with _staging(out) as stage:
            log = ConvergenceCallback(stage / "log.csv", fmt="csv")
            t0 = time.perf_counter()
            res = minimize(problem, algorithm, ("n_gen", args.gen), seed=args.seed,
                           callback=log, **minimize_options(args.display, algorithm, args.gen))
            wall = time.perf_counter() - t0
            argv = getattr(args, "argv", None)
            design = replace(problem.decode(res.X), meta={
                **info, "task_spec": str(args.task), "pop_size": args.pop, "n_gen": args.gen,
                "seed": args.seed, "n_eval": int(res.algorithm.evaluator.n_eval),
                "wall_time_s": round(wall, 3), "versions": versions(),
                "command": "pymoo-sgr " + shlex.join(argv) if argv else None,
            })
            summary, plan = design.summary(), design.visiting_plan()  # before publishing
            save_design(design, stage / "design.json")
            write_cutlist(design, stage / "cutlist.csv")
            write_build_sheet(design, stage / "build_sheet.csv")
            write_drawing(design, stage / "drawing.svg")
            if not args.no_plot:
                _plot(design, stage / "design.png")
            if args.html:
                from pymoo_sgr.plot import design_html

                design_html(design, stage / "design.html")
            written = _publish(stage, out)
    finally:
        if claimed and not written:
            shutil.rmtree(out, ignore_errors=True)  # the folder this run made, still empty
    print(summary)
    print(plan)
    print(f"({args.gen} generations of {args.pop}, {info['algorithm']}, seed {args.seed}, "
          f"{wall:.1f} s)")
    print(escape("wrote " + ", ".join(str(p) for p in written)))
    if not design.feasible:
        print("pymoo-sgr optimize: warning: the design is INFEASIBLE (do not build it as is): "
              + "; ".join(design.violations), file=sys.stderr)
    return 0


def _say_if_compiling(threads: int) -> None:
    """Tell the user what a long silence is: numba compiling the kernels (first run)."""
    from pymoo_sgr.evaluate import kernels_ready

    if not kernels_ready(threads):
        print("pymoo-sgr optimize: compiling the kernels (first run only, about 10-30 s) ...",
              file=sys.stderr, flush=True)


def _plot(design: Any, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pymoo_sgr.plot import plot_design

    fig = plot_design(design, visit_order=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
